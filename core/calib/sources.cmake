list(APPEND STRAPDOWN_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/alignment.cpp
  ${CMAKE_CURRENT_LIST_DIR}/allan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/allan_stream.cpp
  ${CMAKE_CURRENT_LIST_DIR}/bias_capture.cpp
  ${CMAKE_CURRENT_LIST_DIR}/chi_square.cpp
  ${CMAKE_CURRENT_LIST_DIR}/error_budget.cpp
  ${CMAKE_CURRENT_LIST_DIR}/multi_position.cpp
  ${CMAKE_CURRENT_LIST_DIR}/seed_filters.cpp
  ${CMAKE_CURRENT_LIST_DIR}/segment_stream.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stationary_detector.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stationary_search.cpp
  ${CMAKE_CURRENT_LIST_DIR}/start_rest.cpp
)
