# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DCPACK=... -DDPKG_DEB=... -DSCRATCH=... -P check_deb.cmake
# Builds the .deb with cpack into its own scratch folder, unpacks it with dpkg-deb -x and runs the
# command line from the unpacked tree: --version and a short `process` of the packaged NaveGo excerpt.
cmake_minimum_required(VERSION 3.25)

# check("<if() condition>" "message"): fails the test with the message unless the condition holds.
function(check cond message)
  set(check_message "${message}")
  cmake_language(EVAL CODE "if(NOT (${cond}))\n message(FATAL_ERROR \"packaging: \${check_message}\")\nendif()")
endfunction()

file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH}/out ${SCRATCH}/root)

execute_process(COMMAND ${CPACK} -G DEB --config ${BUILD_DIR}/CPackConfig.cmake -B ${SCRATCH}/out
                WORKING_DIRECTORY ${BUILD_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
check("rc EQUAL 0" "cpack failed (${rc}):\n${out}\n${err}")
file(GLOB debs ${SCRATCH}/out/strapdown-studio_*.deb)
list(LENGTH debs n)
check("n EQUAL 1" "expected one strapdown-studio_*.deb in ${SCRATCH}/out, found ${n}: ${debs}")

# Control fields: the name apt sees and the declared dependencies.
execute_process(COMMAND ${DPKG_DEB} -f ${debs} Package Version Depends RESULT_VARIABLE rc OUTPUT_VARIABLE control)
check("rc EQUAL 0" "dpkg-deb -f ${debs} failed")
message(STATUS "control fields:\n${control}")
check("control MATCHES \"Package: strapdown-studio\"" "wrong package name:\n${control}")
check("control MATCHES \"Depends:[^\n]*libc6\"" "no Depends on libc6:\n${control}")
execute_process(COMMAND ${DPKG_DEB} -c ${debs} OUTPUT_VARIABLE listing)
if(listing MATCHES "usr/bin/strapdown-studio")
  # The GUI links Qt: its libraries must be declared so apt pulls them in.
  foreach(lib libqt6widgets6 libqt6charts6 libqt6serialport6 libqt6svg6)
    check("control MATCHES \"${lib}\"" "the GUI is packaged but Depends lacks ${lib}:\n${control}")
  endforeach()
  foreach(f usr/share/applications/org.strapdown.Studio.desktop usr/share/metainfo/org.strapdown.Studio.metainfo.xml
            usr/share/icons/hicolor/scalable/apps/org.strapdown.Studio.svg usr/share/man/man1/strapdown-studio.1)
    check("listing MATCHES \"${f}\"" "${f} missing from the package")
  endforeach()
endif()
check("listing MATCHES \"usr/share/man/man1/strapdown.1\"" "man page missing from the package")

execute_process(COMMAND ${DPKG_DEB} -x ${debs} ${SCRATCH}/root RESULT_VARIABLE rc ERROR_VARIABLE err)
check("rc EQUAL 0" "dpkg-deb -x failed: ${err}")
set(cli ${SCRATCH}/root/usr/bin/strapdown)
check("EXISTS ${cli}" "usr/bin/strapdown missing from the package")

execute_process(COMMAND ${cli} --version RESULT_VARIABLE rc OUTPUT_VARIABLE version)
check("rc EQUAL 0" "strapdown --version failed (${rc})")
file(STRINGS ${SOURCE_DIR}/CMakeLists.txt project_line REGEX "^project\\(")
string(REGEX MATCH "VERSION ([0-9.]+)" _ "${project_line}")
check("version STREQUAL \"strapdown ${CMAKE_MATCH_1}\n\"" "--version printed '${version}', want strapdown ${CMAKE_MATCH_1}")

# A short process of the example the package ships (start values from resources/demo/README.md).
set(example ${SCRATCH}/root/usr/share/doc/strapdown-studio/examples/navego_100s_increments.txt)
check("EXISTS ${example}" "the example file is not in the package")
execute_process(COMMAND ${cli} process ${example} --format increments
                        --init-lla -32.8307739996,-68.7927820001,700 --init-vel 0.019319,-0.005176,0
                        --init-rpy 0,0,345 --output ${SCRATCH}/solution.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE summary ERROR_VARIABLE err)
check("rc EQUAL 0" "strapdown process from the package failed (${rc}): ${err}")
message(STATUS "process summary:\n${summary}")
# 3 comment lines + 20000 samples at 200 Hz = 100 s.
check("summary MATCHES \"samples      20000 over 100.000 s\"" "unexpected summary:\n${summary}")
file(STRINGS ${SCRATCH}/solution.csv rows)
list(LENGTH rows nrows)
check("nrows EQUAL 20002" "solution.csv has ${nrows} lines, want header + initial row + 20000")
file(REMOVE_RECURSE ${SCRATCH})
