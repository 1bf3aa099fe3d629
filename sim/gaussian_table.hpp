#pragma once
// Fast standard-normal samples for per-pixel sensor noise. A renderer needs ~300 000
// samples per 640x480 frame at >= 500 frames/s; std::normal_distribution costs
// ~15 ns each (4.5 ms per frame). Instead, 16 bits of a std::mt19937_64 word index a
// table of the normal distribution's quantiles at the 65 536 bin centres: one word
// gives four samples. The distribution is exact to the table's resolution and is
// truncated at |z| = 4.3 (probability 2e-5), which 8-bit quantisation hides anyway.

#include <array>
#include <cstdint>
#include <random>

#include "sim/block_mt19937_64.hpp"

namespace gyrod::sim {

class GaussianTable {
 public:
  static constexpr std::size_t kSize = 65536;

  /// The process-wide table (built once, ~10 ms).
  static const GaussianTable& instance();

  [[nodiscard]] float quantile(std::uint16_t index) const { return table_[index]; }

  /// Fills `out[0..count)` with independent N(0,1) samples drawn from `rng` (four per
  /// 64-bit word; a count not a multiple of four discards the last word's rest).
  void fill(std::mt19937_64& rng, float* out, std::size_t count) const;
  /// The same samples from the same seed, faster (the renderer's noise).
  void fill(BlockMt19937_64& rng, float* out, std::size_t count) const;

 private:
  GaussianTable();
  template <typename Engine>
  void fill_from(Engine& rng, float* out, std::size_t count) const;
  std::array<float, kSize> table_{};
};

}  // namespace gyrod::sim
