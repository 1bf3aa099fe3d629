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

add_executable(gyroctl
  main.cpp
  north_command.cpp
)
gyrod_target_defaults(gyroctl)
target_link_libraries(gyroctl PRIVATE gyroctl_north CLI11::CLI11)
