#include "sim/measurement_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/error.hpp"

namespace gyrod::sim {

namespace {

// Independent random streams per frame, derived from (seed, frame, purpose).
enum class Stream : std::uint32_t { timing = 1, noise = 2 };

std::mt19937_64 frame_rng(std::uint64_t seed, std::int64_t sequence, Stream stream) {
  const auto n = static_cast<std::uint64_t>(sequence);
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(n >> 32),
                    static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(seq);
}

void validate(const TimingParams& t) {
  auto require = [](bool ok, const char* message) {
    if (!ok) {
      throw InputError(std::string("simulated timing: ") + message);
    }
  };
  require(t.fps > 0.1 && t.fps <= 1000.0, "fps must be in (0.1, 1000]");
  require(t.duration_s >= 0.0 && t.duration_s <= 48 * 3600.0, "duration_s must be in [0, 48 h]");
  require(t.exposure_s >= 0.0 && t.exposure_s <= 1.0 / t.fps, "exposure_s must be in [0, 1/fps]");
  require(t.jitter_s >= 0.0, "jitter_s must be >= 0");
  require(t.timestamp_error_s >= 0.0, "timestamp_error_s must be >= 0");
  require(t.drop_probability >= 0.0 && t.drop_probability < 1.0, "drop_probability must be in [0, 1)");
}

}  // namespace

MeasurementSimulator::MeasurementSimulator(const SimulationParams& params) : params_(params), renderer_(params.scene) {
  validate(params_.timing);
  nominal_frames_ = static_cast<std::int64_t>(std::floor(params_.timing.duration_s * params_.timing.fps + 1e-9)) + 1;
}

double MeasurementSimulator::display_shift_at(double t_s) const {
  const auto& s = params_.scene;
  double shift = s.camera_drift_px_per_s * t_s;
  if (s.camera_step_px != 0.0 && t_s >= s.camera_step_time_s) {
    shift += s.camera_step_px;
  }
  if (s.camera_thermal_drift_px != 0.0) {
    shift += s.camera_thermal_drift_px * -std::expm1(-t_s / s.camera_thermal_tau_s);
  }
  return shift;
}

double MeasurementSimulator::pointer_column_px(double position_incr, double display_shift_px) const {
  const auto& scale = params_.scene.scale;
  return scale.zero_px + display_shift_px + scale.sign * scale.px_per_incr * position_incr;
}

double MeasurementSimulator::true_pointer_image_x_px(double position_incr, double display_shift_px) const {
  const SceneGeometry& geometry = renderer_.geometry();
  if (!geometry.warped()) {
    return pointer_column_px(position_incr, display_shift_px);
  }
  // Where the pointer's centre line crosses the middle of the pointer rows in the image.
  return geometry.image_point({geometry.display_x_px(position_incr), geometry.pointer_mid_row_y()}, display_shift_px).x;
}

std::optional<SimulatedFrame> MeasurementSimulator::frame(std::int64_t sequence) const {
  if (sequence < 0 || sequence >= nominal_frames_) {
    return std::nullopt;
  }
  const auto& timing = params_.timing;
  double t = static_cast<double>(sequence) / timing.fps;
  double reported = t;
  if (sequence > 0) {  // the first frame defines t = 0 and is never lost
    auto rng = frame_rng(params_.seed, sequence, Stream::timing);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    if (uniform(rng) < timing.drop_probability) {
      return std::nullopt;
    }
    // Each clamped to 0.2 frame, so instants and timestamps stay strictly increasing.
    const double limit = 0.2 / timing.fps;
    std::normal_distribution<double> standard(0.0, 1.0);
    const double jitter = standard(rng);
    const double error = standard(rng);
    t += std::clamp(timing.jitter_s * jitter, -limit, limit);
    reported = t + std::clamp(timing.timestamp_error_s * error, -limit, limit);
  }
  SimulatedFrame f;
  f.sequence = sequence;
  f.t_s = reported;
  f.true_t_s = t;
  f.true_position_incr = params_.signal.position_at(t);
  f.display_shift_px = display_shift_at(t);
  f.true_pointer_x_px = true_pointer_image_x_px(f.true_position_incr, f.display_shift_px);
  return f;
}

std::optional<SimulatedFrame> MeasurementSimulator::next() {
  while (next_sequence_ < nominal_frames_) {
    auto f = frame(next_sequence_++);
    if (f) {
      return f;
    }
  }
  return std::nullopt;
}

void MeasurementSimulator::render(const SimulatedFrame& frame, cv::Mat& out) {
  const auto& timing = params_.timing;
  const double ppi = params_.scene.scale.px_per_incr;
  // Enough instants across the exposure that the pointer moves <= 0.002 px between them.
  const double speed_px_s = std::abs(params_.signal.velocity_at(frame.true_t_s)) * ppi;
  const int samples =
      std::clamp(static_cast<int>(std::ceil(speed_px_s * timing.exposure_s / 0.002)), 1, FrameExposure::kMaxSamples);
  FrameExposure exposure;
  exposure.sample_count = samples;
  for (int i = 0; i < samples; ++i) {
    const double instant = frame.true_t_s + timing.exposure_s * ((i + 0.5) / samples - 0.5);
    exposure.pointer_x_px[i] = pointer_column_px(params_.signal.position_at(instant), display_shift_at(instant));
  }
  exposure.display_shift_px = frame.display_shift_px;
  const auto& scene = params_.scene;
  exposure.illumination_gain =
      1.0 + scene.flicker_fraction * std::sin(2.0 * 3.14159265358979323846 * scene.flicker_hz * frame.true_t_s);
  exposure.noise_seed = frame_rng(params_.seed, frame.sequence, Stream::noise)();
  renderer_.render(exposure, out);
}

}  // namespace gyrod::sim
