# tests of core/north
gyrod_add_gtest(core_north_test
  SOURCES angle_gon_test.cpp input_values_test.cpp north_plan_test.cpp north_solver_test.cpp
          paper_values_test.cpp jacobian_test.cpp monte_carlo_test.cpp tracking_north_test.cpp
  LIBS gyrod_core)
