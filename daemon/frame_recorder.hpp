#pragma once
// gyrod's recorder: native recordings (docs/recording-format.md) of the frames the
// pipeline processes, for a later `gyrod --replay FILE`, and one-frame PGM snapshots
// (for `gyroctl calibrate-scale --live`). gyrod writes them itself, into its state
// directory (STATE/recordings, STATE/snapshots): it owns the camera and runs sandboxed
// (ProtectSystem=strict). Requests RECORD and SNAPSHOT, docs/protocol.md.
//
// Threads. The processing thread is the producer: as the pipeline's FrameTap it copies
// each frame into a preallocated FrameRing (no allocation, no lock, never a wait); when
// the disk is slower than the camera the ring fills and frames are refused and counted
// (`dropped`), the pipeline does not notice. The ring's pages are given back while the
// recorder is idle and made resident again (FrameRing::prefault) on the recorder's
// thread before a recording is reported started: a cold page costs the copying
// processing thread a fault, ~75 per GREY frame, enough to make it drop frames. That
// costs each recording ~0.1-0.2 s of start-up and its full ring_bytes from the start.
// The recorder's own thread creates the files, writes straight from the ring, syncs at most every second, stops a
// recording before the disk is full, decodes and writes snapshots, and reports back through a lock-free queue that the
// processing thread polls (next_event()) once per step.
//
// Every recording ends with the producer's stop (a limit, a request, the end of a
// measurement it started, a writer failure), so the writer never frees the ring's
// pages while the producer may still write into them.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/events.hpp"
#include "daemon/frame_ring.hpp"
#include "daemon/frame_tap.hpp"
#include "daemon/handoff.hpp"

namespace gyrod::daemon {

/// How a recording ended (RECORDING `end`).
enum class RecordingEnd { stopped, limit, end_of_stream, shutdown, source_lost, error };
[[nodiscard]] const char* to_string(RecordingEnd end);

struct RecorderSettings {
  std::string state_directory;  ///< journal.directory
  /// Called on the recorder's thread for each new recording: the file header's metadata
  /// (camera, format, controls, configuration). May be empty.
  std::function<nlohmann::json()> header_metadata;
  std::size_t ring_bytes = std::size_t{32} << 20;
  double sync_interval_s = 1.0;
  std::uint64_t min_free_bytes = std::uint64_t{64} << 20;  ///< a recording stops before the disk is this full
  std::chrono::milliseconds snapshot_timeout{5000};        ///< no frame this long: the snapshot fails
  /// Bytes free for gyrod on the filesystem of `path` (statvfs's f_bavail); empty if
  /// unknown. Tests replace it (a disk that fills up).
  std::function<std::optional<std::uint64_t>(const std::string& path)> free_bytes;
};

/// When a recording stops by itself: the first of these reached (none: when asked to).
struct RecordingLimits {
  std::optional<double> seconds;       ///< stop with the first frame this long after the first (camera time)
  std::optional<std::int64_t> frames;  ///< stop after this many frames
};

/// What the processing loop hears back from the recorder.
struct RecorderEvent {
  enum class Kind {
    recording_started,   ///< the file is open: from the next frame on, frames are recorded
    recording_refused,   ///< the file could not be created (`message`)
    recording_stopping,  ///< from the next frame on nothing is recorded (`end`); the file is being closed
    recording_ended,     ///< the file is complete: `frames`, `dropped`, `bytes`, `duration_s`, `end`, `message`
    snapshot_written,    ///< `path`, `sequence`, `width_px`, `height_px`, `format`
    snapshot_failed,     ///< `message`
  };
  Kind kind = Kind::recording_started;
  std::uint64_t job = 0;
  ClientId client = 0;  ///< who asked for the recording or snapshot
  std::string tag;
  ClientId stop_client = 0;  ///< who stopped the recording, if a client did
  std::string stop_tag;
  std::string path;
  RecordingEnd end = RecordingEnd::stopped;
  std::string message;
  std::int64_t frames = 0;   ///< frames in the file
  std::int64_t dropped = 0;  ///< frames refused because the disk fell behind
  std::uint64_t bytes = 0;
  std::optional<double> duration_s;  ///< from the first to the last frame in the file
  std::int64_t sequence = 0;         ///< snapshot: the frame's seq
  int width_px = 0;
  int height_px = 0;
  std::string format;  ///< snapshot: the captured pixel format
};

class FrameRecorder final : public FrameTap {
 public:
  /// Maps the ring (no resident memory until used) and starts the recorder's thread.
  explicit FrameRecorder(RecorderSettings settings);
  /// Completes a running recording (drains the ring, closes the file) and joins.
  ~FrameRecorder() override;
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;

