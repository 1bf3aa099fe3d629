#include "link/alidade.hpp"

#include <algorithm>
#include <cmath>

#include "core/north/angle_gon.hpp"

namespace gyrod::link {

double FixedAlidade::hz_gon(Clock::time_point) {
  const std::lock_guard lock(mutex_);
  return hz_gon_;
}

void FixedAlidade::set(double hz_gon) {
  const std::lock_guard lock(mutex_);
  hz_gon_ = core::north::normalize_direction_gon(hz_gon);
}

DrivenAlidade::DrivenAlidade(double hz_gon, Clock::time_point start, double max_acceleration_rad_s2)
    : hz_rad_(hz_gon * core::north::kRadPerGon), max_acceleration_(max_acceleration_rad_s2), at_(start) {}

void DrivenAlidade::advance(Clock::time_point to) {
  if (to <= at_) return;
  double dt = std::chrono::duration<double>(to - at_).count();
  at_ = to;
  // Ramp toward the commanded velocity, then coast at it.
  const double dv = target_rad_s_ - velocity_rad_s_;
  const double ramp_s = std::abs(dv) / max_acceleration_;
  const double t1 = std::min(dt, ramp_s);
  const double a = dv >= 0 ? max_acceleration_ : -max_acceleration_;
  hz_rad_ += velocity_rad_s_ * t1 + 0.5 * a * t1 * t1;
  velocity_rad_s_ += a * t1;
  dt -= t1;
  if (t1 >= ramp_s) velocity_rad_s_ = target_rad_s_;
  hz_rad_ += velocity_rad_s_ * dt;
}

double DrivenAlidade::hz_gon(Clock::time_point at) {
  const std::lock_guard lock(mutex_);
  advance(at);
  return core::north::normalize_direction_gon(hz_rad_ / core::north::kRadPerGon);
}

double DrivenAlidade::velocity_rad_s(Clock::time_point at) {
  const std::lock_guard lock(mutex_);
  advance(at);
  return velocity_rad_s_;
}

void DrivenAlidade::command_velocity(double hz_rad_s, Clock::time_point at) {
  const std::lock_guard lock(mutex_);
  advance(at);
  target_rad_s_ = hz_rad_s;
}

}  // namespace gyrod::link
