#pragma once
// Every sample of a measurement, (t, u) in double plus a one-byte flag: 17 bytes per
// sample. Storage comes in fixed chunks of 8192 samples; the chunks for the expected
// run length are allocated up front, so no frame allocates. A longer run allocates one
// further chunk every 8192 samples (never moving the stored samples).

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace gyrod::core::fit {

enum class SampleFlag : std::uint8_t {
  used = 0,          ///< enters the fit with full weight
  downweighted = 1,  ///< enters the fit with a Huber weight < 1
  rejected = 2,      ///< outlier of the robust loss: does not enter the fit
  invalid = 3,       ///< not finite (batch input only; the incremental fitter never stores these)
};

class SampleStore {
 public:
  static constexpr std::int64_t kChunkSamples = 8192;

  explicit SampleStore(std::int64_t reserve_samples = 0);

  void push(double t_s, double u_incr);
  void clear() { size_ = 0; }

  [[nodiscard]] std::int64_t size() const { return size_; }
  [[nodiscard]] double t(std::int64_t i) const { return chunk(i).t[offset(i)]; }
  [[nodiscard]] double u(std::int64_t i) const { return chunk(i).u[offset(i)]; }
  [[nodiscard]] SampleFlag flag(std::int64_t i) const { return chunk(i).flag[offset(i)]; }
  void set_flag(std::int64_t i, SampleFlag f) { chunks_[index(i)]->flag[offset(i)] = f; }

  /// Bytes held for samples (allocated chunks), for the memory figure.
  [[nodiscard]] std::int64_t bytes_allocated() const;

 private:
  struct Chunk {
    std::array<double, kChunkSamples> t;
    std::array<double, kChunkSamples> u;
    std::array<SampleFlag, kChunkSamples> flag;
  };
  static std::size_t index(std::int64_t i) { return static_cast<std::size_t>(i / kChunkSamples); }
  static std::size_t offset(std::int64_t i) { return static_cast<std::size_t>(i % kChunkSamples); }
  [[nodiscard]] const Chunk& chunk(std::int64_t i) const { return *chunks_[index(i)]; }

  std::vector<std::unique_ptr<Chunk>> chunks_;
  std::int64_t size_ = 0;
};

}  // namespace gyrod::core::fit
