# strapdown_ui: Qt Widgets + Charts. Talks to core only through values.
add_library(strapdown_ui STATIC
  annotation_model.cpp annotation_model.hpp
  attitude_indicator.cpp attitude_indicator.hpp
  calibrate_panel.cpp calibrate_panel.hpp
  calibration.cpp calibration.hpp
  export_dialog.cpp export_dialog.hpp
  import_dialog.cpp import_dialog.hpp
  main_window.cpp main_window.hpp
  main_window_actions.cpp main_window_calibrate.cpp main_window_live.cpp main_window_plots.cpp
  reprocess_worker.cpp reprocess_worker.hpp
  run_export.cpp run_export.hpp
  sample_log.cpp sample_log.hpp
  screenshot.cpp screenshot.hpp
  session_model.cpp session_model.hpp
  settings_panel.cpp settings_panel.hpp
  shortcuts.hpp
  source_panel.cpp source_panel.hpp
  sim_recording.cpp sim_recording.hpp
  stable_array.hpp
  theme.cpp theme.hpp
  plot/history.cpp plot/history.hpp
  plot/reduce.cpp plot/reduce.hpp
  plot/time_axis.cpp plot/time_axis.hpp
  plot/time_plot.cpp plot/time_plot.hpp
  plot/track_view.cpp plot/track_view.hpp)
target_include_directories(strapdown_ui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(strapdown_ui PUBLIC strapdown::core strapdown::live strapdown::report Qt6::Widgets Qt6::Charts)
target_compile_definitions(strapdown_ui PUBLIC QT_NO_CAST_FROM_ASCII QT_NO_FOREACH QT_NO_KEYWORDS)
strapdown_warnings(strapdown_ui)
# Fallback for "Start emulator" without a file open, in a build tree.
target_compile_definitions(strapdown_ui PRIVATE STRAPDOWN_DEMO_DIR="${PROJECT_SOURCE_DIR}/resources/demo")
