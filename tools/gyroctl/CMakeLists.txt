# gyroctl: the surveyor's and admin's client (issues 5 and 7). main.cpp registers the
# subcommands (subcommands.hpp); each lives in its own <name>_command.cpp.

# What `gyroctl north` reads and prints, apart from the command line: also used by its tests.
add_library(gyroctl_north STATIC
  north_input_json.cpp
  north_output_json.cpp
  north_sources.cpp
  north_table.cpp
)
gyrod_target_defaults(gyroctl_north)
target_link_libraries(gyroctl_north PUBLIC gyrod_core nlohmann_json::nlohmann_json)

# gyrod's socket client and what the socket subcommands show: also used by their tests.
add_library(gyroctl_client STATIC
  command_support.cpp
  export_roles.cpp
  frame_image.cpp
  gyrod_client.cpp
  interrupt_signals.cpp
  measurement_text.cpp
  results_table.cpp
  scale_report.cpp
  status_view.cpp
  terminal_screen.cpp
  text_format.cpp
  trace_plot.cpp
  usage_hints.cpp
  watch_view.cpp
)
gyrod_target_defaults(gyroctl_client)
target_link_libraries(gyroctl_client
  PUBLIC gyrod_core gyrod_capture gyrod_daemon nlohmann_json::nlohmann_json CLI11::CLI11)

add_executable(gyroctl
  main.cpp
  calibrate_scale_command.cpp
  export_command.cpp
  north_command.cpp
  record_command.cpp
  results_command.cpp
  start_command.cpp
  status_command.cpp
  stop_command.cpp
  watch_command.cpp
)
gyrod_target_defaults(gyroctl)
target_link_libraries(gyroctl PRIVATE gyroctl_north gyroctl_client CLI11::CLI11)
