// The tick finder (core/readout/tick_finder.cpp) on synthetic column profiles: a comb of
// Gaussian ticks on a flat ground, with the defects a camera shows one tick at a time.
#include "core/readout/tick_finder.hpp"

#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace gyrod::core::readout {
namespace {

constexpr int kWidth = 640;
constexpr double kPitchPx = 14.23;
constexpr double kZeroPx = 331.37;
constexpr double kGroundDn = 180.0;
constexpr double kDepthDn = 80.0;

// Dark ticks of sigma 0.8 px at kZeroPx + k kPitchPx, pixel-integrated (as a sensor sees them).
std::vector<double> comb_profile(double tick_sigma_px = 0.8) {
  std::vector<double> p(kWidth, kGroundDn);
  for (int k = -30; k <= 30; ++k) {
    const double c = kZeroPx + k * kPitchPx;
    for (int x = 0; x < kWidth; ++x) {
      const double a = (x - 0.5 - c) / (std::sqrt(2.0) * tick_sigma_px);
      const double b = (x + 0.5 - c) / (std::sqrt(2.0) * tick_sigma_px);
      p[static_cast<std::size_t>(x)] -= kDepthDn * 0.5 * (std::erf(b) - std::erf(a)) * tick_sigma_px * 2.5066;
    }
  }
  return p;
}

int run_finder(const std::vector<double>& profile, std::vector<FoundTick>& out) {
  TickFinderOptions options;
  options.nominal_pitch_px = kPitchPx;
  options.zero_hint_px = kZeroPx;
  options.columns = {0, kWidth};
  std::vector<double> scratch(profile.size());
  out.assign(160, FoundTick{});
  return find_ticks(profile, options, out, scratch);
}

TEST(TickFinder, NumbersEveryTickFromTheZeroHint) {
  std::vector<FoundTick> ticks;
  const int n = run_finder(comb_profile(), ticks);
  ASSERT_GE(n, 40);
  for (int i = 0; i < n; ++i) {
    const FoundTick& t = ticks[static_cast<std::size_t>(i)];
    EXPECT_NEAR(t.fit.params.centre_px, kZeroPx + t.label * kPitchPx, 0.02) << "label " << t.label;
    if (i > 0) {
      EXPECT_EQ(t.label, ticks[static_cast<std::size_t>(i - 1)].label + 1);
    }
  }
}

TEST(TickFinder, AZeroTickTheFitCannotTakeIsSteppedOverNotTheEndOfTheScale) {
  // The zero tick as a JPEG q60-75 frame showed it (columns 325-337 of a 14.23 px comb, the
  // tick at 331.4): a line sharper than a pixel, with the codec's ringing beside it, that
  // the line fit does not converge on. The walk starts at the nearest tick that fits and
  // numbers the others as before; it had returned no tick at all, and the tick scale fell
  // back to the linear [scale], unchecked, for the whole measurement.
  constexpr std::array<double, 13> kRecordedZeroTickDn = {179.3, 179.6, 179.7, 180.5, 174.7, 179.6, 106.0,
                                                          134.1, 178.1, 177.5, 179.5, 177.9, 178.2};
  std::vector<double> profile = comb_profile();
  for (std::size_t i = 0; i < kRecordedZeroTickDn.size(); ++i) profile[325 + i] = kRecordedZeroTickDn[i];
  std::vector<FoundTick> ticks;
  const int n = run_finder(profile, ticks);
  ASSERT_GE(n, 38);
  bool has_zero = false;
  for (int i = 0; i < n; ++i) {
    const FoundTick& t = ticks[static_cast<std::size_t>(i)];
    has_zero = has_zero || t.label == 0;
    EXPECT_NEAR(t.fit.params.centre_px, kZeroPx + t.label * kPitchPx, 0.02) << "label " << t.label;
  }
  EXPECT_FALSE(has_zero) << "the fit does not take it";
  EXPECT_EQ(ticks[0].label, static_cast<int>(std::lround((ticks[0].fit.params.centre_px - kZeroPx) / kPitchPx)));
}

}  // namespace
}  // namespace gyrod::core::readout
