#include "daemon/measurement_pipeline.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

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
    case core::fit::FitState::suspect:
      return FitState::suspect;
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
  f.state_reason.assign(e.criterion_text());
  f.mean_incr = value_of(e.mean_incr);
  f.mean_sigma_incr = sigma_of(e.mean_incr);  // the total (export and north use it)
  f.mean_sigma_stat_incr = e.mean_sigma_stat_incr;
  f.mean_sigma_sys_incr = e.mean_sigma_sys_incr;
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
  f.residual_chi2 = e.checks.chi2_per_dof;
  if (e.mean_incr) f.sigma_inflation = e.checks.sigma_inflation;
  f.rejected_recent = e.checks.rejected_recent_fraction;
  f.likely_kind = e.likely_kind;
  return f;
}

const char* event_name(core::fit::FitEventKind kind) {
  switch (kind) {
    case core::fit::FitEventKind::rejected_run:
      return "rejected_run";
    case core::fit::FitEventKind::rejected_run_end:
      return "rejected_run_end";
    case core::fit::FitEventKind::suspect:
      return "suspect";
    case core::fit::FitEventKind::suspect_end:
      return "suspect_end";
  }
  return "unknown";
}

FitEventRecord to_event_record(const core::fit::FitEvent& e, std::int64_t seq) {
  FitEventRecord r;
  r.seq = seq;
  r.t_s = e.t_s;
  r.event = event_name(e.kind);
  r.since_s = e.since_t_s;
  if (e.kind == core::fit::FitEventKind::rejected_run || e.kind == core::fit::FitEventKind::rejected_run_end) {
    r.frames = e.frames;
  }
  r.message.assign(e.message_text());
  return r;
}

}  // namespace

MeasurementPipeline::MeasurementPipeline(const config::Config& config)
    : config_(config),
      source_(capture_source(config)),
      options_(capture_options(config)),
      readout_(readout_config(config)) {
  options_.log = log::write_capture;
  if (const char* decode = std::getenv("GYROD_MJPEG_DECODE"); decode != nullptr && std::strcmp(decode, "full") == 0) {
    band_decode_ = false;
  }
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
  if (!band_decode_) log::info("GYROD_MJPEG_DECODE=full: MJPEG frames are decoded whole, not only the readout's rows");
}

