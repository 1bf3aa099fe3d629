# Tests of the oscillation fitter (core/fit, issue 4).
gyrod_add_gtest(core_fit_test
  SOURCES fit_config_test.cpp start_values_test.cpp batch_fit_test.cpp incremental_fitter_test.cpp
  LIBS gyrod_core)
