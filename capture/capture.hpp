#pragma once
// The capture thread and its frame queue. The thread opens the device through the
// syscall seam, negotiates the format, locks the controls, streams with mmap buffers,
// checks every buffer (error flag, stray index, size, SOI/EOI), rebases sequence
// numbers and hands buffer handles to the processing thread through a lock-free SPSC
// queue; pixels are never copied. It survives unplugs (ENODEV, EIO, POLLERR/POLLHUP)
// and stalls: it reports the state, reopens the same path with backoff, re-applies
// format and controls and resumes.
//
// The processing thread calls pop(): it blocks with a timeout (never spins), decodes
// the buffer to 8-bit grey (GREY as a view, YUYV luma, MJPEG luma) into buffers
// allocated once, rejects and counts corrupt frames, and returns a Frame whose release
// hands the buffer back to the driver.
//
// When processing falls behind, the policy is explicit: drop_newest re-queues the newest
// frame at once (counted in queue_drops; the consumer sees a sequence gap, timestamps
// stay honest) so the driver always keeps `reserve_buffers`; block lets buffers run out
// (the right thing for a replay with `max` pacing, where the fake device then waits).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <pthread.h>

#include "capture/buffer_lease.hpp"
#include "capture/camera_config.hpp"
#include "capture/capture_state.hpp"
#include "capture/device_io.hpp"
#include "capture/frame.hpp"
#include "capture/frame_queue.hpp"
#include "capture/grey_decoder.hpp"
#include "capture/log.hpp"
#include "capture/mapped_buffers.hpp"
#include "capture/raw_buffer.hpp"
#include "capture/sequence_tracker.hpp"
#include "capture/timestamp_guard.hpp"
#include "capture/unique_fd.hpp"
#include "capture/v4l2_camera.hpp"

namespace gyrod::capture {

enum class OverflowPolicy { drop_newest, block };

struct CaptureTuning {
  double stall_timeout_s = 1.0;       ///< no frame this long while streaming: `stalled`
  double stall_reopen_s = 5.0;        ///< no frame this long: close and reopen the device
  double reopen_initial_s = 0.1;      ///< first retry after a loss, doubling ...
  double reopen_max_s = 1.0;          ///< ... up to this: resumes within ~1 s of the device reappearing
  std::uint32_t reserve_buffers = 2;  ///< drop_newest: buffers always left with the driver
};

struct CaptureSettings {
  std::string source;       ///< as configured, for reports
  std::string device_path;  ///< what is opened (and reopened) through the seam
  CameraConfig camera;
  CaptureTuning tuning;
  OverflowPolicy overflow = OverflowPolicy::drop_newest;
  /// Replays: the first frame keeps the device's (the recording's) sequence number
  /// instead of 0; frames_lost() still counts from the first frame.
  bool keep_sequence_numbers = false;
  LogSink log;
  StateCallback on_state;
};

/// What was opened and granted; valid once the first session started.
struct CaptureInfo {
  std::string source;
  std::string backend;
  CameraIdentity camera;
  GrantedFormat granted;
  ControlReport controls;
  std::uint32_t buffers = 0;
  bool driver_timestamps = true;  ///< false: the driver's timestamps are not MONOTONIC; dequeue time used
  TimestampSource timestamp_source = TimestampSource::unknown;  ///< what the latest frame's timestamp marks
  bool valid = false;
};

/// Camera, format and controls as JSON: the header of a native recording, or status.
[[nodiscard]] nlohmann::json to_json(const CaptureInfo& info);

enum class PopResult { frame, timeout, ended };

class Capture {
 public:
  /// Starts the capture thread. `io` is the kernel or a fake device; it is owned.
  Capture(std::unique_ptr<DeviceIo> io, CaptureSettings settings);
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;
  /// stop(). Frames still held stay readable (they share the buffers' lease); their
  /// buffers are unmapped when the last of them is released.
  ~Capture();

  /// Stops the thread and closes the device; idempotent.
  void stop();

  /// Any thread. Processing has finished (shutdown): the frames that still come until
  /// stop() are given back to the driver at once, neither delivered nor counted as drops,
  /// so that a clean stop reports no loss it did not have.
  void stop_delivering() { delivering_stopped_.store(true); }

  /// Processing thread only. Releases `frame` (if valid), then waits up to `timeout`
  /// for the next good frame. `ended` once a replay has delivered its last frame.
  PopResult pop(Frame& frame, std::chrono::milliseconds timeout);

