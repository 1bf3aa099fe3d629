#include "core/fit/cramer_rao.hpp"

#include <array>
#include <cmath>

#include "core/fit/least_squares.hpp"
#include "core/fit/normal_solve.hpp"

namespace gyrod::core::fit {

ParamVector parameters_of(const FitModel& model, const OscillationModel& signal) {
  ParamVector x = ParamVector::Zero(model.size());
  x[model.index(Param::mean)] = signal.mean_incr;
  if (model.has_drift()) x[model.index(Param::drift)] = signal.drift_incr_per_s;
  auto put = [&](const DampedCosine& d, Param c, Param s, Param lam, Param w) {
    x[model.index(c)] = d.amplitude_incr * std::cos(d.phase_rad);
    x[model.index(s)] = -d.amplitude_incr * std::sin(d.phase_rad);
    x[model.index(lam)] = d.damping_per_s;
    x[model.index(w)] = d.omega_rad_s;
  };
  put(signal.main, Param::main_cos, Param::main_sin, Param::main_damping, Param::main_omega);
  if (model.has_overtone())
    put(signal.overtone, Param::over_cos, Param::over_sin, Param::over_damping, Param::over_omega);
  return x;
}

FitModel model_for(const FitConfig& config, const OscillationModel& signal) {
  return FitModel(config.fit_drift, config.fit_overtone && signal.overtone.amplitude_incr != 0.0);
}

std::optional<CramerRaoBound> cramer_rao_bound(const OscillationModel& signal, std::span<const double> t_s,
                                               double noise_sigma_incr, const FitConfig& config) {
  const FitModel model = model_for(config, signal);
  const ParamVector x = parameters_of(model, signal);
  const DataNormalMatrix n = data_normal_matrix(model, WeightedSamples{t_s, t_s, {}}, x);
  ParamMatrix information = n.jtwj / (noise_sigma_incr * noise_sigma_incr);
  PriorRows::from_config(model, config).add_information(information);
  CramerRaoBound out;
  ParamVector step;
  if (!solve_normal_equations(information, ParamVector::Zero(model.size()), 0.0, step, &out.covariance)) {
    return std::nullopt;
  }
  out.sigma_mean_incr = std::sqrt(out.covariance(model.index(Param::mean), model.index(Param::mean)));
  out.sigma_omega_rad_s = std::sqrt(out.covariance(model.index(Param::main_omega), model.index(Param::main_omega)));
  return out;
}

}  // namespace gyrod::core::fit
