#pragma once
// The running measurement's recent history for HISTORY (docs/protocol.md): the
// positions in time bins, each with its mean time, mean, minimum and maximum position,
// so that a client that connects mid-measurement (gyroctl watch) sees the whole swing.
// Bounded and allocation-free after construction: a fixed number of bins; when they
// are all used, neighbours merge pairwise and the bin width doubles, so the ring covers
// any length of measurement at a resolution of at least capacity/2 bins. O(1) per
// frame, O(capacity) once per doubling. Lives in the socket thread, fed by its frame
// events: the processing thread does nothing for it.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gyrod::daemon {

class HistoryRing {
 public:
  struct Bin {
    double t_sum_s = 0.0;
    double position_sum_incr = 0.0;
    double position_min_incr = 0.0;
    double position_max_incr = 0.0;
    std::int64_t count = 0;

    [[nodiscard]] double t_s() const { return t_sum_s / static_cast<double>(count); }
    [[nodiscard]] double position_incr() const { return position_sum_incr / static_cast<double>(count); }
    void merge(const Bin& other);
  };

  /// `capacity` bins (even, >= 2), the first `first_bin_s` wide.
  explicit HistoryRing(std::size_t capacity = 1024, double first_bin_s = 0.2);

  void clear();
  /// A position at `t_s` (s since the measurement's first frame, not decreasing).
  void add(double t_s, double position_incr);

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return bins_.size(); }
  [[nodiscard]] const Bin& bin(std::size_t i) const { return bins_[i]; }
  [[nodiscard]] double bin_s() const { return bin_s_; }
  [[nodiscard]] std::int64_t samples() const { return samples_; }

 private:
  void merge_pairs();

  std::vector<Bin> bins_;
  std::size_t size_ = 0;
  double first_bin_s_;
  double bin_s_;
  double origin_s_ = 0.0;  ///< bins start at origin + k * bin_s
  std::int64_t samples_ = 0;
};

}  // namespace gyrod::daemon
