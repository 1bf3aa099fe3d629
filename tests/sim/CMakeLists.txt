# Test bodies here run Eigen/OpenCV numerics inline: the build type's optimisation
# (cmake/GyrodCompileOptions.cmake).
set(GYROD_TEST_BODIES_RUN_NUMERICS ON)
gyrod_add_gtest(sim_test
  SOURCES display_renderer_test.cpp display_renderer_scenes_test.cpp scene_geometry_test.cpp
          measurement_simulator_test.cpp params_json_test.cpp gaussian_table_test.cpp block_mt19937_64_test.cpp
          physical_gyro_test.cpp
  LIBS gyrod_sim)
