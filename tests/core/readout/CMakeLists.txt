# Tests of the pointer readout (core/readout). The simulator is their ground truth.
gyrod_add_gtest(core_readout_test
  SOURCES readout_config_test.cpp line_fit_test.cpp line_search_test.cpp tick_comb_test.cpp
          line_position_bound_test.cpp pointer_readout_test.cpp
          scale_calibration_test.cpp learned_background_test.cpp tick_scale_test.cpp
          tick_geometry_test.cpp tick_finder_test.cpp
  LIBS gyrod_core gyrod_sim)
# Its own binary: the counting allocator replaces its global operator new.
gyrod_add_gtest(core_readout_allocation_test SOURCES readout_allocation_test.cpp
  LIBS gyrod_core gyrod_sim gyrod_counting_allocator)
