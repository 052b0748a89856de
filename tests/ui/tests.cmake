# Qt Test suites for ui, driving the real widgets offscreen. One executable per file.
foreach(name test_plot_reduce test_plot_pyramid test_sample_log test_track_view test_main_window test_source test_calibrate test_panels test_import)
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
# The GUI answers --help and --version without a display: no DISPLAY, no WAYLAND_DISPLAY and no
# QT_QPA_PLATFORM (Qt would otherwise abort trying the xcb plugin, exit 134).
foreach(flag help version)
  add_test(NAME ui.studio_${flag}_without_display
           COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY --unset=QT_QPA_PLATFORM
                   $<TARGET_FILE:strapdown-studio> --${flag})
endforeach()
set_tests_properties(ui.studio_help_without_display PROPERTIES PASS_REGULAR_EXPRESSION "--init-lla" TIMEOUT 30)
set_tests_properties(ui.studio_version_without_display PROPERTIES
                     PASS_REGULAR_EXPRESSION "Strapdown Studio ${PROJECT_VERSION}" TIMEOUT 30)
