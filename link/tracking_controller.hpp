#pragma once
// Automatic tracking ("Nachfuehren", the paper's (19)-(22); a stretch goal): turn a
// motorised alidade with velocity commands so that the gyro scale's zero stays on the
// pointer. Pure computation: time is the caller's (seconds on one host axis), no threads,
// no clocks, no I/O; the caller sends each command over GeoCOM (MOT_SetVelocity) and
// feeds in every camera frame.
//
// The pointer u (incr) is the gyro's direction relative to the scale zero, (12):
// alpha = alpha_S + s C u. The controller keeps a model of the alidade from its own
// commands (each takes effect `command_latency_s` after it is sent: half the GeoCOM round
// trip), so every frame gives an estimate of the gyro's direction on the circle,
//   g_i = alidade_model(t_i) + s C u_i,
// independent of how the alidade moved. A least-squares quadratic over the last
// `estimator_window_s` of g (3 s: ~4.6 periods of the 1.5 Hz overtone w2K, which the
// alidade must not follow, and 1/150 of the slow w1K swing it must) gives the gyro's
// direction and rate in the middle of the time the new command will act (from
// t_eff = now + latency for one command interval); the command is
//   v = g'(t_aim) + gain (g(t_aim) - alidade_model(t_aim)),
// a velocity feed-forward plus a proportional correction of the predicted error (a
// Smith predictor: the latency is inside the model, not inside the loop). A quadratic,
// not a line: a line's lag would leave an error in phase with the swing, i.e. a residual
// tape torque that changes w1K (the stiffness c4K + c4T instead of c4K).
//
// Limits: |v| <= max_velocity, |v - v_previous| <= max_acceleration * (time since the
// previous command). Stop conditions (pointer lost, link failed, stop requested, gyrod
// stopping) latch: from then on the commands ramp to zero within the acceleration limit
// (at the defaults, from full speed in one command) and stay there; start() arms again.
// Bounded work per call, no allocation after construction.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gyrod::link {

struct TrackingLimits {
  /// ~0.29 deg/s, 1.8 incr/s at C = 0.179 gon/incr: 20x the fastest gyro swing (~2.2e-4
  /// rad/s), enough to catch a pointer a few increments off zero in seconds.
  double max_velocity_rad_s = 5.0e-3;
  /// From full speed to rest in 0.1 s (one command at the GeoCOM rate).
  double max_acceleration_rad_s2 = 0.05;
};

struct TrackingControllerConfig {
  double c_gon_per_incr = 0.17909;  ///< the gyro scale's constant C (NOTES.md (12))
  int scale_sign = +1;              ///< s: +1 when u grows with the circle reading
  TrackingLimits limits;
  double command_latency_s = 0.05;  ///< send -> the instrument acts (half the ~100 ms GeoCOM round trip)
  /// The estimator's window: longer averages the camera's noise better but makes the
  /// alidade's wander slower, i.e. correlated noise in Hz(t) that the readings fit takes
  /// for white (bench_auto_tracking: 3 s and 2/s gave z rms ~1.1 for w1K, 6 s 1.5, 12 s 2.2).
  double estimator_window_s = 3.0;
  double gain_per_s = 2.0;             ///< proportional gain on the predicted error
  double pointer_lost_after_s = 0.16;  ///< no pointer for this long: stop (4 frames at 25 Hz)
  double max_frame_rate_hz = 60.0;     ///< sizes the sample buffer
};

enum class StopReason { none, pointer_lost, link_failed, stop_requested, gyrod_stopping };
[[nodiscard]] std::string_view to_string(StopReason reason);

struct TrackingCommand {
  double velocity_rad_s = 0.0;  ///< for MOT_SetVelocity (positive: the circle reading grows)
  bool stopping = false;        ///< a stop condition holds (the velocity ramps to or is zero)
  /// The predicted pointer at the command's effect (incr; the error the command corrects).
  double predicted_pointer_incr = 0.0;
};

class TrackingController {
 public:
  /// InputError for a non-positive C, limit, window, gain or a sign other than +-1.
  explicit TrackingController(const TrackingControllerConfig& config);

  /// Arms the controller at `t_s` with the drive at rest (clears the samples and any stop).
  void start(double t_s);

  /// A camera frame at `t_s` (mid-exposure, non-decreasing): the pointer in incr, or
  /// nullopt when the frame shows none.
  void on_frame(double t_s, std::optional<double> pointer_incr);

  /// A stop condition at `t_s` (latches; the first reason is kept).
  void stop(StopReason reason, double t_s);

  /// The velocity to send at `now_s` (non-decreasing), within the limits; it is recorded
  /// as sent, so call it only when it goes out. Detects a lost pointer itself.
  [[nodiscard]] TrackingCommand command(double now_s);

  [[nodiscard]] bool stopping() const { return stop_reason_ != StopReason::none; }
  [[nodiscard]] StopReason stop_reason() const { return stop_reason_; }
  /// When the stop condition arose (as given to stop(), or when the pointer was lost).
  [[nodiscard]] double stop_time_s() const { return stop_time_s_; }
  /// The drive was commanded to rest after a stop condition.
  [[nodiscard]] bool at_rest() const { return stopping() && last_velocity_rad_s_ == 0.0; }
  [[nodiscard]] const TrackingControllerConfig& config() const { return config_; }

 private:
  struct Sample {
    double t_s;
    double gyro_rad;  ///< g = alidade model + s C u
  };
  struct Segment {
    double from_s;  ///< effect time of a command
    double velocity_rad_s;
  };
  [[nodiscard]] double alidade_model_rad(double t_s) const;
  void forget_segments_before(double t_s);
  [[nodiscard]] double limited(double wanted, double now_s) const;

  TrackingControllerConfig config_;
  double c_rad_per_incr_;
  std::vector<Sample> samples_;  ///< ring buffer
  std::size_t head_ = 0, count_ = 0;
  std::vector<Segment> segments_;  ///< commands not yet folded into base_, in effect order (ring)
  std::size_t seg_head_ = 0, seg_count_ = 0;
  double base_s_ = 0.0;  ///< the model's integral is base_rad_ at base_s_ with base_velocity_
  double base_rad_ = 0.0;
  double base_velocity_rad_s_ = 0.0;
  double last_frame_s_ = 0.0;
  double last_pointer_s_ = 0.0;
  double last_command_s_ = 0.0;
  double stop_time_s_ = 0.0;
  double command_interval_s_ = 0.0;  ///< running mean of the time between commands
  double last_velocity_rad_s_ = 0.0;
  StopReason stop_reason_ = StopReason::none;
};

}  // namespace gyrod::link
