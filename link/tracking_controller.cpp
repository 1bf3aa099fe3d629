#include "link/tracking_controller.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/north/angle_gon.hpp"

namespace gyrod::link {

namespace {

constexpr std::size_t kSegments = 64;  // commands in flight or not yet behind the newest frame
constexpr double kMinFitSpanS = 0.2;   // below it the rate is not estimated

void require_positive(double x, const char* name) {
  if (!(x > 0.0) || !std::isfinite(x)) {
    throw InputError(std::string("tracking controller: ") + name + " must be a positive number");
  }
}

}  // namespace

std::string_view to_string(StopReason reason) {
  switch (reason) {
    case StopReason::none:
      return "none";
    case StopReason::pointer_lost:
      return "pointer lost";
    case StopReason::link_failed:
      return "link failed";
    case StopReason::stop_requested:
      return "stop requested";
    case StopReason::gyrod_stopping:
      return "gyrod stopping";
  }
  return "unknown";
}

TrackingController::TrackingController(const TrackingControllerConfig& config) : config_(config) {
  require_positive(config.c_gon_per_incr, "c_gon_per_incr");
  require_positive(config.limits.max_velocity_rad_s, "max_velocity_rad_s");
  require_positive(config.limits.max_acceleration_rad_s2, "max_acceleration_rad_s2");
  require_positive(config.estimator_window_s, "estimator_window_s");
  require_positive(config.gain_per_s, "gain_per_s");
  require_positive(config.pointer_lost_after_s, "pointer_lost_after_s");
  require_positive(config.max_frame_rate_hz, "max_frame_rate_hz");
  if (!(config.command_latency_s >= 0.0)) throw InputError("tracking controller: command_latency_s must be >= 0");
  if (config.scale_sign != 1 && config.scale_sign != -1) {
    throw InputError("tracking controller: scale_sign must be +1 or -1");
  }
  c_rad_per_incr_ = config.scale_sign * config.c_gon_per_incr * core::north::kRadPerGon;
  samples_.resize(static_cast<std::size_t>(std::ceil(config.estimator_window_s * config.max_frame_rate_hz)) + 2);
  segments_.resize(kSegments);
  start(0.0);
}

void TrackingController::start(double t_s) {
  head_ = count_ = 0;
  seg_head_ = seg_count_ = 0;
  base_s_ = t_s;
  base_rad_ = 0.0;
  base_velocity_rad_s_ = 0.0;
  last_frame_s_ = t_s;
  last_pointer_s_ = t_s;
  last_command_s_ = t_s;
  last_velocity_rad_s_ = 0.0;
  command_interval_s_ = 0.0;
  stop_reason_ = StopReason::none;
  stop_time_s_ = 0.0;
}

double TrackingController::alidade_model_rad(double t_s) const {
  double position = base_rad_;
  double velocity = base_velocity_rad_s_;
  double at = base_s_;
  for (std::size_t i = 0; i < seg_count_; ++i) {
    const Segment& s = segments_[(seg_head_ + i) % segments_.size()];
    if (s.from_s > t_s) break;
    position += velocity * (s.from_s - at);
    at = s.from_s;
    velocity = s.velocity_rad_s;
  }
  return position + velocity * (t_s - at);
}

void TrackingController::forget_segments_before(double t_s) {
  while (seg_count_ > 0 && segments_[seg_head_].from_s <= t_s) {
    const Segment& s = segments_[seg_head_];
    base_rad_ += base_velocity_rad_s_ * (s.from_s - base_s_);
    base_s_ = s.from_s;
    base_velocity_rad_s_ = s.velocity_rad_s;
    seg_head_ = (seg_head_ + 1) % segments_.size();
    --seg_count_;
  }
}

void TrackingController::on_frame(double t_s, std::optional<double> pointer_incr) {
  if (!std::isfinite(t_s)) return;
  t_s = std::max(t_s, last_frame_s_);
  last_frame_s_ = t_s;
  forget_segments_before(t_s);  // the model is never asked about earlier times again
  if (!pointer_incr || !std::isfinite(*pointer_incr)) {
    if (!stopping() && t_s - last_pointer_s_ > config_.pointer_lost_after_s) {
      stop(StopReason::pointer_lost, last_pointer_s_ + config_.pointer_lost_after_s);
    }
    return;
  }
  last_pointer_s_ = t_s;
  samples_[(head_ + count_) % samples_.size()] = {t_s, alidade_model_rad(t_s) + c_rad_per_incr_ * *pointer_incr};
  if (count_ < samples_.size()) {
    ++count_;
  } else {
    head_ = (head_ + 1) % samples_.size();
  }
  while (count_ > 0 && samples_[head_].t_s < t_s - config_.estimator_window_s) {
    head_ = (head_ + 1) % samples_.size();
    --count_;
  }
}

void TrackingController::stop(StopReason reason, double t_s) {
  if (reason == StopReason::none || stopping()) return;
  stop_reason_ = reason;
  stop_time_s_ = t_s;
}

double TrackingController::limited(double wanted, double now_s) const {
  const double v_max = config_.limits.max_velocity_rad_s;
  const double dv_max = config_.limits.max_acceleration_rad_s2 * std::max(0.0, now_s - last_command_s_);
  const double v = std::clamp(wanted, -v_max, v_max);
  const double out = std::clamp(v, last_velocity_rad_s_ - dv_max, last_velocity_rad_s_ + dv_max);
  // Within rounding of the wanted velocity (a stop from exactly full speed): the wanted one,
  // so that a stop commands an exact zero.
  return std::abs(out - v) <= 1e-9 * v_max ? v : out;
}

TrackingCommand TrackingController::command(double now_s) {
  now_s = std::max(now_s, last_command_s_);
  if (!stopping() && now_s - last_pointer_s_ > config_.pointer_lost_after_s) {
    stop(StopReason::pointer_lost, last_pointer_s_ + config_.pointer_lost_after_s);
  }
  TrackingCommand out;
  const double t_eff = now_s + config_.command_latency_s;
  // The command holds until the next one acts: aim at the middle of that hold, or the
  // alidade falls behind the swing's acceleration by a'' hold / 2 (an error in phase
  // with the swing, i.e. a tape torque that lowers w1K).
  if (now_s > last_command_s_) {
    const double interval = std::min(now_s - last_command_s_, 1.0);
    command_interval_s_ = command_interval_s_ > 0.0 ? 0.9 * command_interval_s_ + 0.1 * interval : interval;
  }
  const double t_aim = t_eff + 0.5 * command_interval_s_;
  double wanted = 0.0;
  if (!stopping() && count_ > 0) {
    // The gyro's direction g(t_eff) and rate g'(t_eff): least squares in tau = t - t_eff,
    // a quadratic once the window spans a third of its length, a line before.
    const Sample& newest = samples_[(head_ + count_ - 1) % samples_.size()];
    const Sample& oldest = samples_[head_];
    const double span = newest.t_s - oldest.t_s;
    double g = newest.gyro_rad;
    double rate = 0.0;
    if (count_ >= 3 && span >= kMinFitSpanS) {
      const int terms = span >= config_.estimator_window_s / 3.0 ? 3 : 2;
      Eigen::Matrix3d n = Eigen::Matrix3d::Zero();
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < count_; ++i) {
        const Sample& s = samples_[(head_ + i) % samples_.size()];
        const double tau = s.t_s - t_aim;
        const Eigen::Vector3d row(1.0, tau, terms == 3 ? tau * tau : 0.0);
        n += row * row.transpose();
        r += row * (s.gyro_rad - newest.gyro_rad);
      }
      if (terms == 2) n(2, 2) = 1.0;
      const Eigen::Vector3d p = n.ldlt().solve(r);
      if (p.allFinite()) {
        g = newest.gyro_rad + p[0];
        rate = p[1];
      }
    }
    // The model's alidade at t_aim: the commands sent so far, this one not yet.
    const double error_rad = g - alidade_model_rad(t_aim);
    out.predicted_pointer_incr = error_rad / c_rad_per_incr_;
    wanted = rate + config_.gain_per_s * error_rad;
  }
  out.velocity_rad_s = limited(stopping() ? 0.0 : wanted, now_s);
  out.stopping = stopping();
  // Record it: the model's velocity changes at t_eff.
  if (seg_count_ == segments_.size()) forget_segments_before(segments_[seg_head_].from_s);
  segments_[(seg_head_ + seg_count_) % segments_.size()] = {t_eff, out.velocity_rad_s};
  ++seg_count_;
  last_command_s_ = now_s;
  last_velocity_rad_s_ = out.velocity_rad_s;
  return out;
}

}  // namespace gyrod::link
