#include "core/fit/bin_means.hpp"

#include <cmath>

namespace gyrod::core::fit {

BinMeans::BinMeans(double bin_s, double origin_s, int capacity)
    : bin_s_(bin_s),
      origin_s_(origin_s),
      offset_s_(0.5 * bin_s),
      capacity_(static_cast<std::size_t>(capacity + capacity % 2)) {
  bins_.reserve(capacity_);
}

void BinMeans::reset(double bin_s, double origin_s) {
  bins_.clear();
  bin_s_ = bin_s;
  origin_s_ = origin_s;
  offset_s_ = 0.5 * bin_s;
}

void BinMeans::add(double t_s, double u_incr) {
  const double rel = t_s - origin_s_ + offset_s_;
  auto k = static_cast<std::int64_t>(std::floor(rel / bin_s_));
  if (k < 0) k = 0;
  while (static_cast<std::size_t>(k) >= capacity_) {
    merge_pairs();
    k = static_cast<std::int64_t>(std::floor(rel / bin_s_));
  }
  const auto index = static_cast<std::size_t>(k);
  if (index >= bins_.size()) bins_.resize(index + 1);  // within the reserved capacity
  Bin& b = bins_[index];
  b.count += 1.0;
  b.sum_t_s += t_s;
  b.sum_u_incr += u_incr;
  b.sum_t2_s2 += t_s * t_s;
}

void BinMeans::merge_pairs() {
  // Bins (2j, 2j+1) of length B become bin j of length 2B; the absolute bin edges keep
  // their offset, so floor((t + offset) / 2B) finds the merged bin.
  const std::size_t merged = (bins_.size() + 1) / 2;
  for (std::size_t j = 0; j < merged; ++j) {
    Bin m = bins_[2 * j];
    if (2 * j + 1 < bins_.size()) {
      const Bin& o = bins_[2 * j + 1];
      m.count += o.count;
      m.sum_t_s += o.sum_t_s;
      m.sum_u_incr += o.sum_u_incr;
      m.sum_t2_s2 += o.sum_t2_s2;
    }
    bins_[j] = m;
  }
  bins_.resize(merged);
  bin_s_ *= 2.0;
}

}  // namespace gyrod::core::fit
