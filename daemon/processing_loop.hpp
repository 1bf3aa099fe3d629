#pragma once
// The processing thread's loop: takes frames from the pipeline, runs the measurement
// lifecycle (autostart, START/STOP/ANNOTATE/READING from clients, end of stream, shutdown)
// and hands every record to the publisher and the journal. It never waits for a
// client or the disk: the publisher and the journal take records without blocking
// (except the --stdout stream, whose reader sets the pace by design).

#include <atomic>
#include <chrono>
#include <optional>
#include <string>

#include "config/config.hpp"
#include "daemon/daemon_stats.hpp"
#include "daemon/events.hpp"
#include "daemon/frame_recorder.hpp"
#include "daemon/handoff.hpp"
#include "daemon/journal.hpp"
#include "daemon/measurement_ids.hpp"
#include "daemon/pipeline.hpp"
#include "daemon/publisher.hpp"
#include "daemon/total_station_link.hpp"

namespace gyrod::daemon {

class ProcessingLoop {
 public:
  /// `journal`, `commands`, `recorder` and `total_station` may be null (no journal; no
  /// clients, as with --stdout; no RECORD and SNAPSHOT; no total station).
  ProcessingLoop(const config::Config& config, Pipeline& pipeline, Publisher& publisher, Journal* journal,
                 Handoff<Command>* commands, DaemonStats& stats, Heartbeat& heartbeat,
                 FrameRecorder* recorder = nullptr, TotalStationLink* total_station = nullptr);

  /// Until request_stop() or the end of the stream. A running measurement ends with
  /// end "end-of-stream" or "shutdown". Exceptions from the pipeline propagate (after
  /// the running measurement was ended with what it had: end "source-lost").
  void run();
  /// From any thread.
  void request_stop() { stop_ = true; }
  /// The publisher failed (the --stdout reader went away): not a clean end.
  [[nodiscard]] bool publisher_failed() const { return publisher_failed_.load(); }

 private:
  void handle_commands();
  void on_frame(PipelineFrame& frame);
  void publish_fit_event(FitEventRecord& event, const MeasurementId& id);
  bool begin(MeasurementKind kind, const MeasurementMetadata& metadata, ClientId requester, const std::string& tag);
  void end(EndReason reason, const MeasurementMetadata& extra, ClientId requester, const std::string& tag);
  void reply_error(ClientId client, const std::string& tag, const std::string& message);
  /// Notes without a time get gyrod's clock now.
  [[nodiscard]] MeasurementMetadata stamped(MeasurementMetadata metadata) const;
  /// ANNOTATE and READING: the running measurement's info, the journal, the clients.
  void apply_annotation(const MeasurementId& id, const MeasurementMetadata& delta, const char* cls, ClientId client,
                        const std::string& tag);
  void handle_reading(const ReadingRequest& request, ClientId client, const std::string& tag);
  // RECORD and SNAPSHOT (daemon/frame_recorder.hpp).
  void handle_record(const RecordRequest& request, ClientId client, const std::string& tag);
  void handle_snapshot(const SnapshotRequest& request, ClientId client, const std::string& tag);
  void service_recorder();
  void on_recorder_event(const RecorderEvent& e);
  void finish_recorder(RecordingEnd end);
  [[nodiscard]] static RecordingEnd recording_end_of(EndReason reason);
  // The total station (daemon/processing_loop_total_station.cpp).
  void link_started(const MeasurementInfo& info, const MeasurementMetadata& typed);
  void link_ended(const MeasurementInfo& info, const MeasurementMetadata& typed);
  void note_typed(const MeasurementId& id, const MeasurementMetadata& typed);
  [[nodiscard]] bool alpha_s_typed(const MeasurementId& id) const;
  void handle_target(const TargetRequest& request, ClientId client, const std::string& tag);
  void service_link();
  void on_link_outcome(LinkOutcome& outcome);

  const config::Config& config_;
  Pipeline& pipeline_;
  Publisher& publisher_;
  Journal* journal_;
  Handoff<Command>* commands_;
  DaemonStats& stats_;
  Heartbeat& heartbeat_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> publisher_failed_{false};

  struct Running {
    MeasurementInfo info;
    std::int64_t frames = 0;
    std::int64_t lost_at_start = 0;  ///< source_frames_lost at the last frame before the start
    std::int64_t lost = 0;
    std::optional<double> last_t_s;
    std::chrono::steady_clock::time_point last_frame_at;  ///< when the latest frame was processed
  };
  std::optional<Running> running_;
  std::int64_t source_frames_lost_ = 0;
  MeasurementIds ids_;

  FrameRecorder* recorder_;
  /// RECORD with "start": the measurement begins with the recording's first frame.
  struct RecordStart {
    std::uint64_t job = 0;
    MeasurementKind kind = MeasurementKind::gyro;
    MeasurementMetadata metadata;
  };
  std::optional<RecordStart> record_start_;
  /// A recording and the measurement it began: they end together.
  struct Tie {
    std::uint64_t job = 0;
    MeasurementId id;
  };
  std::optional<Tie> tie_;

  TotalStationLink* link_;
  /// Measurements whose alpha_s was typed (START, STOP, ANNOTATE): the instrument's
  /// reading does not replace it. The latest few: readings come within seconds.
  std::vector<MeasurementId> typed_alpha_s_;
  bool readings_full_logged_ = false;
};

}  // namespace gyrod::daemon
