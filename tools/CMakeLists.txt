# Command-line tools.
add_executable(gyrosim gyrosim.cpp gyrosim_set_up.cpp)
gyrod_target_defaults(gyrosim)
target_link_libraries(gyrosim PRIVATE gyrod_sim gyrod_capture CLI11::CLI11)
gyrod_glue_target(gyrosim)  # it renders through gyrod_sim; its own code parses options
add_subdirectory(gyroctl)
