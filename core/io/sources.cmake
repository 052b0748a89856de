list(APPEND STRAPDOWN_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/input_problem.cpp
  ${CMAKE_CURRENT_LIST_DIR}/output_file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/line_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/increments_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/increments_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/nav_csv_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/export_track.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reader_factory.cpp
  ${CMAKE_CURRENT_LIST_DIR}/input_spool.cpp
  ${CMAKE_CURRENT_LIST_DIR}/import_preview.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sample_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sign_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dmu_protocol.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dmu_decoder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dmu_file_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plausible_range.cpp
  ${CMAKE_CURRENT_LIST_DIR}/text_sample_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gyroview_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv_columns.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv_reader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/text_line_parser.cpp
  ${CMAKE_CURRENT_LIST_DIR}/text_stream_decoder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/vectornav.cpp
  ${CMAKE_CURRENT_LIST_DIR}/file_sample_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gyroview_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dmu_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/dmu_device.cpp
)
list(APPEND STRAPDOWN_CORE_SOURCES ${CMAKE_CURRENT_LIST_DIR}/run_format.cpp ${CMAKE_CURRENT_LIST_DIR}/run_writer.cpp ${CMAKE_CURRENT_LIST_DIR}/run_reader.cpp ${CMAKE_CURRENT_LIST_DIR}/export_json.cpp ${CMAKE_CURRENT_LIST_DIR}/export_run.cpp)
list(APPEND STRAPDOWN_CORE_SOURCES ${CMAKE_CURRENT_LIST_DIR}/run_journal.cpp)
