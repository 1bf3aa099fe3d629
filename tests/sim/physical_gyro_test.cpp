// The physical gyro (sim/physical_gyro.hpp): the integrated (4)-(5) against the
// closed-form swing of sim/set_up.cpp, the invariant and the damping, the alidade as
// input, and ideal tracking giving w1K (21).
#include "sim/physical_gyro.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/oscillation_model.hpp"

namespace gyrod::sim {
namespace {

PhysicalGyroParams undamped(bool spinning = true) {
  PhysicalGyroParams p;
  p.spinning = spinning;
  p.azimuth_damping_per_s = 0.0;
  return p;
}

// Integrates to `duration_s` and returns the largest |pointer - closed form| seen
// (every 0.5 s) and the RK4 bound at the end.
struct Comparison {
  double max_deviation_incr = 0.0;
  double bound_incr = 0.0;
};

Comparison compare(const PhysicalGyroParams& p, const InitialSwing& swing, double alidade_gon,
                   const core::OscillationModel& closed, double duration_s) {
  PhysicalGyro gyro(p, swing, alidade_gon);
  Comparison c;
  for (double t = 0.0; t <= duration_s; t += 0.5) {
    gyro.advance_to(t, alidade_gon);
    c.max_deviation_incr = std::max(c.max_deviation_incr, std::abs(gyro.pointer_incr() - closed.position_at(t)));
  }
  c.bound_incr = rk4_error_bound_incr(p.step_s, duration_s / p.step_s, modes_of(p, false), swing.amplitude_incr,
                                      swing.overtone_amplitude_incr);
  return c;
}

TEST(PhysicalGyro, ModesAreTheClosedFormFrequencies) {
  const PhysicalGyroParams p = undamped();
  const InstrumentTruth truth = truth_of(p.instrument);
  const auto free = modes_of(p, false);
  const auto tracking = modes_of(p, true);
  // (10) and (21) subtract two numbers ~46 s^-2 to get w1^2 ~ 2e-4 s^-2: they lose
  // ~log10(46 / 2e-4) ~ 5.4 digits, so they and the eigenvalues agree to ~1e-11.
  EXPECT_NEAR(free[0].omega_rad_s, truth.w1_rad_s, 1e-10 * truth.w1_rad_s);        // (10)
  EXPECT_NEAR(free[1].omega_rad_s, truth.w2_rad_s, 1e-12 * truth.w2_rad_s);        // (11)
  EXPECT_NEAR(tracking[0].omega_rad_s, truth.w1k_rad_s, 1e-10 * truth.w1k_rad_s);  // (21)
  EXPECT_NEAR(tracking[1].omega_rad_s, truth.w2k_rad_s, 1e-12 * truth.w2k_rad_s);  // (22)
  EXPECT_NEAR(free[0].damping_per_s, 0.0, 1e-12);
  const auto tape = modes_of(undamped(false), false);
  EXPECT_NEAR(tape[0].omega_rad_s, truth.w1t_rad_s, 1e-12);  // (17)
}

TEST(PhysicalGyro, FixedAlidadeReproducesTheFreeSwing) {
  const PhysicalGyroParams p = undamped();
  const InstrumentTruth truth = truth_of(p.instrument);
  const InitialSwing swing;  // Table 2's amplitude and phase, a 0.02 incr overtone
  for (const double alidade : {307.2000, 307.0010}) {
    core::OscillationModel closed;  // what sim/set_up.cpp renders for a setting
    closed.mean_incr = setting_mean_incr(p.instrument, alidade);
    closed.main = {swing.amplitude_incr, 0.0, truth.w1_rad_s, swing.phase_rad};
    closed.overtone = {swing.overtone_amplitude_incr, 0.0, truth.w2_rad_s, swing.overtone_phase_rad};
    const Comparison c = compare(p, swing, alidade, closed, 900.0);
    EXPECT_LT(c.bound_incr, 1e-4);  // the bound itself is small enough to mean something
    EXPECT_LE(c.max_deviation_incr, 2.0 * c.bound_incr) << "alidade " << alidade;
    PhysicalGyro gyro(p, swing, alidade);
    EXPECT_NEAR(gyro.equilibrium_pointer_incr(), closed.mean_incr, 1e-12);
  }
}

TEST(PhysicalGyro, TapeZeroSwingsAboutTheTapeZero) {
  const PhysicalGyroParams p = undamped(false);
  const InitialSwing swing{5.7719, 5.24761, 0.0, 0.0};  // Table 2, tape zero
  core::OscillationModel closed;
  closed.mean_incr = p.instrument.t_m_incr;  // (13): the swing's mean is t_m, wherever the alidade stands
  closed.main = {swing.amplitude_incr, 0.0, std::sqrt(p.instrument.c4t_per_s2), swing.phase_rad};
  const Comparison c = compare(p, swing, 123.4, closed, 300.0);
  EXPECT_LE(c.max_deviation_incr, 2.0 * c.bound_incr);
}

TEST(PhysicalGyro, InvariantIsKeptWithoutDampingAndFallsWithIt) {
  const InitialSwing swing;
  PhysicalGyro free(undamped(), swing, 307.1);
  const double e0 = free.invariant();
  double worst = 0.0;
  for (double t = 1.0; t <= 900.0; t += 1.0) {
    free.advance_to(t, 307.1);
    worst = std::max(worst, std::abs(free.invariant() / e0 - 1.0));
  }
  EXPECT_LT(worst, 1e-6);

  PhysicalGyroParams damped;  // the default damping
  const InitialSwing slow{6.0, 0.3, 0.0, 0.0};
  PhysicalGyro gyro(damped, slow, 307.1);
  const auto modes = modes_of(damped, false);
  ASSERT_LT(modes[0].damping_per_s, 0.0);
  const double period = 2.0 * std::numbers::pi / modes[0].omega_rad_s;
  const double e_start = gyro.invariant();
  double previous = e_start;
  for (double t = 1.0; t <= 4.0 * period; t += 1.0) {
    gyro.advance_to(t, 307.1);
    EXPECT_LE(gyro.invariant(), previous * (1.0 + 1e-12));
    previous = gyro.invariant();
  }
  gyro.advance_to(4.0 * period, 307.1);
  // Over whole periods the energy falls as e^{2 lam t} (lam from the eigenvalues).
  const double expected_loss = 1.0 - std::exp(2.0 * modes[0].damping_per_s * 4.0 * period);
  const double loss = 1.0 - gyro.invariant() / e_start;
  EXPECT_NEAR(loss, expected_loss, 0.05 * expected_loss);

  PhysicalGyroParams tape = damped;
  tape.spinning = false;
  PhysicalGyro t0(tape, slow, 10.0);
  EXPECT_NEAR(modes_of(tape, false)[0].damping_per_s, -tape.azimuth_damping_per_s, 1e-12);
  const double tape_period = 2.0 * std::numbers::pi / modes_of(tape, false)[0].omega_rad_s;
  const double te = t0.invariant();
  t0.advance_to(3.0 * tape_period, 10.0);
  EXPECT_NEAR(t0.invariant() / te, std::exp(-2.0 * tape.azimuth_damping_per_s * 3.0 * tape_period), 0.01);
}

TEST(PhysicalGyro, TurningTheAlidadeMovesTheMeanAsTheSettingsDo) {
  const PhysicalGyroParams p = undamped();
  const InitialSwing swing;
  const double a1 = 307.2000;
  const double a2 = 307.0010;
  PhysicalGyro gyro(p, swing, a1);
  // Turn by hand over 20 s, then hold: the swing's new mean is setting 2's.
  for (double t = 0.0; t <= 20.0; t += 0.04) gyro.advance_to(t, a1 + (a2 - a1) * t / 20.0);
  EXPECT_NEAR(gyro.alidade_gon(), a2, 1e-9);
  EXPECT_NEAR(gyro.equilibrium_pointer_incr(), setting_mean_incr(p.instrument, a2), 1e-9);
  // The time average over two whole slow periods is that mean (the overtone averages out).
  const double period = 2.0 * std::numbers::pi / modes_of(p, false)[0].omega_rad_s;
  double sum = 0.0;
  int n = 0;
  for (double t = 20.0; t < 20.0 + 2.0 * period; t += 0.05) {
    gyro.advance_to(t, a2);
    sum += gyro.pointer_incr();
    ++n;
  }
  EXPECT_NEAR(sum / n, setting_mean_incr(p.instrument, a2), 2e-3);
  EXPECT_GT(std::abs(setting_mean_incr(p.instrument, a2) - setting_mean_incr(p.instrument, a1)), 0.5);
}

TEST(PhysicalGyro, IdealTrackingSwingsAtW1K) {
  // (19): the scale zero kept on the gyro (the alidade set to the gyro's direction every
  // 5 ms step); the circle then swings at w1K (21), not w1.
  PhysicalGyroParams p = undamped();
  const InstrumentTruth truth = truth_of(p.instrument);
  PhysicalGyro gyro(p, InitialSwing{6.0, 0.0, 0.0, 0.0}, p.instrument.north_gon);
  const double s = p.instrument.scale_sign;
  const double mean_gon =
      p.instrument.north_gon + s * truth.kt_kk * p.instrument.c_gon_per_incr * p.instrument.t_m_incr;
  std::vector<double> up_crossings;
  double previous = gyro.azimuth_gon() - mean_gon;
  double max_pointer = 0.0;
  for (double t = p.step_s; t <= 1500.0; t += p.step_s) {
    gyro.advance_to(t, gyro.azimuth_gon());
    const double d = gyro.azimuth_gon() - mean_gon;
    if (previous < 0.0 && d >= 0.0) up_crossings.push_back(t - p.step_s * d / (d - previous));
    previous = d;
    if (t > 10.0) max_pointer = std::max(max_pointer, std::abs(gyro.pointer_incr()));
  }
  ASSERT_GE(up_crossings.size(), 3U);
  const double period = (up_crossings.back() - up_crossings.front()) / static_cast<double>(up_crossings.size() - 1);
  const double w = 2.0 * std::numbers::pi / period;
  EXPECT_NEAR(w, truth.w1k_rad_s, 1e-5 * truth.w1k_rad_s) << "free w1 would be " << truth.w1_rad_s;
  EXPECT_LT(max_pointer, 0.05);  // the pointer stays on the scale zero
}

TEST(PhysicalGyro, RefusesBadInput) {
  PhysicalGyroParams p;
  p.step_s = 0.0;
  EXPECT_THROW((PhysicalGyro{p, InitialSwing{}, 0.0}), InputError);
  p = PhysicalGyroParams{};
  p.instrument.c4_per_s2 = p.instrument.c4t_per_s2 / 2.0;
  EXPECT_THROW((PhysicalGyro{p, InitialSwing{}, 0.0}), InputError);
  PhysicalGyro gyro(PhysicalGyroParams{}, InitialSwing{}, 0.0);
  gyro.advance_to(1.0, 0.0);
  EXPECT_THROW(gyro.advance_to(0.5, 0.0), InputError);
}

}  // namespace
}  // namespace gyrod::sim
