// The display-to-image map fitted to synthetic tick observations from a known geometry.
#include "core/readout/tick_geometry.hpp"

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace gyrod::core::readout {
namespace {

constexpr PixelRange kTickRows{165, 215};
constexpr std::array<PixelRange, 3> kBands{{{165, 181}, {181, 198}, {198, 215}}};
constexpr PixelRange kPointerRows{240, 330};

GeometryVector params(double x0, double pitch, double roll, double cx, double cy, double k1, double k2) {
  GeometryVector p;
  p << x0, pitch, roll, cx, cy, k1, k2;
  return p;
}

TickGeometryPriors priors() {
  TickGeometryPriors p;
  p.y_ref_px = 190.0;
  p.x0_px = 320.0;
  p.pitch_px = 15.625;
  return p;
}

// Mean and tilt observations of every tick inside the image, with measurement noise
// and an optional graduation error per tick (the same in every row band).
std::vector<TickObservation> observe(const TickGeometry& truth, double noise_px, double graduation_px,
                                     std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::uniform_real_distribution<double> graduation(-graduation_px, graduation_px);
  std::vector<TickObservation> out;
  for (int j = -30; j <= 30; ++j) {
    const double c = truth.band_column(j, kTickRows);
    if (c < 8.0 || c > 632.0) continue;
    const double e = graduation_px > 0.0 ? graduation(rng) : 0.0;
    TickObservation mean;
    mean.label = j;
    mean.rows = kTickRows;
    mean.value_px = c + e + noise(rng);
    mean.sigma_px = noise_px;
    out.push_back(mean);
    for (int b = 1; b < 3; ++b) {
      TickObservation tilt;
      tilt.kind = TickObservation::Kind::tilt;
      tilt.label = j;
      tilt.rows = kBands[static_cast<std::size_t>(b)];
      tilt.rows_b = kBands[0];
      tilt.value_px = truth.band_column(j, tilt.rows) - truth.band_column(j, tilt.rows_b) + noise(rng) * std::sqrt(2.0);
      tilt.sigma_px = noise_px * std::sqrt(2.0);
      out.push_back(tilt);
    }
  }
  return out;
}

// Largest error of the pointer's label over the swing, in increments.
double worst_label_error(const TickGeometryFit& fit, const TickGeometry& truth) {
  double worst = 0.0;
  for (double j = -7.0; j <= 7.0; j += 0.25) {
    const double x = truth.band_column(j, kPointerRows);
    worst = std::max(worst, std::abs(fit.geometry.label_at(x, kPointerRows) - j));
  }
  return worst;
}

TEST(TickGeometry, AStraightCameraGetsTheLinearScale) {
  const TickGeometry truth(params(320.3, 15.625, 0.0, 320.0, 240.0, 0.0, 0.0), 190.0, 400.0);
  auto obs = observe(truth, 0.002, 0.0, 1);
  const TickGeometryFit fit = fit_tick_geometry(obs, priors());
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.model, GeometryModel::linear);
  EXPECT_LT(worst_label_error(fit, truth), 2e-4);
  const double s = label_sigma(fit, 0.0, kPointerRows);
  EXPECT_GT(s, 1e-6);
  EXPECT_LT(s, 1e-4);
}

TEST(TickGeometry, ARolledCameraIsFollowedIntoThePointerRows) {
  // 2 mrad of roll moves the pointer rows ~0.2 px against the tick rows.
  const TickGeometry truth(params(319.0, 15.6, 0.002, 320.0, 240.0, 0.0, 0.0), 190.0, 400.0);
  auto obs = observe(truth, 0.002, 0.0, 2);
  const TickGeometryFit fit = fit_tick_geometry(obs, priors());
  ASSERT_TRUE(fit.ok);
  EXPECT_EQ(fit.model, GeometryModel::rotated);
  EXPECT_LT(worst_label_error(fit, truth), 3e-4);
}

TEST(TickGeometry, OffCentreDistortionIsExtrapolatedToThePointerRows) {
  for (const auto& [k1, cx, cy] :
       {std::tuple{-0.08, 250.0, 320.0}, std::tuple{0.06, 400.0, 150.0}, std::tuple{-0.1, 330.0, 260.0}}) {
    const TickGeometry truth(params(318.0, 15.625, 0.001, cx, cy, k1, 0.0), 190.0, 400.0);
    auto obs = observe(truth, 0.002, 0.0, 3);
    const TickGeometryFit fit = fit_tick_geometry(obs, priors());
    ASSERT_TRUE(fit.ok) << k1;
    EXPECT_GE(fit.model, GeometryModel::radial) << k1;
    const double worst = worst_label_error(fit, truth);
    EXPECT_LT(worst, 0.003) << k1 << " " << cx << " " << cy;
    // The map's own sigma covers what is left.
    const double s = label_sigma(fit, 0.0, kPointerRows);
    const double e = std::abs(fit.geometry.label_at(truth.band_column(0.0, kPointerRows), kPointerRows));
    EXPECT_LT(e, 5.0 * s + 1e-5) << k1 << ": error " << e << " sigma " << s;
    // A plain linear scale through the same ticks would be far off in the pointer rows.
    TickGeometryPriors linear_only = priors();
    linear_only.max_model = GeometryModel::linear;
    auto obs_linear = observe(truth, 0.002, 0.0, 3);
    const TickGeometryFit plain = fit_tick_geometry(obs_linear, linear_only);
    EXPECT_GT(worst_label_error(plain, truth), 5.0 * worst) << k1;
  }
}

TEST(TickGeometry, TheErrorModesAreTheSigmaAsPatterns) {
  const TickGeometry truth(params(318.0, 15.625, 0.001, 250.0, 320.0, -0.08, 0.0), 190.0, 400.0);
  auto obs = observe(truth, 0.002, 0.0, 5);
  const TickGeometryFit fit = fit_tick_geometry(obs, priors());
  ASSERT_TRUE(fit.ok);
  ASSERT_GE(fit.model, GeometryModel::radial);
  std::array<double, 8> modes{};
  int count = -1;
  double spread = 0.0;  // how much the patterns change over the swing
  std::array<double, 8> at_zero{};
  for (double j : {-6.0, -2.5, 0.0, 3.0, 6.5}) {
    const int n = label_error_modes(fit, j, kPointerRows, modes);
    if (count < 0) count = n;
    EXPECT_EQ(n, count) << "the same modes at every j";
    double sum = 0.0;
    for (int m = 0; m < n; ++m) sum += modes[static_cast<std::size_t>(m)] * modes[static_cast<std::size_t>(m)];
    const double s = label_sigma(fit, j, kPointerRows);
    EXPECT_NEAR(std::sqrt(sum), s, 1e-3 * s) << j;
    if (j == 0.0) at_zero = modes;
    if (j == 6.5) {
      for (int m = 0; m < n; ++m)
        spread += std::abs(modes[static_cast<std::size_t>(m)] - at_zero[static_cast<std::size_t>(m)]);
    }
  }
  // One per free parameter (x0, pitch, roll, cx, cy, k1 and perhaps k2).
  EXPECT_GE(count, 6);
  EXPECT_GT(spread, 0.0);
  std::array<double, 2> few{};
  EXPECT_EQ(label_error_modes(fit, 0.0, kPointerRows, few), 2) << "never more than out holds";
  EXPECT_EQ(label_error_modes(TickGeometryFit{}, 0.0, kPointerRows, modes), 0);
}

TEST(TickGeometry, AScatterAsLargeForSharpTicksAsForBlurredOnesGetsAnHonestSigma) {
  // As through JPEG: each tick's line-fit sigma says 0.002-0.03 px (a line sharper than a
  // pixel fits tighter than a blurred one), but every tick carries the codec's 0.02 px
  // error whatever its sharpness. A factor on the stated sigmas kept the sharp ticks'
  // weights and reported a map sigma 2-3x too small (the hold-out JPEG scene: a converged
  // mean 5.5 sigma off); a common extra scatter in quadrature is honest.
  const TickGeometry truth(params(320.0, 15.625, 0.0, 320.0, 240.0, 0.0, 0.0), 190.0, 400.0);
  constexpr int kRuns = 200;
  double sum_z2 = 0.0;
  double sum_e2 = 0.0;
  double sum_extra = 0.0;
  for (int seed = 0; seed < kRuns; ++seed) {
    std::mt19937_64 rng(500 + static_cast<std::uint64_t>(seed));
    std::normal_distribution<double> codec(0.0, 0.02);
    std::uniform_real_distribution<double> log_sigma(std::log(0.002), std::log(0.03));
    std::vector<TickObservation> obs;
    for (int j = -19; j <= 19; ++j) {
      TickObservation mean;
      mean.label = j;
      mean.rows = kTickRows;
      mean.sigma_px = std::exp(log_sigma(rng));
      mean.value_px = truth.band_column(j, kTickRows) + codec(rng);
      obs.push_back(mean);
    }
    const TickGeometryFit fit = fit_tick_geometry(obs, priors());
    ASSERT_TRUE(fit.ok);
    const double s = label_sigma(fit, 3.0, kPointerRows);
    const double e = fit.geometry.label_at(truth.band_column(3.0, kPointerRows), kPointerRows) - 3.0;
    sum_z2 += e * e / (s * s);
    sum_e2 += e * e;
    sum_extra += fit.mean_extra_sigma_px;
  }
  EXPECT_NEAR(sum_extra / kRuns, 0.02, 0.004) << "the extra scatter found";
  const double sd_z = std::sqrt(sum_z2 / kRuns);
  EXPECT_GT(sd_z, 0.8);
  EXPECT_LT(sd_z, 1.25) << "the map's sigma does not describe its error";
  // Equal weights for equal errors: the label error near what a straight line through 39
  // equally good ticks gives at j = 3, (0.02 / 15.625) sqrt(1/39 + 3^2 / sum j^2).
  const double equal_weights_incr = 0.02 / 15.625 * std::sqrt(1.0 / 39.0 + 9.0 / 4940.0);
  EXPECT_LT(std::sqrt(sum_e2 / kRuns), 1.25 * equal_weights_incr);
}

TEST(TickGeometry, GraduationErrorsBuyNoTermsAndShowInSigma) {
  // Ticks printed up to 0.02 incr (0.31 px) off: the map stays linear, averages them,
  // and its sigma says how well the zero is known.
  const TickGeometry truth(params(320.0, 15.625, 0.0, 320.0, 240.0, 0.0, 0.0), 190.0, 400.0);
  int within = 0;
  constexpr int kRuns = 40;
  for (int seed = 0; seed < kRuns; ++seed) {
    auto obs = observe(truth, 0.002, 0.02 * 15.625, 100 + static_cast<std::uint64_t>(seed));
    const TickGeometryFit fit = fit_tick_geometry(obs, priors());
    ASSERT_TRUE(fit.ok);
    EXPECT_LE(fit.model, GeometryModel::rotated) << seed;
    EXPECT_GT(fit.mean_scatter_ratio, 20.0);
    EXPECT_LT(fit.tilt_scatter_ratio, 2.0);
    const double s = label_sigma(fit, 0.0, kPointerRows);
    const double e = std::abs(fit.geometry.label_at(truth.band_column(0.0, kPointerRows), kPointerRows));
    within += e < 2.0 * s ? 1 : 0;
  }
  EXPECT_GE(within, kRuns * 85 / 100);  // ~95 % expected within 2 sigma
}

TEST(TickGeometry, AStrayLineIsRejected) {
  const TickGeometry truth(params(320.0, 15.625, 0.0, 320.0, 240.0, 0.0, 0.0), 190.0, 400.0);
  auto obs = observe(truth, 0.002, 0.0, 5);
  obs[7].value_px += 1.5;  // a hair on one tick
  const TickGeometryFit fit = fit_tick_geometry(obs, priors());
  ASSERT_TRUE(fit.ok);
  EXPECT_FALSE(obs[7].used);
  EXPECT_EQ(fit.observations_rejected, 1);
  EXPECT_LT(worst_label_error(fit, truth), 2e-4);
}

TEST(TickGeometry, InverseAndForwardAgree) {
  const TickGeometry g(params(310.0, 16.0, 0.003, 280.0, 300.0, -0.09, 0.02), 190.0, 400.0);
  for (double j = -15.0; j <= 15.0; j += 1.37) {
    const double x = g.band_column(j, kPointerRows, 1.3);
    EXPECT_NEAR(g.label_at(x, kPointerRows, 1.3), j, 1e-9);
  }
  EXPECT_GT(g.local_pitch_px(0.0, kPointerRows), 14.0);
  EXPECT_NEAR(g.shift_gain(0.0, kPointerRows), 1.0, 0.05);
}

}  // namespace
}  // namespace gyrod::core::readout
