# The command line: an object library (so every self-registering cmd_<name>.cpp is linked into both
# the binary and the tests; a static library would let the linker drop them) and a thin main.
# Subcommand files are globbed: adding app/cli/cmd_<name>.cpp is all it takes to add a command.
file(GLOB STRAPDOWN_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_*.cpp)
add_library(strapdown_cli OBJECT cli/args.cpp cli/run.cpp ${STRAPDOWN_CLI_COMMANDS})
target_link_libraries(strapdown_cli PUBLIC strapdown::core)
if(TARGET strapdown_live)
  target_link_libraries(strapdown_cli PUBLIC strapdown_live)
endif()
# export --pdf/--png/--svg (defines STRAPDOWN_HAVE_REPORT); without Qt those options say so.
if(TARGET strapdown_report)
  target_link_libraries(strapdown_cli PUBLIC strapdown_report)
endif()
strapdown_warnings(strapdown_cli)

add_executable(strapdown cli/main.cpp)
target_link_libraries(strapdown PRIVATE strapdown_cli)
strapdown_warnings(strapdown)
install(TARGETS strapdown RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(STRAPDOWN_BUILD_GUI)
  add_executable(strapdown-studio studio/main.cpp)
  target_link_libraries(strapdown-studio PRIVATE strapdown_ui)
  strapdown_warnings(strapdown-studio)
  install(TARGETS strapdown-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
