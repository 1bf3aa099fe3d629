// The renderer's block generator gives std::mt19937_64's sequence, word for word.
#include "sim/block_mt19937_64.hpp"

#include <random>

#include <gtest/gtest.h>

#include "sim/gaussian_table.hpp"

namespace gyrod::sim {
namespace {

TEST(BlockMt19937_64, SameSequenceAsTheStandardEngine) {
  for (const std::uint64_t seed : {0ULL, 1ULL, 5489ULL, 0x9E3779B97F4A7C15ULL, ~0ULL}) {
    std::mt19937_64 reference(seed);
    BlockMt19937_64 block(seed);
    for (int i = 0; i < 5000; ++i) {  // across several refills (312 words each)
      ASSERT_EQ(block(), reference()) << "seed " << seed << ", word " << i;
    }
  }
}

TEST(BlockMt19937_64, ReseedingRestartsTheSequence) {
  BlockMt19937_64 block(7);
  const std::uint64_t first = block();
  for (int i = 0; i < 400; ++i) (void)block();
  block.seed(7);
  EXPECT_EQ(block(), first);
}

TEST(BlockMt19937_64, GaussianSamplesMatchTheStandardEngines) {
  std::mt19937_64 reference(31);
  BlockMt19937_64 block(31);
  std::vector<float> a(1283);  // not a multiple of four: the tail word is discarded alike
  std::vector<float> b(1283);
  for (int row = 0; row < 3; ++row) {
    GaussianTable::instance().fill(reference, a.data(), a.size());
    GaussianTable::instance().fill(block, b.data(), b.size());
    ASSERT_EQ(a, b) << "row " << row;
  }
}

}  // namespace
}  // namespace gyrod::sim
