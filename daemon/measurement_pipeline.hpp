#pragma once
// The pipeline the shipped gyrod runs: capture (camera, replay through the fake V4L2
// device, or the simulator) -> lock-free frame queue -> pointer readout -> incremental
// oscillation fit, one FrameRecord per frame. Runs on the daemon's processing thread;
// the capture thread is the Capture's own.
//
// Real-time path (next()): one pop from the SPSC queue, the readout into a reading
// owned here, one fitter sample, and the record filled in place: no allocation after
// warm-up, no lock shared with the capture thread.
//
// MJPEG band decode: after each frame the capture is told the rows the readout reads
// (capture::readout_rows: pointer rows and tick rows), and only those are decoded from
// the next MJPEG frame; the first frame of a measurement is decoded whole (the tick
// rows may be searched in it). Snapshots and recordings take the raw buffer, never
// these frames. GYROD_MJPEG_DECODE=full in the environment decodes every frame whole
// (for comparison: bench_daemon_live_cpu).

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "capture/capture.hpp"
#include "capture/frame.hpp"
#include "capture/open_capture.hpp"
#include "core/fit/incremental_fitter.hpp"
#include "core/readout/pointer_readout.hpp"
#include "daemon/fit_feed.hpp"
#include "daemon/pipeline.hpp"

namespace gyrod::daemon {

class MeasurementPipeline final : public Pipeline {
 public:
  /// Maps and validates the configuration (InputError naming the key); opens nothing yet.
  explicit MeasurementPipeline(const config::Config& config);
  /// As above, then `adjust` edits the capture options mapped from the config: for
  /// benches and tests (e.g. clock timestamps on the fake device), not the daemon.
  MeasurementPipeline(const config::Config& config, const std::function<void(capture::CaptureOptions&)>& adjust);
  ~MeasurementPipeline() override;

  void start(Heartbeat& heartbeat) override;
  StepResult next(std::chrono::milliseconds timeout, PipelineFrame& out) override;
  void begin_measurement(const MeasurementSetup& setup) override;
  FitFields end_measurement() override;
  [[nodiscard]] SourceState source_state() const override;
  [[nodiscard]] std::string describe_source() const override;
  void stop() override;
  void processing_finished() override;
  bool set_frame_tap(FrameTap* tap) override;
  [[nodiscard]] nlohmann::json capture_metadata() const override;
  [[nodiscard]] std::optional<std::int64_t> source_frames_lost() const override;

  /// The capture timestamp (s, on the capture's clock: Frame::timestamp_s) of the
  /// running measurement's first frame, where its t = 0; empty before that frame.
  /// Processing thread only.
  [[nodiscard]] std::optional<double> measurement_origin_s() const { return first_timestamp_s_; }

 private:
  void fill_reading(const capture::Frame& frame, FrameRecord& record);
  void fill_fit(FrameRecord& record) const;
  void check_scale_labelling(const core::readout::TickScale& ticks) const;
  void report_wrong_size(const cv::Mat& grey);

  config::Config config_;
  std::string source_;
  capture::CaptureOptions options_;
  core::readout::PointerReadout readout_;
  core::readout::PointerReading reading_;
  std::unique_ptr<capture::Capture> capture_;
  Heartbeat* heartbeat_ = nullptr;
  FrameTap* tap_ = nullptr;  ///< the recorder, if any (processing thread, in next())
  std::atomic<capture::CaptureState> capture_state_{capture::CaptureState::opening};

  // The running measurement (processing thread only).
  std::optional<core::fit::IncrementalFitter> fitter_;
  std::optional<double> first_timestamp_s_;
  FitFeed feed_;
  bool scale_checked_ = false;          ///< the tick scale's labelling was logged for this measurement
  bool pointer_rows_reported_ = false;  // once per measurement: the rows the pointer is read in
  bool band_decode_ = true;             ///< MJPEG: decode only the readout's rows (GYROD_MJPEG_DECODE)
  int wrong_size_cols_ = -1;            ///< the frame size last reported as unreadable
  int wrong_size_rows_ = -1;
};

}  // namespace gyrod::daemon
