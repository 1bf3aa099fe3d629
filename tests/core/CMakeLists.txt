# Tests of gyrod_core. Each area has its own folder and test binary.
gyrod_add_gtest(core_model_test SOURCES oscillation_model_test.cpp LIBS gyrod_core)
gyrod_add_gtest(core_near_miss_test SOURCES near_miss_test.cpp LIBS gyrod_core)
add_subdirectory(readout)
add_subdirectory(fit)
add_subdirectory(north)
