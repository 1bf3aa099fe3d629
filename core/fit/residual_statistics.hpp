#pragma once
// Residual statistics of one linearisation pass, for the checks of the fit against the
// data (docs/fitter.md, "Checks"). A pass visits every stored sample in time order at
// its linearisation point, so it accumulates, at O(1) per sample and fixed memory:
// - chi-square against the readout's own sigma: sum psi^2 / sigma_i^2 over the samples
//   given with a sigma (psi = robust weight x residual);
// - batch means (the effective-sample-size method of MCMC output analysis): residual
//   block means over fixed time blocks at three block lengths. For white residuals of
//   variance s^2, n_b m_b^2 has expectation s^2 whatever the block's count n_b, so
//       R = sum_b n_b m_b^2 / ((M - q) s^2)
//   is ~1; correlated residuals (a JPEG grid crossed by the pointer, a camera drifting,
//   a step) give R > 1, and R is the factor by which they inflate the variance of a
//   mean over many blocks (N_effective = N / R). q slow parameters of the fit absorb
//   about q of the M block means' degrees of freedom.

#include <array>
#include <cstdint>
#include <optional>

namespace gyrod::core::fit {

class ResidualStatistics {
 public:
  static constexpr int kLevels = 3;
  static constexpr double kLevelFactor = 4.0;  ///< each level's blocks are 4x the previous

  /// Starts over; blocks of base_block_s x 4^k from origin_s. base_block_s <= 0: no
  /// block means (only the chi-square).
  void reset(double origin_s, double base_block_s);

  /// A sample that enters the fit: psi = robust weight x residual; sigma_incr: the
  /// readout's sigma, NaN (or <= 0) when not known. Samples come in time order.
  void add(double t_s, double psi_incr, double sigma_incr) {
    square_sum_ += psi_incr * psi_incr;
    ++count_;
    if (sigma_incr > 0.0 && sigma_incr < kHuge) {  // false for NaN
      chi2_sum_ += psi_incr * psi_incr / (sigma_incr * sigma_incr);
      ++chi2_count_;
    }
    for (int k = 0; k < levels_; ++k) {
      Block& b = open_[static_cast<std::size_t>(k)];
      if (t_s >= b.end_s) close_and_open(k, t_s);
      b.sum += psi_incr;
      ++b.count;
    }
  }

  [[nodiscard]] std::int64_t count() const { return count_; }
  [[nodiscard]] double square_sum() const { return square_sum_; }
  [[nodiscard]] std::int64_t chi2_count() const { return chi2_count_; }
  [[nodiscard]] double chi2_sum() const { return chi2_sum_; }
  [[nodiscard]] int levels() const { return levels_; }
  [[nodiscard]] double block_s(int level) const { return block_s_[static_cast<std::size_t>(level)]; }
  /// Blocks with samples so far at `level`, the open (partial) one included.
  [[nodiscard]] std::int64_t blocks(int level) const;
  /// sum_b n_b m_b^2 at `level`, the open block included (its expectation is s^2 too).
  [[nodiscard]] double block_square_sum(int level) const;

 private:
  static constexpr double kHuge = 1e30;
  struct Block {
    double end_s = 0.0;
    double sum = 0.0;
    std::int64_t count = 0;
  };
  void close_and_open(int level, double t_s);

  double origin_s_ = 0.0;
  int levels_ = 0;
  std::array<double, kLevels> block_s_{};
  std::array<Block, kLevels> open_{};
  std::array<std::int64_t, kLevels> closed_blocks_{};
  std::array<double, kLevels> closed_square_sum_{};
  double square_sum_ = 0.0;
  std::int64_t count_ = 0;
  double chi2_sum_ = 0.0;
  std::int64_t chi2_count_ = 0;
};

/// What the residual statistics say (evaluate_residuals).
struct ResidualCheck {
  /// sum psi^2 / sigma^2 per degree of freedom; absent with fewer than 100 samples
  /// given with a sigma.
  std::optional<double> chi2_per_dof;
  /// The largest batch-means ratio R over the levels with enough blocks, its block length
  /// and whether white residuals would reach it less than once in a thousand times (R
  /// above chi-square's 99.9 % point over its M - q degrees of freedom); absent when no
  /// level has enough blocks.
  std::optional<double> block_variance_ratio;
  double block_s = 0.0;
  bool block_significant = false;
  /// R at every level (block_s x 4^k), where it has enough blocks.
  std::array<std::optional<double>, ResidualStatistics::kLevels> level_ratio{};
  /// R of the longest level with enough blocks over R of the next shorter one: ~1 once the
  /// blocks are longer than the residuals' correlation (R has reached the variance
  /// inflation of a long mean); up to 4 (the block factor) for a trend or a step, whose
  /// block means grow with the block; absent with fewer than two such levels.
  std::optional<double> growth;
  /// The variance inflation for the sigmas: max(1, R - (R_99.9 - 1)) at the level where
  /// that is largest, R_99.9 that 99.9 % point: white residuals leave it at 1 but for
  /// about one evaluation in a thousand per level, correlated ones raise it to R less
  /// what chance alone could add (1.5 at 16 degrees of freedom, 0.5 at 100).
  double variance_inflation = 1.0;
};

/// Levels need at least this many block degrees of freedom (M - q) to count.
inline constexpr int kMinBlockDof = 16;

/// `fitted_parameters` p (for s^2 = sum psi^2 / (n - p)), `slow_parameters` q (those that
/// vary slowly with time and absorb block means: b, d, a1, a2, lam, w).
[[nodiscard]] ResidualCheck evaluate_residuals(const ResidualStatistics& s, int fitted_parameters, int slow_parameters);

}  // namespace gyrod::core::fit
