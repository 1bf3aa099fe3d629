#pragma once
// std::mt19937_64, bit for bit (the standard fixes its sequence: [rand.eng.mers]), seeded
// by one value, generating and tempering its 312 words a block at a time in plain loops
// the compiler vectorises. libstdc++ tempers word by word and does the twist in scalar
// code: it was a third of the renderer's time (the sensor noise of one 640x480 frame
// takes 77 000 words).

#include <array>
#include <cstdint>

namespace gyrod::sim {

class BlockMt19937_64 {
 public:
  using result_type = std::uint64_t;
  static constexpr std::size_t kStateSize = 312;

  explicit BlockMt19937_64(std::uint64_t seed) { this->seed(seed); }

  /// As std::mt19937_64::seed(value).
  void seed(std::uint64_t value);

  std::uint64_t operator()() {
    if (next_ == kStateSize) {
      refill();
    }
    return output_[next_++];
  }

  static constexpr std::uint64_t min() { return 0; }
  static constexpr std::uint64_t max() { return ~std::uint64_t{0}; }

 private:
  void refill();  // twist the state and temper the next 312 outputs

  std::array<std::uint64_t, kStateSize> state_{};
  std::array<std::uint64_t, kStateSize> output_{};
  std::size_t next_ = kStateSize;
};

}  // namespace gyrod::sim
