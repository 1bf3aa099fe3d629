// The tracking controller (link/tracking_controller.hpp): it follows a turning gyro
// without lag, keeps its limits, rejects the fast overtone, latches every stop condition
// and ramps the drive to rest; and the closed loop on the physical gyro (sim/) with the
// simulated instrument's drive keeps the pointer on the scale zero.
#include "link/tracking_controller.hpp"

#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/north/angle_gon.hpp"
#include "link/alidade.hpp"
#include "sim/physical_gyro.hpp"

namespace gyrod::link {
namespace {

constexpr double kRadPerIncr = 0.17909 * core::north::kRadPerGon;

// An ideal plant: the alidade turns at each command's velocity from send + latency on;
// the camera (25 Hz) sees (gyro - alidade) / (s C); commands every 0.1 s.
struct Loop {
  TrackingController controller;
  std::function<double(double)> gyro_rad;  // the gyro's direction at t
  double latency_s = 0.05;
  double alidade_rad = 0.0;
  double velocity = 0.0;
  std::vector<std::pair<double, double>> pending;  // (effect time, velocity)
  std::vector<TrackingCommand> commands;
  std::vector<double> command_times;
  std::vector<std::pair<double, double>> pointer;  // (t, true pointer)
  std::function<bool(double)> pointer_visible = [](double) { return true; };

  explicit Loop(TrackingControllerConfig config = {}) : controller(config) { controller.start(0.0); }

