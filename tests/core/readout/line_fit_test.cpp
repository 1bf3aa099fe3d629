// The line-profile model and its least-squares fit, on profiles with known parameters.
#include "core/readout/line_fit.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/readout/line_profile_model.hpp"
#include "sim/display_renderer.hpp"

namespace gyrod::core::readout {
namespace {

struct Profile {
  std::vector<double> values;
  std::vector<std::uint8_t> use;
  int first = 0;
};

// The model itself, sampled at [first, first + n), plus Gaussian noise.
Profile make_profile(const LineParams& p, Polarity polarity, int first, int n, double noise_dn, std::uint64_t seed,
                     std::vector<double> shape = {}) {
  Profile out;
  out.first = first;
  out.values.resize(static_cast<std::size_t>(n));
  out.use.assign(static_cast<std::size_t>(n), 1);
  evaluate_line_model(p, polarity, std::round(p.centre_px), first, n, shape, out.values, {});
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_dn);
  for (double& v : out.values) v += noise_dn > 0.0 ? noise(rng) : 0.0;
  return out;
}

LineFitResult fit(const Profile& profile, Polarity polarity, double guess, double sigma_guess = 1.5,
                  std::vector<double> shape = {}) {
  LineFitRequest rq;
  rq.profile = profile.values;
  rq.use = profile.use;
  rq.first_column = profile.first;
  rq.polarity = polarity;
  rq.centre_guess_px = guess;
  rq.sigma_guess_px = sigma_guess;
  rq.shape = shape;
  return fit_line_profile(rq);
}

// The model the readout fits is the light the simulator puts on the sensor.
TEST(LineProfileModel, MatchesWhatTheSimulatorRenders) {
  sim::SceneParams scene;
  scene.vignetting = 0.0;
  scene.gradient = 0.0;
  scene.tick_depth = 0.0;
  scene.digits = false;
  scene.pointer_sigma_px = 1.3;
  sim::DisplayRenderer renderer(scene);
  cv::Mat light;
  for (double centre : {100.0, 100.25, 100.5, 100.77}) {
    sim::FrameExposure exposure;
    exposure.pointer_x_px[0] = centre;
    renderer.render_irradiance(exposure, light);
    const LineParams p{
        .ground = scene.white_dn, .slope = 0.0, .strength = scene.pointer_depth, .centre_px = centre, .sigma_px = 1.3};
    std::array<double, 12> value{};
    evaluate_line_model(p, Polarity::dark, 100.0, 95, 12, {}, value, {});
    for (int i = 0; i < 12; ++i) {
      EXPECT_NEAR(value[static_cast<std::size_t>(i)], light.at<float>(scene.pointer_top_px + 5, 95 + i), 2e-4)
          << "column " << 95 + i << ", centre " << centre;
    }
  }
}

TEST(LineProfileModel, JacobianMatchesFiniteDifferences) {
  for (Polarity polarity : {Polarity::dark, Polarity::bright}) {
    LineParams p{.ground = 180.0,
                 .slope = 0.4,
                 .strength = polarity == Polarity::dark ? 0.45 : 90.0,
                 .centre_px = 50.37,
                 .sigma_px = 1.4};
    const std::vector<double> shape{1.0, 0.9, 1.1, 0.7, 1.0, 1.0, 0.95, 1.0, 1.02, 1.0, 0.8, 1.0, 1.0};
    const int n = static_cast<int>(shape.size());
    std::vector<double> value(static_cast<std::size_t>(n));
    std::vector<std::array<double, LineParams::kCount>> jac(static_cast<std::size_t>(n));
    evaluate_line_model(p, polarity, 50.0, 44, n, shape, value, jac);
    for (int k = 0; k < LineParams::kCount; ++k) {
      const double h = 1e-6;
      LineParams up = p;
      LineParams down = p;
      double* fields_up[] = {&up.ground, &up.slope, &up.strength, &up.centre_px, &up.sigma_px};
      double* fields_down[] = {&down.ground, &down.slope, &down.strength, &down.centre_px, &down.sigma_px};
      *fields_up[k] += h;
      *fields_down[k] -= h;
      std::vector<double> vu(static_cast<std::size_t>(n));
      std::vector<double> vd(static_cast<std::size_t>(n));
      evaluate_line_model(up, polarity, 50.0, 44, n, shape, vu, {});
      evaluate_line_model(down, polarity, 50.0, 44, n, shape, vd, {});
      for (int i = 0; i < n; ++i) {
        const double numeric = (vu[static_cast<std::size_t>(i)] - vd[static_cast<std::size_t>(i)]) / (2 * h);
        EXPECT_NEAR(jac[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)], numeric,
                    1e-5 * (1.0 + std::abs(numeric)))
            << "param " << k << " column " << i;
      }
    }
  }
}

