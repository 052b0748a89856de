# strapdown_report: the run report (PDF) and its plots (PNG, SVG), drawn with QPainter. Qt Gui and Svg
# only (no Widgets, no Charts), so the command line links it too; the GUI can call it as well.
add_library(strapdown_report STATIC
  report_data.cpp report_data.hpp
  report_builder.cpp report_builder.hpp
  plot_painter.cpp plot_painter.hpp
  pdf_report.cpp pdf_report.hpp
  gui_app.cpp)
add_library(strapdown::report ALIAS strapdown_report)
target_include_directories(strapdown_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strapdown_report PUBLIC strapdown::core Qt6::Gui Qt6::Svg)
target_compile_definitions(strapdown_report PUBLIC STRAPDOWN_HAVE_REPORT)
strapdown_warnings(strapdown_report)
