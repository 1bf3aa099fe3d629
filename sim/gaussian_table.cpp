#include "sim/gaussian_table.hpp"

#include <cmath>

#include "core/gaussian_line.hpp"

namespace gyrod::sim {

namespace {

using core::normal_cdf;

// Inverse of the normal CDF by Newton's method from a good start; exact to double
// rounding for the probabilities used here (1/131072 .. 1 - 1/131072).
double normal_quantile(double p) {
  double z = std::sqrt(2.0) * std::erf(2.0 * p - 1.0);  // rough start, right sign
  constexpr double kInvSqrt2Pi = 0.39894228040143267794;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double density = kInvSqrt2Pi * std::exp(-0.5 * z * z);
    const double step = (normal_cdf(z) - p) / density;
    z -= step;
    if (std::abs(step) < 1e-14) {
      break;
    }
  }
  return z;
}

}  // namespace

GaussianTable::GaussianTable() {
  for (std::size_t i = 0; i < kSize / 2; ++i) {
    const double p = (static_cast<double>(i) + 0.5) / static_cast<double>(kSize);
    const auto z = static_cast<float>(normal_quantile(p));
    table_[i] = z;
    table_[kSize - 1 - i] = -z;  // exact symmetry: the samples have mean zero
  }
}

const GaussianTable& GaussianTable::instance() {
  static const GaussianTable table;
  return table;
}

template <typename Engine>
void GaussianTable::fill_from(Engine& rng, float* out, std::size_t count) const {
  std::size_t i = 0;
  while (i + 4 <= count) {
    const std::uint64_t word = rng();
    out[i + 0] = table_[static_cast<std::uint16_t>(word)];
    out[i + 1] = table_[static_cast<std::uint16_t>(word >> 16)];
    out[i + 2] = table_[static_cast<std::uint16_t>(word >> 32)];
    out[i + 3] = table_[static_cast<std::uint16_t>(word >> 48)];
    i += 4;
  }
  if (i < count) {
    std::uint64_t word = rng();
    for (; i < count; ++i) {
      out[i] = table_[static_cast<std::uint16_t>(word)];
      word >>= 16;
    }
  }
}

void GaussianTable::fill(std::mt19937_64& rng, float* out, std::size_t count) const {
  fill_from(rng, out, count);
}

void GaussianTable::fill(BlockMt19937_64& rng, float* out, std::size_t count) const {
  fill_from(rng, out, count);
}

}  // namespace gyrod::sim
