#include "core/fit/residual_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace gyrod::core::fit {

namespace {
constexpr std::int64_t kMinChi2Samples = 100;
constexpr double kInflationShrink = 2.0;  // standard errors of R taken off before inflating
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
  for (int k = 0; k < s.levels(); ++k) {
    const double block_dof = static_cast<double>(s.blocks(k) - slow_parameters);
    if (block_dof < kMinBlockDof) continue;
    const double ratio = s.block_square_sum(k) / (block_dof * s2);
    const double standard_error = std::sqrt(2.0 / block_dof);
    if (!c.block_variance_ratio || ratio > *c.block_variance_ratio) {
      c.block_variance_ratio = ratio;
      c.block_s = s.block_s(k);
      c.block_z = (ratio - 1.0) / standard_error;
    }
    c.variance_inflation = std::max(c.variance_inflation, ratio - kInflationShrink * standard_error);
  }
  return c;
}

}  // namespace gyrod::core::fit
