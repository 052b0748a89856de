# strapdown_live: Qt Core + SerialPort + Network only (no Widgets): the worker thread, replay, serial (DMU)
# and text-line (serial or UDP) sources,
# the recorder thread. The serial source needs the DMU decoder (core/io/dmu_decoder.hpp); until that
# header is present the library builds without it and serial sessions report a clear error.
set(live_sources
  live_controller.cpp live_controller.hpp
  live_worker.cpp live_worker.hpp
  live_types.hpp sample_sink.hpp pipeline_feed.hpp
  replay_source.cpp replay_source.hpp
  run_recorder.cpp run_recorder.hpp
  text_source.cpp text_source.hpp)
find_package(Qt6 REQUIRED COMPONENTS Network)  # QUdpSocket for the text source's UDP transport
set(live_has_serial OFF)
if(EXISTS ${PROJECT_SOURCE_DIR}/core/io/dmu_decoder.hpp)
  list(APPEND live_sources serial_source.cpp serial_source.hpp)
  set(live_has_serial ON)
endif()

add_library(strapdown_live STATIC ${live_sources})
add_library(strapdown::live ALIAS strapdown_live)
target_include_directories(strapdown_live PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strapdown_live PUBLIC strapdown::core Qt6::Core Qt6::SerialPort Qt6::Network)
target_compile_definitions(strapdown_live PUBLIC QT_NO_CAST_FROM_ASCII QT_NO_KEYWORDS)
if(live_has_serial)
  target_compile_definitions(strapdown_live PUBLIC STRAPDOWN_LIVE_HAVE_SERIAL)
endif()
set_target_properties(strapdown_live PROPERTIES AUTOMOC ON)
strapdown_warnings(strapdown_live)
