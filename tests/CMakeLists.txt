# Two tiers mirroring the source tree: GoogleTest for core and the CLI, Qt Test (offscreen) for ui.
# Each room keeps its tests in its own folder with its own list (tests/<room>/tests.cmake).
find_package(GTest REQUIRED)
include(GoogleTest)

set(STRAPDOWN_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
# Optional: the shared reference data beside the checkout. Tests that use it skip when it is absent.
get_filename_component(STRAPDOWN_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)

# strapdown_gtest(NAME sources...): one GoogleTest executable, discovered into ctest.
function(strapdown_gtest name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE strapdown::core strapdown_cli GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    STRAPDOWN_TEST_DATA_DIR="${STRAPDOWN_TEST_DATA_DIR}" STRAPDOWN_SHARED_DIR="${STRAPDOWN_SHARED_DIR}"
    STRAPDOWN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  strapdown_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(room nav io sim calib aiding pipeline cli packaging)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/tests.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${room}/tests.cmake)
  endif()
endforeach()
if(STRAPDOWN_BUILD_GUI)
  foreach(room live ui report)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/tests.cmake)
      include(${CMAKE_CURRENT_SOURCE_DIR}/${room}/tests.cmake)
    endif()
  endforeach()
endif()
