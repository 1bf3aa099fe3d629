#pragma once
// The robust loss of the fit, against bumps and misreads: Huber's loss beyond huber_k
// robust sigmas, and rejection (weight 0, flagged) beyond reject_k. The robust sigma is
// 1.4826 x the median absolute residual, which outliers barely move. With huber_k = 3,
// Gaussian residuals are all but untouched (0.3 % of them mildly down-weighted), so the
// fit stays at the Cramer-Rao bound on clean data.

#include <array>
#include <cstdint>

#include "core/fit/fit_config.hpp"

namespace gyrod::core::fit {

class RobustLossFunction {
 public:
  /// `scale_incr` <= 0 or not finite means "no scale known yet": plain least squares.
  RobustLossFunction(RobustLoss loss, double huber_k, double reject_k, double scale_incr);
  /// Plain least squares.
  RobustLossFunction() = default;

  struct Value {
    double weight;  ///< IRLS weight psi(r)/r, in [0, 1]
    double loss;    ///< rho(r) in incr^2 (r^2/2 in the quadratic part); constant when rejected
    bool rejected;
  };
  [[nodiscard]] Value operator()(double residual_incr) const {
    const double a = residual_incr < 0.0 ? -residual_incr : residual_incr;
    if (a <= huber_incr_) return {1.0, 0.5 * residual_incr * residual_incr, false};
    if (a <= reject_incr_) return {huber_incr_ / a, huber_incr_ * a - 0.5 * huber_incr_ * huber_incr_, false};
    return {0.0, huber_incr_ * reject_incr_ - 0.5 * huber_incr_ * huber_incr_, true};
  }

  [[nodiscard]] bool active() const { return huber_incr_ < kUnbounded; }
  [[nodiscard]] double scale_incr() const { return scale_incr_; }

 private:
  static constexpr double kUnbounded = 1e300;
  double huber_incr_ = kUnbounded;
  double reject_incr_ = kUnbounded;
  double scale_incr_ = 0.0;
};

/// A fixed-size log histogram of |residual| (16 bins per octave from 2^-40 to 2^20 incr)
/// for the median absolute residual in one pass, without storing residuals or sorting.
/// Accurate to ~1 % of the median, plenty for setting robust thresholds.
class ResidualScaleHistogram {
 public:
  void clear();
  void add(double abs_residual_incr);
  [[nodiscard]] std::int64_t count() const { return count_; }
  /// 1.4826 x median |residual| (the Gaussian sigma for Gaussian residuals); 0 if empty.
  [[nodiscard]] double robust_sigma_incr() const;

 private:
  static constexpr int kMinExponent = -40;
  static constexpr int kOctaves = 60;
  static constexpr int kPerOctave = 16;
  std::array<std::uint32_t, std::size_t{kOctaves} * kPerOctave> bins_{};
  std::int64_t count_ = 0;
};

}  // namespace gyrod::core::fit
