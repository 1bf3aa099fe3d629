#pragma once
// Sufficient statistics for the start values: the samples' count, time sum and position
// sum in bins of equal length on the real timestamps. The linear prediction (44) needs
// evenly spaced values; bin means are (empty bins, from gaps, are skipped), and they
// average the readout noise down so that the second difference of the signal stands
// out (NOTES.md: on raw 25 fps samples it drowns). Bounded: when all bins are used,
// neighbours merge pairwise and the bin length doubles.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace gyrod::core::fit {

class BinMeans {
 public:
  struct Bin {
    double count = 0.0;
    double sum_t_s = 0.0;
    double sum_u_incr = 0.0;
    double sum_t2_s2 = 0.0;  ///< sum of t^2: the spread of the times within the bin
    [[nodiscard]] double mean_t_s() const { return sum_t_s / count; }
    [[nodiscard]] double mean_u_incr() const { return sum_u_incr / count; }
    /// Variance of the sample times in the bin (for the curvature of the bin average).
    [[nodiscard]] double var_t_s2() const {
      const double m = mean_t_s();
      return std::max(0.0, sum_t2_s2 / count - m * m);
    }
  };

  /// Bins of `bin_s` seconds, the first centred on `origin_s`; at most `capacity` bins.
  explicit BinMeans(double bin_s = 1.0, double origin_s = 0.0, int capacity = 4096);

  void add(double t_s, double u_incr);
  /// Empties the bins and starts over with a new length and origin.
  void reset(double bin_s, double origin_s);

  [[nodiscard]] int size() const { return static_cast<int>(bins_.size()); }  ///< up to the last filled bin
  [[nodiscard]] const Bin& operator[](int k) const { return bins_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] double bin_s() const { return bin_s_; }
  [[nodiscard]] std::int64_t bytes_allocated() const {
    return static_cast<std::int64_t>(bins_.capacity() * sizeof(Bin));
  }
  /// Nominal centre of bin k: bins are evenly spaced by bin_s().
  [[nodiscard]] double centre_s(int k) const { return origin_s_ + (k + 0.5) * bin_s_ - offset_s_; }

 private:
  void merge_pairs();

  double bin_s_;
  double origin_s_;
  double offset_s_;
  std::size_t capacity_;
  std::vector<Bin> bins_;
};

}  // namespace gyrod::core::fit
