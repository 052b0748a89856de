# Every test_*.cpp in this folder joins the room's test executable.
file(GLOB tests_cli CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/test_*.cpp)
if(tests_cli)
  strapdown_gtest(test_cli ${tests_cli})
endif()
# test_cli_data_safety: a full stdout is checked in main(), so that test runs the real binary.
if(TARGET test_cli)
  target_compile_definitions(test_cli PRIVATE STRAPDOWN_CLI_PATH="$<TARGET_FILE:strapdown>")
  add_dependencies(test_cli strapdown)
endif()
