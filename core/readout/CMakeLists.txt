# gyrod_core: the pointer readout; docs/readout.md explains the stages.
target_sources(gyrod_core PRIVATE
  readout_status.cpp
  readout_config.cpp
  column_profile.cpp
  line_profile_model.cpp
  line_fit.cpp
  line_search.cpp
  learned_background.cpp
  tick_comb.cpp
  tick_finder.cpp
  tick_geometry.cpp
  tick_scale.cpp
  pointer_readout.cpp
  line_position_bound.cpp
  scale_calibration.cpp
)
