// The tick comb: amplitude and position modulo the pitch, masks, wrapping.
#include "core/readout/tick_comb.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/readout/line_profile_model.hpp"

namespace gyrod::core::readout {
namespace {

std::vector<double> comb_profile(int width, double offset, double pitch, double depth_dn, double pointer_at = -1.0) {
  std::vector<double> p(static_cast<std::size_t>(width), 0.0);
  for (int x = 0; x < width; ++x) {
    double dip = 0.0;
    for (double t = offset - pitch; t < width + pitch; t += pitch) dip += pixel_integrated_line(x, t, 0.45);
    double v = (190.0 + 0.05 * x) - depth_dn * dip;  // a gradient must not matter
    if (pointer_at >= 0.0) v -= 95.0 * pixel_integrated_line(x, pointer_at, 1.5);
    p[static_cast<std::size_t>(x)] = v;
  }
  return p;
}

TEST(TickComb, MeasuresOffsetModuloPitch) {
  TickComb comb;
  comb.configure(15.625, 640);
  for (double offset : {0.0, 3.3, 7.9, 15.2}) {
    const auto p = comb_profile(640, offset, 15.625, 60.0);
    const auto m = comb.measure(p, {0, 640}, {}, Polarity::dark);
    ASSERT_TRUE(m.valid);
    EXPECT_NEAR(wrap_to_pitch(m.offset_px - offset, 15.625), 0.0, 0.01) << offset;
    // Fundamental of a comb of 0.45-px lines 60 DN deep: 2 * area / pitch ~ 8.7 DN.
    EXPECT_NEAR(m.amplitude_dn, 2.0 * 60.0 * 0.45 * 2.5066 / 15.625, 0.6);
  }
}

TEST(TickComb, NoTicksNoAmplitude) {
  TickComb comb;
  comb.configure(15.625, 640);
  const auto p = comb_profile(640, 0.0, 15.625, 0.0, 320.4);
  const auto m = comb.measure(p, {0, 640}, {300, 341}, Polarity::dark);
  EXPECT_LT(m.amplitude_dn, 0.05);
}

TEST(TickComb, ExcludingThePointerKeepsThePhase) {
  TickComb comb;
  comb.configure(15.625, 640);
  const auto p = comb_profile(640, 5.0, 15.625, 20.0, 333.0);
  const auto with = comb.measure(p, {0, 640}, {}, Polarity::dark);
  const auto without = comb.measure(p, {0, 640}, {323, 344}, Polarity::dark);
  EXPECT_NEAR(wrap_to_pitch(without.offset_px - 5.0, 15.625), 0.0, 0.005);
  EXPECT_GT(std::abs(wrap_to_pitch(with.offset_px - 5.0, 15.625)),
            std::abs(wrap_to_pitch(without.offset_px - 5.0, 15.625)));
}

TEST(TickComb, OneStrayLineIsNoComb) {
  TickComb comb;
  comb.configure(15.625, 640);
  auto p = comb_profile(640, 0.0, 15.625, 0.0, 450.0);  // a second line, no ticks
  EXPECT_FALSE(comb.detect(p, {0, 640}, {300, 341}, Polarity::dark, 0.15).valid);
  const auto ticks = comb_profile(640, 4.0, 15.625, 20.0, 450.0);
  const auto m = comb.detect(ticks, {0, 640}, {440, 461}, Polarity::dark, 0.15);
  EXPECT_TRUE(m.valid);
  EXPECT_NEAR(wrap_to_pitch(m.offset_px - 4.0, 15.625), 0.0, 0.01);
}

TEST(TickComb, MasksColumnsNearTicks) {
  TickComb comb;
  comb.configure(10.0, 100);
  std::vector<std::uint8_t> use(100, 1);
  comb.mask_ticks(3.5, 1.0, use);
  for (int x = 0; x < 100; ++x) {
    const double d = std::abs(wrap_to_pitch(x - 3.5, 10.0));
    EXPECT_EQ(use[static_cast<std::size_t>(x)], d < 1.0 ? 0 : 1) << x;
  }
}

TEST(TickComb, WrapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_to_pitch(7.0, 10.0), -3.0);
  EXPECT_DOUBLE_EQ(wrap_to_pitch(5.0, 10.0), 5.0);
  EXPECT_DOUBLE_EQ(wrap_to_pitch(-5.0, 10.0), 5.0);
  EXPECT_DOUBLE_EQ(wrap_to_pitch(-23.0, 10.0), -3.0);
}

}  // namespace
}  // namespace gyrod::core::readout
