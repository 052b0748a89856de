# The run report (report/): plots painted into images, the PDF rendered back with pdftoppm
# (poppler-utils, from scripts/setup-deps.sh: without it that test fails, it never skips), the PNG and
# SVG plot files. GUI build only (Qt Gui + Svg).
file(GLOB tests_report CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/test_*.cpp)
if(tests_report AND TARGET strapdown_report)
  strapdown_gtest(test_report ${tests_report})
  target_link_libraries(test_report PRIVATE strapdown_report Qt6::Gui Qt6::Svg)
  find_program(STRAPDOWN_PDFTOPPM pdftoppm)
  if(STRAPDOWN_PDFTOPPM)
    target_compile_definitions(test_report PRIVATE STRAPDOWN_PDFTOPPM="${STRAPDOWN_PDFTOPPM}")
  endif()
endif()