  /// Processing thread only: the rows the frames popped from now on need (empty, the
  /// default: all). MJPEG frames are then decoded in these rows only, the others set
  /// to kOutsideBandDn (GreyDecoder); Frame::decoded_rows() says which. GREY and YUYV
  /// frames stay whole.
  void set_decode_rows(const codec::RowBands& rows) { decode_rows_ = rows; }

  // Any thread.
  [[nodiscard]] CaptureState state() const { return state_.load(); }
  [[nodiscard]] CaptureCounters counters() const;
  [[nodiscard]] CaptureInfo info() const;
  /// Tickets waiting for pop(): frames, at most one wake-up, the end (approximate).
  [[nodiscard]] std::size_t queued() const { return tickets_.size_approx(); }
  /// Iterations of the capture thread's loop so far. It goes round at least once a
  /// second (a frame, a poll timeout, a reopen attempt), so a count that stops moving
  /// means a wedged thread: the daemon's watchdog reads it.
  [[nodiscard]] std::uint64_t loop_count() const { return loops_.load(std::memory_order_relaxed); }
  /// CPU time the capture thread has used (CLOCK_THREAD_CPUTIME_ID of that thread).
  [[nodiscard]] double thread_cpu_s() const;
  /// The backend, e.g. to reach a FakeV4l2Device in tests.
  [[nodiscard]] DeviceIo& device() { return lease_->io(); }

 private:
  using Clock = std::chrono::steady_clock;

  struct Ticket {
    enum class Kind : std::uint8_t { frame, wake, end };
    Kind kind = Kind::frame;
    std::uint64_t generation = 0;
    std::uint32_t index = 0;
    std::int64_t first_sequence = 0;  // the capture's first frame number: frames_lost() counts from it
    RawBuffer raw;
  };

  // Capture thread.
  void run();
  void open_session(bool reopen);
  void lose_session(const std::string& reason);
  void dequeue_all(short revents);
  void handle_buffer(const v4l2_buffer& buffer);
  void requeue(std::uint32_t index);
  void drain_returns();
  void end_of_stream();
  void set_state(CaptureState state, const std::string& reason);
  void log_summary(bool force);

  // The device, the mappings, the return path and the decode slots: shared with every
  // Frame handed out, so frames may outlive the Capture. First: destroyed last.
  std::shared_ptr<BufferLease> lease_;
  DeviceIo& io_;
  CaptureSettings settings_;
  FrameQueue<Ticket> tickets_;
  // At most one wake ticket waits in the queue, so it always has room for every buffer
  // plus the wake and the end: set by the capture thread on push, cleared by pop().
  std::atomic<bool> wake_queued_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> delivering_stopped_{false};
  std::atomic<CaptureState> state_{CaptureState::opening};
  std::atomic<std::uint64_t> loops_{0};

  // Counters: each written by one thread.
  std::atomic<std::int64_t> delivered_{0};
  std::atomic<std::int64_t> gaps_{0};
  std::atomic<std::int64_t> errors_{0};
  std::atomic<std::int64_t> corrupt_capture_{0};
  std::atomic<std::int64_t> corrupt_decode_{0};
  std::atomic<std::int64_t> queue_drops_{0};
  std::atomic<std::int64_t> timestamp_jumps_{0};
  std::atomic<std::int64_t> stray_{0};
  std::atomic<std::int64_t> stalls_{0};
  std::atomic<std::int64_t> losses_{0};
  std::atomic<std::int64_t> reopens_{0};

  mutable std::mutex info_mutex_;
  CaptureInfo info_;

  // Capture thread only.
  std::unique_ptr<V4l2Camera> camera_;
  std::vector<bool> in_driver_;
  int in_driver_count_ = 0;
  FrameFormat format_;
  std::uint64_t generation_ = 0;
  SequenceTracker tracker_;
  TimestampGuard timestamps_;
  int timestamp_jumps_logged_ = 0;
  bool last_clock_driver_ = true;
  TimestampSource last_timestamp_source_ = TimestampSource::unknown;
  bool timestamp_fallback_logged_ = false;
  bool ended_ = false;
  Clock::time_point last_frame_at_{};
  Clock::time_point last_ticket_at_{};
  Clock::time_point last_summary_at_{};
  std::int64_t summarised_corrupt_ = 0;
  std::int64_t summarised_errors_ = 0;
  std::int64_t summarised_drops_ = 0;
  std::int64_t summarised_gaps_ = 0;
  int stray_logged_ = 0;
  int anomalies_logged_ = 0;

  // Processing thread only.
  GreyDecoder decoder_;
  codec::RowBands decode_rows_;
  bool consumer_ended_ = false;

  std::thread thread_;  // last: started once everything above exists
};

}  // namespace gyrod::capture
