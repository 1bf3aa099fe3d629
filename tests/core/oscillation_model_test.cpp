#include "core/oscillation_model.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace gyrod::core {
namespace {

TEST(OscillationModel, EvaluatesModel40WithDriftAndOvertone) {
  OscillationModel m;
  m.mean_incr = 0.1;
  m.drift_incr_per_s = 1e-4;
  m.main = {6.0, -1e-5, 0.0139, 0.3};
  m.overtone = {0.01, -1e-3, 9.63, 1.0};
  const double t = 123.4;
  const double expected = 0.1 + 1e-4 * t + 6.0 * std::exp(-1e-5 * t) * std::cos(0.0139 * t + 0.3) +
                          0.01 * std::exp(-1e-3 * t) * std::cos(9.63 * t + 1.0);
  EXPECT_DOUBLE_EQ(m.position_at(t), expected);
}

TEST(OscillationModel, VelocityIsTheDerivative) {
  const OscillationModel m = OscillationModel::paper_gyro();
  for (double t : {0.0, 17.3, 250.0, 899.9}) {
    const double h = 1e-4;
    const double numeric = (m.position_at(t + h) - m.position_at(t - h)) / (2 * h);
    EXPECT_NEAR(m.velocity_at(t), numeric, 1e-7) << "t = " << t;
  }
}

TEST(OscillationModel, PaperSetsMatchTable2) {
  const auto gyro = OscillationModel::paper_gyro();
  EXPECT_EQ(gyro.main.amplitude_incr, 6.2173);
  EXPECT_EQ(gyro.main.omega_rad_s, 0.01387086);
  EXPECT_EQ(gyro.mean_incr, 0.08114);
  EXPECT_EQ(gyro.overtone.omega_rad_s, 9.6336);
  const auto tape = OscillationModel::paper_tape_zero();
  EXPECT_EQ(tape.main.damping_per_s, -5.80e-4);
  EXPECT_EQ(tape.mean_incr, 0.16707);
  EXPECT_NEAR(tape.drift_incr_per_s * 200.0, -0.02, 1e-12);  // ~0.02 incr over 200 s
}

}  // namespace
}  // namespace gyrod::core
