#include "core/fit/residual_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace gyrod::core::fit {

namespace {
constexpr std::int64_t kMinChi2Samples = 100;
constexpr double kUpperZ = 3.09;  // the 99.9 % point of the standard normal

// The 99.9 % point of chi-square with `dof` degrees of freedom, over dof (Wilson and
// Hilferty 1931: good to a per cent from 10 degrees of freedom on). What white residuals
// give for R at most once in a thousand evaluations.
double upper_ratio(double dof) {
  const double a = 2.0 / (9.0 * dof);
  const double c = 1.0 - a + kUpperZ * std::sqrt(a);
  return c * c * c;
}
}  // namespace

void ResidualStatistics::reset(double origin_s, double base_block_s) {
  origin_s_ = origin_s;
  levels_ = base_block_s > 0.0 && std::isfinite(base_block_s) ? kLevels : 0;
  double length = base_block_s;
  for (std::size_t k = 0; k < kLevels; ++k) {
    block_s_[k] = levels_ > 0 ? length : 0.0;
    open_[k] = Block{origin_s + length, 0.0, 0};
    closed_blocks_[k] = 0;
    closed_square_sum_[k] = 0.0;
    length *= kLevelFactor;
  }
  square_sum_ = 0.0;
  count_ = 0;
  chi2_sum_ = 0.0;
  chi2_count_ = 0;
}

void ResidualStatistics::close_and_open(int level, double t_s) {
  const auto k = static_cast<std::size_t>(level);
  Block& b = open_[k];
  if (b.count > 0) {
    closed_square_sum_[k] += b.sum * b.sum / static_cast<double>(b.count);
    ++closed_blocks_[k];
  }
  // The block that holds t (gaps skip empty blocks).
  const double length = block_s_[k];
  const double index = std::floor((t_s - origin_s_) / length);
  b = Block{origin_s_ + (index + 1.0) * length, 0.0, 0};
  if (!(b.end_s > t_s)) b.end_s = t_s + length;  // rounding at a boundary
}

std::int64_t ResidualStatistics::blocks(int level) const {
  const auto k = static_cast<std::size_t>(level);
  return closed_blocks_[k] + (open_[k].count > 0 ? 1 : 0);
}

double ResidualStatistics::block_square_sum(int level) const {
  const auto k = static_cast<std::size_t>(level);
  const Block& b = open_[k];
  return closed_square_sum_[k] + (b.count > 0 ? b.sum * b.sum / static_cast<double>(b.count) : 0.0);
}

ResidualCheck evaluate_residuals(const ResidualStatistics& s, int fitted_parameters, int slow_parameters) {
  ResidualCheck c;
  const double dof = static_cast<double>(s.count() - fitted_parameters);
  if (!(dof > 0.0)) return c;
  const double used_fraction = dof / static_cast<double>(s.count());
  if (s.chi2_count() >= kMinChi2Samples) {
    c.chi2_per_dof = s.chi2_sum() / (static_cast<double>(s.chi2_count()) * used_fraction);
  }
  const double s2 = s.square_sum() / dof;
  if (!(s2 > 0.0)) return c;
  std::optional<double> previous;
  for (int k = 0; k < s.levels(); ++k) {
    const double block_dof = static_cast<double>(s.blocks(k) - slow_parameters);
    if (block_dof < kMinBlockDof) continue;
    const double ratio = s.block_square_sum(k) / (block_dof * s2);
    const double upper = upper_ratio(block_dof);
    c.level_ratio[static_cast<std::size_t>(k)] = ratio;
    if (previous && *previous > 0.0) c.growth = ratio / *previous;
    previous = ratio;
    if (!c.block_variance_ratio || ratio > *c.block_variance_ratio) {
      c.block_variance_ratio = ratio;
      c.block_s = s.block_s(k);
      c.block_significant = ratio > upper;
    }
    // R less what chance alone reaches once in a thousand: white residuals leave 1.
    c.variance_inflation = std::max(c.variance_inflation, ratio - (upper - 1.0));
  }
  return c;
}

}  // namespace gyrod::core::fit
