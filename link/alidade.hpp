#pragma once
// The simulated instrument's alidade: its true Hz direction at a moment and, for a
// motorised instrument, its drive. The simulated total station reads it for every
// TMC_GetAngle5 and drives it with MOT_SetVelocity; a physical gyro simulator reads it
// as the input of the gyro's equations. Thread-safe: the station's thread and the
// simulator's call it concurrently.

#include <chrono>
#include <mutex>

namespace gyrod::link {

using Clock = std::chrono::steady_clock;

class Alidade {
 public:
  Alidade() = default;
  Alidade(const Alidade&) = delete;
  Alidade& operator=(const Alidade&) = delete;
  virtual ~Alidade() = default;

  /// The true Hz direction at `at` (not before the latest velocity command), gon, [0, 400).
  [[nodiscard]] virtual double hz_gon(Clock::time_point at) = 0;
  /// Motorised only: turn at `hz_rad_s` from `at` on (reached with the drive's acceleration).
  virtual void command_velocity(double hz_rad_s, Clock::time_point at) = 0;
  [[nodiscard]] virtual bool motorised() const = 0;
};

/// A clamped alidade that does not move (a gyro measurement at one setting).
class FixedAlidade final : public Alidade {
 public:
  explicit FixedAlidade(double hz_gon) : hz_gon_(hz_gon) {}
  [[nodiscard]] double hz_gon(Clock::time_point) override;
  void command_velocity(double, Clock::time_point) override {}
  [[nodiscard]] bool motorised() const override { return false; }
  /// Turn it by hand to a new direction (between measurements).
  void set(double hz_gon);

 private:
  std::mutex mutex_;
  double hz_gon_;
};

/// A motorised alidade: the velocity follows each command with a bounded acceleration;
/// the direction is the integral. Evaluated at non-decreasing times.
class DrivenAlidade final : public Alidade {
 public:
  DrivenAlidade(double hz_gon, Clock::time_point start, double max_acceleration_rad_s2 = 2.0);
  [[nodiscard]] double hz_gon(Clock::time_point at) override;
  void command_velocity(double hz_rad_s, Clock::time_point at) override;
  [[nodiscard]] bool motorised() const override { return true; }
  /// The velocity now (rad/s), for the simulator's checks.
  [[nodiscard]] double velocity_rad_s(Clock::time_point at);

 private:
  void advance(Clock::time_point to);

  std::mutex mutex_;
  double hz_rad_;
  double velocity_rad_s_ = 0.0;
  double target_rad_s_ = 0.0;
  double max_acceleration_;
  Clock::time_point at_;
};

}  // namespace gyrod::link