  void run(double from_s, double to_s) {
    const double dt = 0.001;
    for (double t = from_s; t < to_s - 1e-9; t += dt) {
      for (auto it = pending.begin(); it != pending.end();) {
        if (it->first <= t) {
          velocity = it->second;
          it = pending.erase(it);
        } else {
          ++it;
        }
      }
      const long ms = std::lround(t * 1000.0);
      if (ms % 40 == 0) {
        const double u = (gyro_rad(t) - alidade_rad) / kRadPerIncr;
        pointer.emplace_back(t, u);
        controller.on_frame(t, pointer_visible(t) ? std::optional<double>(u) : std::nullopt);
      }
      if (ms % 100 == 50) {
        commands.push_back(controller.command(t));
        command_times.push_back(t);
        pending.emplace_back(t + latency_s, commands.back().velocity_rad_s);
      }
      alidade_rad += velocity * dt;
    }
  }
};

TEST(TrackingController, RefusesBadConfiguration) {
  TrackingControllerConfig c;
  c.c_gon_per_incr = 0.0;
  EXPECT_THROW(TrackingController{c}, InputError);
  c = {};
  c.limits.max_velocity_rad_s = -1.0;
  EXPECT_THROW(TrackingController{c}, InputError);
  c = {};
  c.scale_sign = 0;
  EXPECT_THROW(TrackingController{c}, InputError);
  c = {};
  c.command_latency_s = -0.1;
  EXPECT_THROW(TrackingController{c}, InputError);
}

TEST(TrackingController, FollowsATurningGyroWithoutLag) {
  Loop loop;
  const double rate = 2.0e-4;  // the fastest slow swing (rad/s)
  loop.gyro_rad = [&](double t) { return 0.5 * kRadPerIncr + rate * t; };
  loop.run(0.0, 30.0);
  EXPECT_NEAR(loop.pointer.back().second, 0.0, 1e-3);
  EXPECT_NEAR(loop.commands.back().velocity_rad_s, rate, 1e-3 * rate);
  EXPECT_NEAR(loop.commands.back().predicted_pointer_incr, 0.0, 1e-3);
  EXPECT_FALSE(loop.controller.stopping());
}

TEST(TrackingController, FollowsTheSlowSwingNotTheOvertone) {
  Loop loop;
  const double w1 = 0.0133;
  const double w2 = 9.637;
  const double a1 = 5.0 * kRadPerIncr;
  const double a2 = 0.3 * kRadPerIncr;
  loop.gyro_rad = [&](double t) { return a1 * std::sin(w1 * t) + a2 * std::cos(w2 * t); };
  loop.run(0.0, 120.0);
  // The pointer shows the overtone (the alidade did not follow it) and no slow error:
  // after the first 30 s, the pointer minus the gyro's overtone (what the alidade is off
  // the slow swing) stays small, and the pointer itself swings by the overtone's 0.3 incr.
  double worst = 0.0, max_u = 0.0;
  for (const auto& [t, u] : loop.pointer) {
    if (t < 30.0) continue;
    max_u = std::max(max_u, std::abs(u));
    worst = std::max(worst, std::abs(u - a2 * std::cos(w2 * t) / kRadPerIncr));
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(max_u, 0.25);
}

TEST(TrackingController, KeepsItsLimitsAndUsesThem) {
  TrackingControllerConfig c;
  Loop loop(c);
  loop.gyro_rad = [&](double) { return 10.0 * kRadPerIncr; };  // far off: the limits bind
  loop.run(0.0, 20.0);
  double v_max = 0.0;
  for (std::size_t i = 0; i < loop.commands.size(); ++i) {
    const double v = loop.commands[i].velocity_rad_s;
    v_max = std::max(v_max, std::abs(v));
    EXPECT_LE(std::abs(v), c.limits.max_velocity_rad_s * (1.0 + 1e-12));
    const double previous = i == 0 ? 0.0 : loop.commands[i - 1].velocity_rad_s;
    const double dt = loop.command_times[i] - (i == 0 ? 0.0 : loop.command_times[i - 1]);
    EXPECT_LE(std::abs(v - previous), c.limits.max_acceleration_rad_s2 * dt * (1.0 + 1e-9)) << i;
  }
  EXPECT_NEAR(v_max, c.limits.max_velocity_rad_s, 1e-12);  // the limit was reached, not exceeded
  EXPECT_NEAR(loop.pointer.back().second, 0.0, 1e-3);      // and it arrived
}

TEST(TrackingController, EveryStopConditionLatchesAndRampsToRest) {
  for (const StopReason reason : {StopReason::link_failed, StopReason::stop_requested, StopReason::gyrod_stopping}) {
    TrackingControllerConfig c;
    Loop loop(c);
    loop.gyro_rad = [&](double t) { return 20.0 * kRadPerIncr + 1e-4 * t; };  // moving at full speed
    loop.run(0.0, 1.0);
    ASSERT_NEAR(std::abs(loop.commands.back().velocity_rad_s), c.limits.max_velocity_rad_s, 1e-12);
    loop.controller.stop(reason, 1.0);
    loop.controller.stop(StopReason::pointer_lost, 1.01);  // the first reason is kept
    loop.run(1.0, 3.0);
    EXPECT_EQ(loop.controller.stop_reason(), reason);
    EXPECT_EQ(loop.controller.stop_time_s(), 1.0);
    EXPECT_TRUE(loop.controller.at_rest());
    // The first command after the stop is already zero (full speed / max acceleration = 0.1 s).
    std::size_t first = 0;
    while (loop.command_times[first] < 1.0) ++first;
    EXPECT_EQ(loop.commands[first].velocity_rad_s, 0.0);
    EXPECT_TRUE(loop.commands[first].stopping);
    for (std::size_t i = first; i < loop.commands.size(); ++i) EXPECT_EQ(loop.commands[i].velocity_rad_s, 0.0);
    loop.controller.start(3.0);
    loop.run(3.0, 4.0);
    EXPECT_FALSE(loop.controller.stopping());
    EXPECT_NE(loop.commands.back().velocity_rad_s, 0.0);
  }
}

TEST(TrackingController, StopsWhenThePointerIsLostNotOnAShortGap) {
  Loop loop;
  loop.gyro_rad = [&](double t) { return 1e-4 * t; };
  loop.pointer_visible = [](double t) { return !(t > 10.0 && t < 10.1); };  // two frames missing
  loop.run(0.0, 12.0);
  EXPECT_FALSE(loop.controller.stopping());
  loop.pointer_visible = [](double t) { return t < 12.5; };
  loop.run(12.0, 14.0);
  ASSERT_TRUE(loop.controller.stopping());
  EXPECT_EQ(loop.controller.stop_reason(), StopReason::pointer_lost);
  EXPECT_NEAR(loop.controller.stop_time_s(), 12.48 + loop.controller.config().pointer_lost_after_s, 1e-9);
  EXPECT_TRUE(loop.controller.at_rest());
}

TEST(TrackingController, ClosedLoopOnThePhysicalGyroKeepsThePointerOnZero) {
  // The paper's instrument (sim/physical_gyro), the simulated instrument's drive
  // (DrivenAlidade), 25 Hz camera without noise, a command every 0.1 s acting 50 ms later.
  sim::PhysicalGyroParams params;
  const double north = params.instrument.north_gon;
  sim::PhysicalGyro gyro(params, sim::InitialSwing{}, north + 0.3);
  const auto at = [](double t) {
    return Clock::time_point{} + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
  };
  DrivenAlidade alidade(north + 0.3, at(0.0));
  TrackingController controller{TrackingControllerConfig{}};
  controller.start(0.0);
  std::vector<std::pair<double, double>> pending;
  double sum2 = 0.0;
  int n = 0;
  for (long step = 1; step <= 24000; ++step) {  // 5 ms steps, 120 s
    const double t = step * 0.005;
    gyro.advance_to(t, alidade.hz_gon(at(t)));
    if (!pending.empty() && pending.front().first <= t) {
      alidade.command_velocity(pending.front().second, at(t));
      pending.erase(pending.begin());
    }
    if (step % 8 == 0) {
      controller.on_frame(t, gyro.pointer_incr());
      if (t >= 60.0) {
        sum2 += gyro.pointer_incr() * gyro.pointer_incr();
        ++n;
      }
    }
    if (step % 20 == 0) pending.emplace_back(t + 0.05, controller.command(t).velocity_rad_s);
  }
  const double rms = std::sqrt(sum2 / n);
  EXPECT_LT(rms, 0.05);
  // The gyro swings on; the alidade went with it (not a trivial still gyro).
  EXPECT_GT(std::abs(core::north::normalize_difference_gon(alidade.hz_gon(at(120.0)) - (north + 0.3))), 0.01);
}

}  // namespace
}  // namespace gyrod::link
