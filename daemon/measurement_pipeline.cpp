#include "daemon/measurement_pipeline.hpp"

#include <cmath>

#include "daemon/log.hpp"
#include "daemon/pipeline_settings.hpp"

namespace gyrod::daemon {

namespace {

FitState to_fit_state(core::fit::FitState state) {
  switch (state) {
    case core::fit::FitState::estimating:
      return FitState::estimating;
    case core::fit::FitState::converged:
      return FitState::converged;
    case core::fit::FitState::acquiring:
      break;
  }
  return FitState::acquiring;
}

std::optional<double> value_of(const std::optional<core::fit::ParameterEstimate>& p) {
  if (!p) return std::nullopt;
  return p->value;
}

std::optional<double> sigma_of(const std::optional<core::fit::ParameterEstimate>& p) {
  if (!p) return std::nullopt;
  return p->sigma;
}

std::optional<double> finite(double x) {
  if (!std::isfinite(x)) return std::nullopt;
  return x;
}

FitFields to_fit_fields(const core::fit::FitEstimate& e) {
  FitFields f;
  f.state = to_fit_state(e.state);
  f.mean_incr = value_of(e.mean_incr);
  f.mean_sigma_incr = sigma_of(e.mean_incr);
  f.omega_rad_s = value_of(e.omega_rad_s);
  f.omega_sigma_rad_s = sigma_of(e.omega_rad_s);
  f.amplitude_incr = value_of(e.amplitude_incr);
  f.amplitude_sigma_incr = sigma_of(e.amplitude_incr);
  f.damping_per_s = value_of(e.damping_per_s);
  f.damping_sigma_per_s = sigma_of(e.damping_per_s);
  f.drift_incr_per_s = value_of(e.drift_incr_per_s);
  if (e.overtone) {
    f.omega2_rad_s = e.overtone->omega_rad_s.value;
    f.omega2_sigma_rad_s = e.overtone->omega_rad_s.sigma;
  }
  f.residual_rms_incr = e.residual_rms_incr;
  f.time_to_target_s = e.time_to_target_s;
  return f;
}

}  // namespace

MeasurementPipeline::MeasurementPipeline(const config::Config& config)
    : config_(config),
      source_(capture_source(config)),
      options_(capture_options(config)),
      readout_(readout_config(config)) {
  options_.log = log::write_capture;
  // The capture logs its own transitions; the daemon only needs the state for STATUS.
  options_.on_state = [this](capture::CaptureState state, std::string_view) {
    capture_state_.store(state, std::memory_order_relaxed);
  };
}

MeasurementPipeline::MeasurementPipeline(const config::Config& config,
                                         const std::function<void(capture::CaptureOptions&)>& adjust)
    : MeasurementPipeline(config) {
  if (adjust) adjust(options_);
}

MeasurementPipeline::~MeasurementPipeline() {
  stop();
}

void MeasurementPipeline::start(Heartbeat& heartbeat) {
  heartbeat_ = &heartbeat;
  capture_ = capture::open_capture(source_, options_);
}

void MeasurementPipeline::stop() {
  if (capture_) {
    capture_->stop();
  }
}

bool MeasurementPipeline::set_frame_tap(FrameTap* tap) {
  tap_ = tap;
  return true;
}

nlohmann::json MeasurementPipeline::capture_metadata() const {
  if (!capture_) return nlohmann::json::object();
  const capture::CaptureInfo info = capture_->info();
  return info.valid ? to_json(info) : nlohmann::json::object();
}

SourceState MeasurementPipeline::source_state() const {
  switch (capture_state_.load(std::memory_order_relaxed)) {
    case capture::CaptureState::opening:
      return SourceState::starting;
    case capture::CaptureState::streaming:
      return SourceState::streaming;
    case capture::CaptureState::stalled:
    case capture::CaptureState::device_lost:
    case capture::CaptureState::reopening:
      return SourceState::waiting;
    case capture::CaptureState::ended:
    case capture::CaptureState::stopped:
      return SourceState::ended;
    case capture::CaptureState::failed:
      break;
  }
  return SourceState::failed;
}

std::string MeasurementPipeline::describe_source() const {
  if (!capture_) return source_;
  const capture::CaptureInfo info = capture_->info();
  if (!info.valid) return source_;
  return source_ + " (" + to_json(info).dump() + ")";
}

StepResult MeasurementPipeline::next(std::chrono::milliseconds timeout, PipelineFrame& out) {
  capture::Frame frame;
  const capture::PopResult result = capture_->pop(frame, timeout);
  // The capture thread's loop count: it stops moving only if that thread is wedged.
  heartbeat_->capture.store(capture_->loop_count(), std::memory_order_relaxed);
  if (result == capture::PopResult::ended) return StepResult::end_of_stream;
  if (result == capture::PopResult::timeout) return StepResult::timeout;

  FrameRecord& record = out.record;
  record = FrameRecord{};
  record.seq = frame.sequence();
  out.source_frames_lost = frame.frames_lost();
  fill_reading(frame, record);
  if (tap_ != nullptr) tap_->on_frame(frame.raw());
  const double timestamp_s = frame.timestamp_s();
  frame.release();  // the buffer goes back to the driver before the fit runs

  if (fitter_) {
    if (!first_timestamp_s_) first_timestamp_s_ = timestamp_s;
    const double t_s = timestamp_s - *first_timestamp_s_;
    record.t_s = t_s;
    if (record.position_incr) {
      fitter_->add_sample(t_s, *record.position_incr);
    }
    fill_fit(record);
  }
  return StepResult::frame;
}

void MeasurementPipeline::fill_reading(const capture::Frame& frame, FrameRecord& record) {
  readout_.process(frame.grey(), reading_);
  record.camera_shift_px = finite(reading_.camera_shift_px);
  if (reading_.ok()) {
    record.position_incr = reading_.position_incr;
    record.position_px = reading_.position_px;
    record.position_sigma_incr = finite(reading_.sigma_incr);
  } else {
    record.reason = core::readout::name(reading_.status);
  }
}

void MeasurementPipeline::fill_fit(FrameRecord& record) const {
  record.fit = to_fit_fields(fitter_->estimate());
  record.curve = fit_curve_of(fitter_->estimate());
}

void MeasurementPipeline::begin_measurement(const MeasurementSetup& setup) {
  fitter_.emplace(
      fit_config(setup, config_.source.kind == config::SourceConfig::Kind::sim ? config_.sim.fps : config_.camera.fps));
  first_timestamp_s_.reset();
  readout_.reset();
}

FitFields MeasurementPipeline::end_measurement() {
  if (!fitter_) return FitFields{};
  const FitFields fields = to_fit_fields(fitter_->final_summary());
  fitter_.reset();
  return fields;
}

}  // namespace gyrod::daemon
