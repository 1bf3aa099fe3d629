#include "core/fit/time_to_target.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace gyrod::core::fit {

std::optional<double> predict_time_to_target(const TimeToTargetInput& in) {
  const FitModel& m = *in.model;
  const int ib = m.index(Param::mean);
  const double target2 = in.target_sigma_incr * in.target_sigma_incr;
  ParamMatrix c = in.covariance;
  if (!(c(ib, ib) > target2)) return 0.0;
  const double omega = in.x[m.index(Param::main_omega)];
  if (!(omega > 0.0) || !(in.noise_sigma_incr > 0.0) || !(in.sample_rate_hz > 0.0)) return std::nullopt;
  const double segment_s = 2.0 * std::numbers::pi / omega / 8.0;
  const int segments = static_cast<int>(std::ceil(in.max_periods * 8.0));
  // 4-point Gauss-Legendre on [-1, 1].
  constexpr std::array<double, 4> node = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                          0.8611363115940526};
  constexpr std::array<double, 4> weight = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                            0.3478548451374538};
  const double info_per_second = in.sample_rate_hz / (in.noise_sigma_incr * in.noise_sigma_incr);
  const int p = m.size();
  std::array<double, kMaxParams> row{};
  ParamVector j(p);
  ParamVector cj(p);
  double previous_t = in.t_now_s;
  double previous_var = c(ib, ib);
  for (int s = 0; s < segments; ++s) {
    const double a = in.t_now_s + s * segment_s;
    for (std::size_t q = 0; q < node.size(); ++q) {
      const double t = a + 0.5 * segment_s * (node[q] + 1.0);
      (void)m.value_and_gradient(in.x, t, row.data());
      for (int k = 0; k < p; ++k) j[k] = row[static_cast<std::size_t>(k)];
      if (m.has_overtone()) {
        for (Param op : {Param::over_cos, Param::over_sin, Param::over_damping, Param::over_omega}) j[m.index(op)] = 0;
      }
      const double w = info_per_second * 0.5 * segment_s * weight[q];
      cj.noalias() = c * j;
      const double denom = 1.0 + w * j.dot(cj);
      c.noalias() -= (w / denom) * cj * cj.transpose();
      const double var = c(ib, ib);
      if (var <= target2) {
        // Interpolate the crossing linearly in the variance.
        const double f = (previous_var - target2) / std::max(previous_var - var, 1e-300);
        return previous_t + f * (t - previous_t) - in.t_now_s;
      }
      previous_t = t;
      previous_var = var;
    }
  }
  return std::nullopt;
}

}  // namespace gyrod::core::fit
