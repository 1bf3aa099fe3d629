#include "core/north/monte_carlo.hpp"

#include <cmath>
#include <random>

#include "core/north/angle_gon.hpp"

namespace gyrod::core::north {

namespace {

// Welford's running mean and variance of the deviations from the nominal value.
struct Running {
  double mean = 0.0;
  double m2 = 0.0;
  void add(double x, std::size_t n) {
    const double delta = x - mean;
    mean += delta / static_cast<double>(n);
    m2 += delta * (x - mean);
  }
};

double deviation(OutputKind kind, double sample, double nominal) {
  return kind == OutputKind::value ? sample - nominal : normalize_difference_gon(sample - nominal);
}

}  // namespace

MonteCarloResult monte_carlo_north(const NorthPlan& plan, int scale_sign, const InputValues<double>& values,
                                   const InputValues<double>& sigmas, const OutputValues<double>& nominal,
                                   const MonteCarloOptions& options) {
  MonteCarloResult result;
  if (options.samples == 0) return result;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::array<Running, kOutputCount> running{};
  InputValues<double> x{};
  for (std::size_t s = 0; s < options.samples; ++s) {
    for (std::size_t j = 0; j < kInputCount; ++j) {
      x[j] = sigmas[j] > 0.0 ? values[j] + sigmas[j] * normal(rng) : values[j];
    }
    const OutputValues<double> y = evaluate_north(plan, scale_sign, x);
    bool finite = true;
    for (std::size_t i = 0; i < kOutputCount; ++i) {
      if (nominal[i] && !(y[i] && std::isfinite(*y[i]))) finite = false;
    }
    if (!finite) {
      ++result.rejected;
      continue;
    }
    ++result.samples;
    for (std::size_t i = 0; i < kOutputCount; ++i) {
      if (nominal[i])
        running[i].add(deviation(output_kind(static_cast<OutputId>(i)), *y[i], *nominal[i]), result.samples);
    }
  }
  if (result.samples < 2) return result;
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    if (!nominal[i]) continue;
    const auto kind = output_kind(static_cast<OutputId>(i));
    double mean = *nominal[i] + running[i].mean;
    if (kind == OutputKind::direction) mean = normalize_direction_gon(mean);
    if (kind == OutputKind::difference) mean = normalize_difference_gon(mean);
    result.outputs[i] =
        MonteCarloEstimate{.mean = mean, .sigma = std::sqrt(running[i].m2 / static_cast<double>(result.samples - 1))};
  }
  return result;
}

}  // namespace gyrod::core::north
