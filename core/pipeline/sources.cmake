list(APPEND STRAPDOWN_CORE_SOURCES
  ${CMAKE_CURRENT_LIST_DIR}/motion_profile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pipeline.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pipeline_gaps.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gap_guard.cpp
)
