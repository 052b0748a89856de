# The Debian package: cpack -G DEB in the build tree, unpack it into a scratch root and run the CLI
# from the unpacked files (tests/packaging/check_deb.cmake). Needs cpack and dpkg-deb.
# Both come with Debian (dpkg, cmake) and cpack -G DEB also needs `file` (scripts/setup-deps.sh):
# without dpkg-deb the test is still added and fails, it never disappears.
find_program(STRAPDOWN_DPKG_DEB dpkg-deb)
if(NOT STRAPDOWN_DPKG_DEB)
  set(STRAPDOWN_DPKG_DEB dpkg-deb-not-found)
endif()
if(CMAKE_CPACK_COMMAND)
  add_test(NAME packaging.deb
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DCPACK=${CMAKE_CPACK_COMMAND} -DDPKG_DEB=${STRAPDOWN_DPKG_DEB}
                   -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/packaging_deb_scratch
                   -P ${CMAKE_CURRENT_LIST_DIR}/check_deb.cmake)
  # cpack installs the whole project: the binaries must be up to date, and two runs must not share
  # the package directory.
  set_tests_properties(packaging.deb PROPERTIES TIMEOUT 110 RESOURCE_LOCK strapdown_cpack)
endif()
