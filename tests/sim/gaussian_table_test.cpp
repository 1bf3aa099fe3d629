#include "sim/gaussian_table.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace gyrod::sim {
namespace {

TEST(GaussianTable, SamplesAreStandardNormal) {
  std::mt19937_64 rng(5);
  std::vector<float> z(1 << 20);
  GaussianTable::instance().fill(rng, z.data(), z.size());
  double sum = 0.0;
  double sum_sq = 0.0;
  double sum_4 = 0.0;
  std::size_t beyond_2 = 0;
  for (float v : z) {
    sum += v;
    sum_sq += v * v;
    sum_4 += static_cast<double>(v) * v * v * v;
    beyond_2 += std::abs(v) > 2.0F;
  }
  const double n = static_cast<double>(z.size());
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(sum_sq / n, 1.0, 0.005);
  EXPECT_NEAR(sum_4 / n, 3.0, 0.05);                              // kurtosis of a normal
  EXPECT_NEAR(static_cast<double>(beyond_2) / n, 0.0455, 0.001);  // two-sided tail at 2 sigma
}

TEST(GaussianTable, QuantilesAreSymmetricAndOrdered) {
  const auto& t = GaussianTable::instance();
  for (std::uint32_t i = 1; i < GaussianTable::kSize; ++i) {
    ASSERT_LT(t.quantile(static_cast<std::uint16_t>(i - 1)), t.quantile(static_cast<std::uint16_t>(i)));
  }
  EXPECT_EQ(t.quantile(0), -t.quantile(65535));
  EXPECT_NEAR(t.quantile(32768), 1.9e-5, 1e-6);  // the bin just above the median
}

TEST(GaussianTable, FillHandlesCountsNotMultipleOfFour) {
  std::mt19937_64 a(9);
  std::mt19937_64 b(9);
  std::vector<float> x(7, 99.0F);
  std::vector<float> y(8, 99.0F);
  GaussianTable::instance().fill(a, x.data(), x.size());
  GaussianTable::instance().fill(b, y.data(), y.size());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(x[i], y[i]);
  for (float v : x) EXPECT_LT(std::abs(v), 5.0F);
}

}  // namespace
}  // namespace gyrod::sim