void MeasurementPipeline::processing_finished() {
  if (capture_) capture_->stop_delivering();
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

std::optional<std::int64_t> MeasurementPipeline::source_frames_lost() const {
  // Every frame that never became a FrameRecord: gaps, error buffers, corrupt payloads,
  // queue drops, timestamp jumps (capture::CaptureCounters::lost).
  return capture_ ? capture_->counters().lost : 0;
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
  out.fit_event.reset();
  record.seq = frame.sequence();
  out.source_frames_lost = frame.frames_lost();
  fill_reading(frame, record);
  // The next MJPEG frame is decoded in the rows the readout reads (all while it has none).
  if (band_decode_) capture_->set_decode_rows(capture::readout_rows(readout_, reading_));
  if (tap_ != nullptr) tap_->on_frame(frame.raw());
  const double timestamp_s = frame.timestamp_s();
  frame.release();  // the buffer goes back to the driver before the fit runs

  if (fitter_) {
    if (!first_timestamp_s_) first_timestamp_s_ = timestamp_s;
    const double t_s = timestamp_s - *first_timestamp_s_;
    record.t_s = t_s;
    if (feed_.add(readout_, reading_, t_s, *fitter_)) {
      if (const auto& event = fitter_->estimate().event) out.fit_event = to_event_record(*event, record.seq);
    }
    fill_fit(record);
  }
  return StepResult::frame;
}

void MeasurementPipeline::fill_reading(const capture::Frame& frame, FrameRecord& record) {
  readout_.process(frame.grey(), reading_);
  record.camera_shift_px = finite(reading_.camera_shift_px);
  record.scale = core::readout::name(reading_.scale_mode);
  if (readout_.config().scale.mode == core::readout::ScaleMode::ticks) {
    record.scale_reason = readout_.tick_scale().reason();
  }
  if (!pointer_rows_reported_ && reading_.ok()) {
    pointer_rows_reported_ = true;
    const auto used = readout_.pointer_rows();
    if (used.begin != config_.pointer.rows[0] || used.end != config_.pointer.rows[1]) {
      log::info(
          "pointer: read in rows [%d, %d) of pointer.rows = [%d, %d]: the rows at the ends do not hold the pointer "
          "(bent by the optics' distortion, or beyond its length)",
          used.begin, used.end, config_.pointer.rows[0], config_.pointer.rows[1]);
    }
  }
  const core::readout::TickScale& ticks = readout_.tick_scale();
  if (ticks.state() == core::readout::TickScaleState::ready) {
    record.scale_model = core::readout::name(ticks.geometry_fit().model);
    record.scale_ticks = ticks.reference_ticks();
    record.scale_zero_offset_px = finite(ticks.zero_offset_px());
    record.scale_pitch_ratio = finite(ticks.pitch_ratio());
    if (!scale_checked_) {
      scale_checked_ = true;
      check_scale_labelling(ticks);
    }
  } else if (ticks.labelling_contradicted() && !scale_checked_) {
    scale_checked_ = true;
    const std::string_view why = ticks.reason();
    log::error("scale: %.*s (scale.px_per_incr = %g px)", static_cast<int>(why.size()), why.data(),
               readout_.config().scale.px_per_incr);
  }
  if (reading_.ok()) {
    record.position_incr = reading_.position_incr;
    record.position_px = reading_.position_px;
    record.position_sigma_incr = finite(reading_.sigma_incr);
  } else {
    record.reason = core::readout::name(reading_.status);
    if (reading_.status == core::readout::ReadoutStatus::wrong_size) report_wrong_size(frame.grey());
  }
}

void MeasurementPipeline::check_scale_labelling(const core::readout::TickScale& ticks) const {
  // Once per measurement: what the ticks show against the [scale] that labels them.
  const double pitch = readout_.config().scale.px_per_incr;
  const double offset = ticks.zero_offset_px();
  if (std::abs(offset) > 0.25 * pitch) {
    log::warning(
        "scale: the zero tick is %.2f px from scale.zero_px (%.1f px): the tick nearest it is taken as zero; if the "
        "camera moved since calibration, check the labelling (gyroctl calibrate-scale)",
        -offset, readout_.config().scale.zero_px);
  }
  if (std::abs(ticks.pitch_ratio() - 1.0) > 0.05) {
    log::warning("scale: the ticks are %.3f px apart at the zero tick, scale.px_per_incr says %.3f px",
                 ticks.pitch_ratio() * pitch, pitch);
  }
  const std::string_view model = core::readout::name(ticks.geometry_fit().model);
  log::info("scale: through %d ticks, %.*s map, zero tick %.3f px from scale.zero_px", ticks.reference_ticks(),
            static_cast<int>(model.size()), model.data(), -offset);
}

void MeasurementPipeline::report_wrong_size(const cv::Mat& grey) {
  // Once per frame size: a config that does not fit the frames reads nothing, and says so.
  if (grey.cols == wrong_size_cols_ && grey.rows == wrong_size_rows_) return;
  wrong_size_cols_ = grey.cols;
  wrong_size_rows_ = grey.rows;
  log::error(
      "the source's frames are %dx%d, and the pointer readout cannot use them (pointer.rows = [%d, %d], "
      "scale.zero_px = %g): every such frame reads \"wrong_size\"; set pointer.rows inside the image "
      "(docs/readout.md)",
      grey.cols, grey.rows, config_.pointer.rows[0], config_.pointer.rows[1], config_.scale.zero_px);
}

void MeasurementPipeline::fill_fit(FrameRecord& record) const {
  record.fit = to_fit_fields(fitter_->estimate());
  record.curve = fit_curve_of(fitter_->estimate());
  if (readout_.scale_provisional()) {
    // FitFeed holds the readings back meanwhile (fit_feed.cpp says why): say so.
    record.fit.state_reason.assign(
        "acquiring: the tick scale's reference is averaged over the measurement's first frames; the fit starts "
        "with it, these readings converted again");
  } else if (readout_.tick_scale().labelling_contradicted()) {
    // No reading will come until [scale] is corrected: the fit waits for nothing else.
    record.fit.state_reason.assign(
        "acquiring: no readings: the ticks contradict [scale]'s pitch (scale_reason says how; gyroctl "
        "calibrate-scale proposes one)");
  }
}

void MeasurementPipeline::begin_measurement(const MeasurementSetup& setup) {
  fitter_.emplace(
      fit_config(setup, config_.source.kind == config::SourceConfig::Kind::sim ? config_.sim.fps : config_.camera.fps));
  feed_.reset(*fitter_);
  first_timestamp_s_.reset();
  readout_.reset();
  if (capture_) capture_->set_decode_rows({});  // the first frame whole: its tick rows may be searched
  scale_checked_ = false;
  pointer_rows_reported_ = false;
}

FitFields MeasurementPipeline::end_measurement() {
  if (!fitter_) return FitFields{};
  const FitFields fields = to_fit_fields(fitter_->final_summary());
  fitter_.reset();
  return fields;
}

}  // namespace gyrod::daemon