TEST(LineFit, RecoversExactParametersAtEverySubPixelPhase) {
  for (Polarity polarity : {Polarity::dark, Polarity::bright}) {
    for (double phase = 0.0; phase < 1.0; phase += 0.125) {
      const LineParams truth{.ground = 190.0,
                             .slope = -0.3,
                             .strength = polarity == Polarity::dark ? 0.5 : 80.0,
                             .centre_px = 200.0 + phase,
                             .sigma_px = 1.2};
      const Profile profile = make_profile(truth, polarity, 193, 15, 0.0, 1);
      const LineFitResult r = fit(profile, polarity, 200.0 + phase + 0.4);
      ASSERT_TRUE(r.converged) << "phase " << phase;
      EXPECT_NEAR(r.params.centre_px, truth.centre_px, 1e-7);
      EXPECT_NEAR(r.params.sigma_px, truth.sigma_px, 1e-7);
      // The truth's ground is 190 DN at its own reference column round(centre).
      const double ground_at_centre = 190.0 - 0.3 * (truth.centre_px - std::round(truth.centre_px));
      EXPECT_NEAR(r.contrast_dn, polarity == Polarity::dark ? 0.5 * ground_at_centre : 80.0, 1e-5);
    }
  }
}

TEST(LineFit, SigmaFromCovarianceMatchesTheScatter) {
  // 400 noisy profiles of one line: the reported sd must match the actual scatter.
  const LineParams truth{.ground = 190.0, .slope = 0.1, .strength = 0.5, .centre_px = 300.3, .sigma_px = 1.2};
  double sum_sq = 0.0;
  double reported_sq = 0.0;
  const int runs = 400;
  for (int i = 0; i < runs; ++i) {
    const Profile profile = make_profile(truth, Polarity::dark, 293, 15, 0.3, 100 + static_cast<std::uint64_t>(i));
    const LineFitResult r = fit(profile, Polarity::dark, 300.0);
    ASSERT_TRUE(r.converged);
    sum_sq += (r.params.centre_px - truth.centre_px) * (r.params.centre_px - truth.centre_px);
    reported_sq += r.centre_sd_px * r.centre_sd_px;
  }
  const double actual = std::sqrt(sum_sq / runs);
  const double reported = std::sqrt(reported_sq / runs);
  EXPECT_NEAR(reported / actual, 1.0, 0.12);
}

TEST(LineFit, MaskedColumnsAreIgnored) {
  const LineParams truth{.ground = 190.0, .slope = 0.0, .strength = 0.5, .centre_px = 150.6, .sigma_px = 1.5};
  Profile profile = make_profile(truth, Polarity::dark, 141, 19, 0.0, 1);
  // A sharp dark tick spoils two columns; masking them restores the exact answer.
  profile.values[3] -= 60.0;
  profile.values[4] -= 40.0;
  const LineFitResult spoiled = fit(profile, Polarity::dark, 150.0);
  profile.use[3] = profile.use[4] = 0;
  const LineFitResult masked = fit(profile, Polarity::dark, 150.0);
  ASSERT_TRUE(masked.converged);
  EXPECT_GT(std::abs(spoiled.params.centre_px - truth.centre_px), 0.01);
  EXPECT_NEAR(masked.params.centre_px, truth.centre_px, 1e-7);
  EXPECT_EQ(masked.columns_used, 17);
}

TEST(LineFit, KnownBackgroundShapeIsDividedOut) {
  const LineParams truth{.ground = 190.0, .slope = 0.2, .strength = 0.5, .centre_px = 80.45, .sigma_px = 1.5};
  std::vector<double> shape(19, 1.0);
  shape[5] = 0.55;  // a tick next to the pointer
  shape[6] = 0.8;
  shape[12] = 0.7;
  const Profile profile = make_profile(truth, Polarity::dark, 71, 19, 0.0, 1, shape);
  const LineFitResult flat = fit(profile, Polarity::dark, 80.0);
  const LineFitResult modelled = fit(profile, Polarity::dark, 80.0, 1.5, shape);
  ASSERT_TRUE(modelled.converged);
  EXPECT_NEAR(modelled.params.centre_px, truth.centre_px, 1e-7);
  EXPECT_GT(std::abs(flat.params.centre_px - truth.centre_px), 0.01);
}

TEST(LineFit, FailsCleanlyOnBadInput) {
  const LineParams truth{.ground = 190.0, .strength = 0.5, .centre_px = 20.0, .sigma_px = 1.2};
  Profile few = make_profile(truth, Polarity::dark, 16, 7, 0.0, 1);
  EXPECT_FALSE(fit(few, Polarity::dark, 20.0).converged);  // fewer than 8 columns
  Profile flat;
  flat.values.assign(15, 190.0);
  flat.use.assign(15, 1);
  flat.first = 10;
  const LineFitResult r = fit(flat, Polarity::dark, 17.0);
  EXPECT_FALSE(r.converged && r.contrast_dn > 1.0);  // no line: no contrast to speak of
  Profile masked = make_profile(truth, Polarity::dark, 13, 15, 0.0, 1);
  std::fill(masked.use.begin(), masked.use.begin() + 9, 0);
  EXPECT_FALSE(fit(masked, Polarity::dark, 20.0).converged);  // 6 usable columns
}

}  // namespace
}  // namespace gyrod::core::readout
