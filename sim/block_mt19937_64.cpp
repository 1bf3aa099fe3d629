#include "sim/block_mt19937_64.hpp"

namespace gyrod::sim {

namespace {

// The parameters of std::mt19937_64.
constexpr std::size_t kN = BlockMt19937_64::kStateSize;
constexpr std::size_t kM = 156;
constexpr std::uint64_t kMatrixA = 0xB5026F5AA96619E9ULL;
constexpr std::uint64_t kUpperMask = ~std::uint64_t{0} << 31;
constexpr std::uint64_t kLowerMask = ~kUpperMask;
constexpr std::uint64_t kInitMultiplier = 6364136223846793005ULL;

inline std::uint64_t twist(std::uint64_t upper, std::uint64_t lower, std::uint64_t far) {
  const std::uint64_t y = (upper & kUpperMask) | (lower & kLowerMask);
  return far ^ (y >> 1) ^ ((0 - (y & 1)) & kMatrixA);  // branch-free "odd ? A : 0"
}

}  // namespace

void BlockMt19937_64::seed(std::uint64_t value) {
  state_[0] = value;
  for (std::size_t i = 1; i < kN; ++i) {
    state_[i] = kInitMultiplier * (state_[i - 1] ^ (state_[i - 1] >> 62)) + i;
  }
  next_ = kN;
}

void BlockMt19937_64::refill() {
  std::uint64_t* x = state_.data();
  for (std::size_t k = 0; k < kN - kM; ++k) {
    x[k] = twist(x[k], x[k + 1], x[k + kM]);
  }
  for (std::size_t k = kN - kM; k < kN - 1; ++k) {
    x[k] = twist(x[k], x[k + 1], x[k + kM - kN]);
  }
  x[kN - 1] = twist(x[kN - 1], x[0], x[kM - 1]);
  for (std::size_t k = 0; k < kN; ++k) {
    std::uint64_t z = x[k];
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71D67FFFEDA60000ULL;
    z ^= (z << 37) & 0xFFF7EEE000000000ULL;
    z ^= z >> 43;
    output_[k] = z;
  }
  next_ = 0;
}

}  // namespace gyrod::sim
