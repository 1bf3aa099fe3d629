# gyrod_core: north sources are added here (target_sources(gyrod_core PRIVATE ...)).
# Calibration constants, gyro north, azimuth and their uncertainties.
target_sources(gyrod_core PRIVATE
  angle_gon.cpp
  north_inputs.cpp
  north_plan.cpp
  north_model.cpp
  linear_propagation.cpp
  monte_carlo.cpp
  north_solver.cpp
)
