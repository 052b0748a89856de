# Debian package of both binaries (docs/packaging.md): cpack -G DEB in the build tree, or
# `cmake --build build --target package`. Included by the top CMakeLists.txt.
include(GNUInstallDirs)

set(STRAPDOWN_PACKAGING_DIR ${CMAKE_CURRENT_LIST_DIR})
set(STRAPDOWN_RESOURCES_DIR ${PROJECT_SOURCE_DIR}/resources)

# Desktop integration (freedesktop.org layout under the install prefix).
if(STRAPDOWN_BUILD_GUI)
  install(FILES ${STRAPDOWN_RESOURCES_DIR}/org.strapdown.Studio.desktop
          DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
  install(FILES ${STRAPDOWN_RESOURCES_DIR}/icons/org.strapdown.Studio.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
  install(FILES ${STRAPDOWN_RESOURCES_DIR}/org.strapdown.Studio.metainfo.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
  install(FILES ${STRAPDOWN_PACKAGING_DIR}/strapdown-studio.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
install(FILES ${STRAPDOWN_PACKAGING_DIR}/strapdown.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/strapdown-studio)
# The demo run the window's "Start emulator" streams when no file is open (ui/main_window.cpp looks in
# <bindir>/../share/strapdown/demo).
install(FILES ${STRAPDOWN_RESOURCES_DIR}/demo/cart_rectangle_gyroview.txt ${STRAPDOWN_RESOURCES_DIR}/demo/cart_rectangle_truth.csv
        ${STRAPDOWN_RESOURCES_DIR}/demo/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/strapdown/demo)
if(EXISTS ${STRAPDOWN_RESOURCES_DIR}/demo/navego_100s_increments.txt)
  install(FILES ${STRAPDOWN_RESOURCES_DIR}/demo/navego_100s_increments.txt DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/strapdown-studio/examples)
endif()

set(CPACK_PACKAGE_NAME strapdown-studio)
set(CPACK_PACKAGE_VENDOR "Strapdown Studio")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_DESCRIPTION "Strapdown Studio turns raw IMU rates and accelerations into attitude,\
 velocity and position: a Qt desktop app (strapdown-studio) for live monitoring, calibration and\
 annotated recording, and the strapdown command line (process, export, simulate, calibrate, allan, ...).")
set(CPACK_PACKAGE_CONTACT "Strapdown Studio maintainers <maintainers@strapdown.invalid>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_STRIP_FILES ON)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # strapdown-studio_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "https://example.invalid/strapdown-studio")
# dpkg-shlibdeps computes Depends from the binaries' libraries (libqt6widgets6, libqt6charts6,
# libqt6serialport6, libqt6svg6 (the report's SVG plots), libstdc++6, libc6 ...) when dpkg-dev is installed; otherwise the explicit list.
find_program(STRAPDOWN_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(STRAPDOWN_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
else()
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.34), libstdc++6 (>= 12), libgcc-s1")
  if(STRAPDOWN_BUILD_GUI)
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
           ", libqt6core6 (>= 6.4), libqt6gui6 (>= 6.4), libqt6widgets6 (>= 6.4), libqt6charts6 (>= 6.4),"
           " libqt6serialport6 (>= 6.4), libqt6svg6 (>= 6.4), qt6-qpa-plugins")
  endif()
endif()
# The xcb/wayland platform plugins are not linked, so shlibdeps cannot see them. `strapdown export
# --pdf` headless needs only the offscreen platform plugin, which libqt6gui6 itself ships.
if(STRAPDOWN_BUILD_GUI)
  set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "qt6-qpa-plugins, qt6-wayland")
endif()

include(CPack)
