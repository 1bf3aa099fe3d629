# gyroctl: the surveyor's and admin's client. main.cpp registers the
# subcommands (subcommands.hpp); each lives in its own <name>_command.cpp.

# What `gyroctl north` reads and prints, apart from the command line: also used by its tests.
add_library(gyroctl_north STATIC
  north_input_json.cpp
  north_output_json.cpp
  north_sources.cpp
  north_table.cpp
)
gyrod_target_defaults(gyroctl_north)
gyrod_glue_target(gyroctl_north)  # JSON in and out; the solver is gyrod_core's
target_link_libraries(gyroctl_north PUBLIC gyrod_core nlohmann_json::nlohmann_json)

# gyrod's socket client and what the socket subcommands show: also used by their tests.
add_library(gyroctl_client STATIC
  command_support.cpp
  export_roles.cpp
  readings_csv.cpp
  frame_image.cpp
  gyrod_client.cpp
  interrupt_signals.cpp
  measurement_text.cpp
  offline_evaluation.cpp
  results_table.cpp
  scale_report.cpp
  setup_file.cpp
  status_view.cpp
  terminal_screen.cpp
  text_format.cpp
  trace_plot.cpp
  usage_hints.cpp
  watch_view.cpp
)
gyrod_target_defaults(gyroctl_client)
gyrod_glue_target(gyroctl_client)
target_link_libraries(gyroctl_client
  PUBLIC gyrod_core gyrod_capture gyrod_daemon nlohmann_json::nlohmann_json CLI11::CLI11)

# gyroctl report: the measurement protocol drawn with cairo. One file per
# responsibility: the journal's data, where it comes from, the analysis, the page
# machinery, each plot kind, the pages of a measurement and of a set, the outputs.
add_library(gyroctl_report STATIC
  report/cairo_handles.cpp
  report/journal_source.cpp
  report/measurement_analysis.cpp
  report/measurement_facts.cpp
  report/measurement_journal.cpp
  report/measurement_pages.cpp
  report/overtone_plot.cpp
  report/page_style.cpp
  report/plot_frame.cpp
  report/report_document.cpp
  report/residual_plot.cpp
  report/running_mean_plot.cpp
  report/set_pages.cpp
  report/spectrum_plot.cpp
  report/swing_plot.cpp
  report/table_drawing.cpp
  report/thumbnail_plot.cpp
)
gyrod_target_defaults(gyroctl_report)
target_link_libraries(gyroctl_report PUBLIC gyroctl_client gyroctl_north gyrod_core PkgConfig::CAIRO)

add_executable(gyroctl
  main.cpp
  annotate_command.cpp
  target_command.cpp
  calibrate_scale_command.cpp
  evaluate_command.cpp
  export_command.cpp
  north_command.cpp
  reading_command.cpp
  record_command.cpp
  report_command.cpp
  results_command.cpp
  start_command.cpp
  status_command.cpp
  stop_command.cpp
  wait_converged_command.cpp
  watch_command.cpp
)
# Subcommands steer gyrod and the libraries; the report's plots (gyroctl_report) compute and keep
# the build's level.
gyrod_glue_target(gyroctl)
gyrod_target_defaults(gyroctl)
target_link_libraries(gyroctl PRIVATE gyroctl_north gyroctl_client gyroctl_report CLI11::CLI11)
