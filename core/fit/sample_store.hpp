#pragma once
// Every sample of a measurement, (t, u) in double, the readout's sigma in float (NaN:
// not known) and a one-byte flag: 21 bytes per sample. Storage comes in fixed chunks of 8192 samples; the chunks for
// the expected run length are allocated up front, so no frame allocates. A longer run allocates one further chunk every
// 8192 samples (never moving the stored samples).

#include <array>
#include <cstdint>
#include <limits>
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

  /// `sigma_incr`: the readout's 1-sigma of u, NaN when not known.
  void push(double t_s, double u_incr, float sigma_incr = std::numeric_limits<float>::quiet_NaN());
  void clear() { size_ = 0; }

  [[nodiscard]] std::int64_t size() const { return size_; }
  [[nodiscard]] double t(std::int64_t i) const { return chunk(i).t[offset(i)]; }
  [[nodiscard]] double u(std::int64_t i) const { return chunk(i).u[offset(i)]; }
  [[nodiscard]] float sigma(std::int64_t i) const { return chunk(i).sigma[offset(i)]; }
  [[nodiscard]] SampleFlag flag(std::int64_t i) const {
    return static_cast<SampleFlag>(static_cast<std::uint8_t>(chunk(i).flag[offset(i)]) & kFlagMask);
  }
  /// Sets the flag of the latest pass; the arrival mark stays.
  void set_flag(std::int64_t i, SampleFlag f) {
    auto& byte = chunks_[index(i)]->flag[offset(i)];
    byte = static_cast<SampleFlag>((static_cast<std::uint8_t>(byte) & kArrivalRejected) | static_cast<std::uint8_t>(f));
  }
  /// Whether the robust loss rejected the sample when it arrived (kept for the recent
  /// window of docs/fitter.md, "Checks"; later passes may judge it otherwise).
  [[nodiscard]] bool rejected_on_arrival(std::int64_t i) const {
    return (static_cast<std::uint8_t>(chunk(i).flag[offset(i)]) & kArrivalRejected) != 0;
  }
  void mark_rejected_on_arrival(std::int64_t i) {
    auto& byte = chunks_[index(i)]->flag[offset(i)];
    byte = static_cast<SampleFlag>(static_cast<std::uint8_t>(byte) | kArrivalRejected);
  }

  /// Bytes held for samples (allocated chunks), for the memory figure.
  [[nodiscard]] std::int64_t bytes_allocated() const;

 private:
  static constexpr std::uint8_t kArrivalRejected = 0x80;
  static constexpr std::uint8_t kFlagMask = 0x7f;
  struct Chunk {
    std::array<double, kChunkSamples> t;
    std::array<double, kChunkSamples> u;
    std::array<float, kChunkSamples> sigma;
    std::array<SampleFlag, kChunkSamples> flag;
  };
  static std::size_t index(std::int64_t i) { return static_cast<std::size_t>(i / kChunkSamples); }
  static std::size_t offset(std::int64_t i) { return static_cast<std::size_t>(i % kChunkSamples); }
  [[nodiscard]] const Chunk& chunk(std::int64_t i) const { return *chunks_[index(i)]; }

  std::vector<std::unique_ptr<Chunk>> chunks_;
  std::int64_t size_ = 0;
};

}  // namespace gyrod::core::fit
