#include "core/fit/robust_loss.hpp"

#include <bit>
#include <cmath>

namespace gyrod::core::fit {

RobustLossFunction::RobustLossFunction(RobustLoss loss, double huber_k, double reject_k, double scale_incr) {
  if (loss == RobustLoss::none || !(std::isfinite(scale_incr) && scale_incr > 0.0)) return;
  scale_incr_ = scale_incr;
  huber_incr_ = huber_k * scale_incr;
  reject_incr_ = reject_k * scale_incr;
}

void ResidualScaleHistogram::clear() {
  bins_.fill(0);
  count_ = 0;
}

void ResidualScaleHistogram::add(double abs_residual_incr) {
  if (!(abs_residual_incr >= 0.0)) return;  // NaN
  // The exponent and the top four mantissa bits of the double give the bin directly.
  const auto bits = std::bit_cast<std::uint64_t>(abs_residual_incr);
  const int exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  const int sub = static_cast<int>((bits >> 48) & 0xf);
  int index = (exponent - kMinExponent) * kPerOctave + sub;
  if (exponent < kMinExponent) index = 0;
  if (index >= kOctaves * kPerOctave) index = kOctaves * kPerOctave - 1;
  ++bins_[static_cast<std::size_t>(index)];
  ++count_;
}

double ResidualScaleHistogram::robust_sigma_incr() const {
  if (count_ == 0) return 0.0;
  const double half = 0.5 * static_cast<double>(count_);
  double below = 0.0;
  for (std::size_t i = 0; i < bins_.size(); ++i) {
    const double n = bins_[i];
    if (below + n >= half && n > 0) {
      const int exponent = static_cast<int>(i) / kPerOctave + kMinExponent;
      const int sub = static_cast<int>(i) % kPerOctave;
      const double lo = std::ldexp(1.0 + sub / 16.0, exponent);
      const double hi = std::ldexp(1.0 + (sub + 1) / 16.0, exponent);
      const double median = lo + (hi - lo) * (half - below) / n;
      return 1.482602218505602 * median;
    }
    below += n;
  }
  return 0.0;
}

}  // namespace gyrod::core::fit
