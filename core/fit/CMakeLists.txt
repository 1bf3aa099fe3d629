# gyrod_core: the oscillation fitter (docs/fitter.md).
target_sources(gyrod_core PRIVATE
  fit_config.cpp
  fit_model.cpp
  robust_loss.cpp
  normal_equations.cpp
  normal_solve.cpp
  sample_store.cpp
  bin_means.cpp
  start_values.cpp
  least_squares.cpp
  overtone_search.cpp
  estimate_report.cpp
  kind_check.cpp
  residual_statistics.cpp
  rejection_runs.cpp
  batch_fit.cpp
  time_to_target.cpp
  systematic_field.cpp
  incremental_fitter.cpp
  synthetic_series.cpp
  cramer_rao.cpp
  readings_fit.cpp        # w1K and the tracking mean from the circle readings
  synthetic_readings.cpp  # simulated circle readings of a tracking run
)