  // Processing thread only, from here on.

  /// Starts a recording into STATE/recordings/`file` (a plain file name; ".gyrodrec"
  /// is appended if missing; empty: a name from the UTC time). False with `why` if a
  /// recording runs or the name is not a plain file name. Then recording_started or
  /// recording_refused follow.
  bool start_recording(const std::string& file, const RecordingLimits& limits, ClientId client, const std::string& tag,
                       std::string& why);
  /// Stops the running recording before the next frame (recording_stopping now,
  /// recording_ended when the file is complete). No-op without a recording.
  void stop_recording(RecordingEnd end, ClientId client = 0, const std::string& tag = {});
  /// A recording is starting, running or being closed.
  [[nodiscard]] bool recording() const { return recording_.has_value(); }
  [[nodiscard]] const std::string& recording_path() const;
  [[nodiscard]] std::uint64_t recording_job() const { return recording_ ? recording_->job : 0; }

  /// Writes the next frame to STATE/snapshots/`file` (".pgm" appended if missing;
  /// empty: a name from the UTC time). False with `why` if a snapshot is being taken
  /// or the name is not a plain file name. Then snapshot_written or snapshot_failed.
  bool take_snapshot(const std::string& file, ClientId client, const std::string& tag, std::string& why);

  /// The next thing that happened, if any. Call once per processing step.
  bool next_event(RecorderEvent& out);

  /// At the end of the processing loop: stops a running recording and waits at most
  /// `timeout` for its file to be complete; the events go to `on_event`.
  void finish(RecordingEnd end, std::chrono::milliseconds timeout,
              const std::function<void(const RecorderEvent&)>& on_event);

  void on_frame(const capture::RawBuffer& raw) override;

 private:
  struct Control {
    enum class Kind { start_recording, stop_recording, snapshot, cancel_snapshot };
    Kind kind = Kind::start_recording;
    std::uint64_t job = 0;
    std::string file;
    bool default_name = false;
  };
  struct Outcome {
    enum class Kind { opened, open_failed, failed, closed, snapshot_ready, snapshot_written, snapshot_failed };
    Kind kind = Kind::opened;
    std::uint64_t job = 0;
    std::string path;
    std::string message;
    std::int64_t frames = 0;
    std::uint64_t bytes = 0;
    std::optional<double> duration_s;
    std::int64_t sequence = 0;
    int width_px = 0;
    int height_px = 0;
    std::string format;
  };
  struct Recording {
    enum class Phase { opening, recording, closing };
    std::uint64_t job = 0;
    Phase phase = Phase::opening;
    ClientId client = 0;
    std::string tag;
    RecordingLimits limits;
    std::string path;
    std::optional<std::int64_t> first_timestamp_us;
    std::int64_t seen = 0;
    std::int64_t dropped = 0;
    RecordingEnd end = RecordingEnd::stopped;
    std::string message;
    ClientId stop_client = 0;
    std::string stop_tag;
  };
  struct Snapshot {
    enum class Phase { waiting_for_writer, wanted, in_ring };
    std::uint64_t job = 0;
    Phase phase = Phase::waiting_for_writer;
    ClientId client = 0;
    std::string tag;
    std::chrono::steady_clock::time_point deadline;
  };
  class Writer;  // the recorder thread's state

  static Control control(Control::Kind kind, std::uint64_t job, std::string file = {}, bool default_name = false) {
    Control c;
    c.kind = kind;
    c.job = job;
    c.file = std::move(file);
    c.default_name = default_name;
    return c;
  }
  static Outcome outcome(Outcome::Kind kind, std::uint64_t job) {
    Outcome o;
    o.kind = kind;
    o.job = job;
    return o;
  }

  void begin_close(RecordingEnd end, const std::string& message);
  void send(Control control);
  void translate(Outcome& o);

  RecorderSettings settings_;
  FrameRing ring_;
  Handoff<Control> controls_;      ///< processing thread -> recorder thread
  Handoff<Outcome> outcomes_;      ///< recorder thread -> processing thread (polled)
  capture::UniqueFd frames_wake_;  ///< eventfd: a frame was pushed into the ring
  std::atomic<bool> stopping_{false};

  // Processing thread only.
  std::uint64_t next_job_ = 1;
  std::optional<Recording> recording_;
  std::optional<Snapshot> snapshot_;
  std::vector<RecorderEvent> pending_;  ///< events made on this thread, delivered first

  std::unique_ptr<Writer> writer_;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace gyrod::daemon
