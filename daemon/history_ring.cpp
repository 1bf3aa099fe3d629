#include "daemon/history_ring.hpp"

#include <algorithm>
#include <cmath>

namespace gyrod::daemon {

void HistoryRing::Bin::merge(const Bin& other) {
  if (other.count == 0) return;
  if (count == 0) {
    *this = other;
    return;
  }
  t_sum_s += other.t_sum_s;
  position_sum_incr += other.position_sum_incr;
  position_min_incr = std::min(position_min_incr, other.position_min_incr);
  position_max_incr = std::max(position_max_incr, other.position_max_incr);
  count += other.count;
}

HistoryRing::HistoryRing(std::size_t capacity, double first_bin_s)
    : bins_(std::max<std::size_t>(2, capacity + capacity % 2)), first_bin_s_(first_bin_s), bin_s_(first_bin_s) {}

void HistoryRing::clear() {
  size_ = 0;
  bin_s_ = first_bin_s_;
  samples_ = 0;
}

void HistoryRing::add(double t_s, double position_incr) {
  if (!std::isfinite(t_s) || !std::isfinite(position_incr)) return;
  if (size_ == 0) origin_s_ = t_s;
  // The bin this time falls into; a time before the last bin's start joins the last bin.
  auto index = static_cast<std::size_t>(std::max(0.0, std::floor((t_s - origin_s_) / bin_s_)));
  while (index >= bins_.size()) {
    merge_pairs();
    index = static_cast<std::size_t>(std::max(0.0, std::floor((t_s - origin_s_) / bin_s_)));
  }
  if (size_ > 0) index = std::max(index, size_ - 1);
  // Bins between the last used one and this one stay empty (a gap: no frames).
  while (size_ <= index) bins_[size_++] = Bin{};
  Bin& b = bins_[index];
  if (b.count == 0) {
    b = Bin{t_s, position_incr, position_incr, position_incr, 1};
  } else {
    b.merge(Bin{t_s, position_incr, position_incr, position_incr, 1});
  }
  ++samples_;
}

void HistoryRing::merge_pairs() {
  const std::size_t half = (size_ + 1) / 2;
  for (std::size_t i = 0; i < half; ++i) {
    Bin merged = bins_[2 * i];
    if (2 * i + 1 < size_) merged.merge(bins_[2 * i + 1]);
    bins_[i] = merged;
  }
  size_ = half;
  bin_s_ *= 2.0;
}

}  // namespace gyrod::daemon
