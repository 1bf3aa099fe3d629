# Tests of gyrod_core. Each area has its own folder and test binary.
# Test bodies here run Eigen/OpenCV numerics inline: the build type's optimisation
# (cmake/GyrodCompileOptions.cmake).
set(GYROD_TEST_BODIES_RUN_NUMERICS ON)
gyrod_add_gtest(core_model_test SOURCES oscillation_model_test.cpp LIBS gyrod_core)
gyrod_add_gtest(core_near_miss_test SOURCES near_miss_test.cpp LIBS gyrod_core)
add_subdirectory(readout)
add_subdirectory(fit)
add_subdirectory(north)
