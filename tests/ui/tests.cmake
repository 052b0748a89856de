# Qt Test suites for ui, driving the real widgets offscreen. One executable per file.
foreach(name test_plot_reduce test_plot_pyramid test_sample_log test_track_view test_main_window test_source test_calibrate test_panels)
  add_executable(${name} ${CMAKE_CURRENT_LIST_DIR}/${name}.cpp)
  target_link_libraries(${name} PRIVATE strapdown_ui Qt6::Test)
  strapdown_warnings(${name})
  add_test(NAME ui.${name} COMMAND ${name})
  set_tests_properties(ui.${name} PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen TIMEOUT 120)
endforeach()
# test_panels: the real `strapdown emulate` as a live source.
target_compile_definitions(test_panels PRIVATE STRAPDOWN_CLI_PATH="$<TARGET_FILE:strapdown>")
add_dependencies(test_panels strapdown)
# test_source: a DMU on a pseudo-terminal (openpty: libutil) and the real `strapdown emulate`.
target_link_libraries(test_source PRIVATE util)
target_compile_definitions(test_source PRIVATE STRAPDOWN_CLI_PATH="$<TARGET_FILE:strapdown>")
add_dependencies(test_source strapdown)
# test_run_recovery: the window's offer to recover an interrupted run (issue 19).
add_executable(test_run_recovery ${CMAKE_CURRENT_LIST_DIR}/test_run_recovery.cpp)
target_link_libraries(test_run_recovery PRIVATE strapdown_ui Qt6::Test)
strapdown_warnings(test_run_recovery)
add_test(NAME ui.test_run_recovery COMMAND test_run_recovery)
set_tests_properties(ui.test_run_recovery PROPERTIES ENVIRONMENT QT_QPA_PLATFORM=offscreen TIMEOUT 120)
