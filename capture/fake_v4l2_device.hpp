#pragma once
// A fake V4L2 capture device behind the same syscall seam as the kernel (DeviceIo),
// with the kernel's semantics so the capture code cannot tell it from a webcam:
// QUERYCAP; ENUM_FMT, G/S/TRY_FMT, ENUM_FRAMESIZES/FRAMEINTERVALS, G/S_PARM; the vb2
// buffer queue (REQBUFS, QUERYBUF, mmap, QBUF, DQBUF, STREAMON/OFF) with its owner and
// state rules and errno values (EINVAL, EBUSY, EAGAIN, EPIPE after the last buffer,
// ENODEV after an unplug, EIO after a queue error); poll with vb2's readiness rules;
// controls (FakeControls); MONOTONIC timestamps whose TSTAMP_SRC says what they mark
// (timestamp_source.hpp), and sequence numbers.
//
// Frames come from a FrameSource on the device's own driver thread (as a camera runs
// beside the application), paced by their timestamps or as fast as buffers come back,
// and can be converted from GREY to YUYV or MJPEG. Faults (fault_plan.hpp) are
// injected at given source frames. A device's fds are real eventfds, so poll() can mix
// them with ordinary fds. When the source ends, the next buffer carries
// V4L2_BUF_FLAG_LAST with no payload and DQBUF then fails with EPIPE.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "capture/device_io.hpp"
#include "capture/fake_controls.hpp"
#include "capture/fault_plan.hpp"
#include "capture/frame_source.hpp"
#include "capture/log.hpp"
#include "capture/mjpeg_encoder.hpp"
#include "capture/pacing.hpp"
#include "capture/timestamp_source.hpp"
#include "capture/unique_fd.hpp"

namespace gyrod::capture {

enum class FakeTimestamps {
  source,  ///< the source's own times (a replay keeps its recording's timestamps)
  clock,   ///< CLOCK_MONOTONIC when the buffer is filled, like a live camera (flagged TSTAMP_SRC_EOF)
};

struct FakeDeviceConfig {
  std::string path = "/dev/video0";
  std::vector<std::string> aliases{"/dev/v4l/by-id/usb-gyrod_Fake_Camera_0001-video-index0"};
  std::string driver = "gyrod-fake";
  std::string card = "gyrod fake camera";
  std::string bus_info = "usb-0000:00:14.0-1";
  /// Formats offered, converted from the source's GREY frames; empty: the source's own only.
  std::vector<PixelFormat> formats;
  Pacing pacing;
  std::uint32_t sequence_base = 0;   ///< added to the source's frame numbers (drivers need not start at 0)
  bool monotonic_timestamps = true;  ///< false: buffers say TIMESTAMP_UNKNOWN
  FakeTimestamps timestamps = FakeTimestamps::source;
  int mjpeg_quality = 90;
  bool mjpeg_huffman_tables = false;  ///< UVC cameras send MJPEG without DHT segments
  FaultPlan faults;
  std::vector<FakeControl> controls = uvc_webcam_controls();
  std::uint32_t min_buffers = 2;   ///< REQBUFS raises a smaller count to this (a driver may grant more than asked)
  std::uint32_t max_buffers = 32;  ///< ... and caps a larger one (VIDEO_MAX_FRAME is 64)
  std::uint32_t field = V4L2_FIELD_NONE;  ///< the field order G/S/TRY_FMT and buffers report (interlaced cameras)
};

/// One frame delivered under timestamps pacing: when the schedule said, and how late the
/// driver thread actually filled it. Lets tests check the schedule exactly and the
/// wall clock only from below (a loaded machine makes frames late, never early).
struct PacedDelivery {
  std::int64_t source_index = 0;
  double due_s = 0.0;   ///< after the first frame, by the timestamps and the speed factor (stalls included)
  double late_s = 0.0;  ///< filled this long after it was due (>= 0)
};

struct FakeDeviceStats {
  std::int64_t frames_read = 0;       ///< taken from the source
  std::int64_t frames_delivered = 0;  ///< put into buffers (error-flagged ones included)
  std::int64_t frames_dropped = 0;    ///< due with no buffer queued, or dropped by a gap fault
  std::int64_t faults_applied = 0;
  std::int64_t polls_failed = 0;  ///< by fail_polls()
  int opens = 0;
  int stream_ons = 0;
  bool connected = true;
  bool source_ended = false;
};

class FakeV4l2Device final : public DeviceIo {
 public:
  FakeV4l2Device(std::unique_ptr<FrameSource> source, FakeDeviceConfig config, LogSink log = {});
  ~FakeV4l2Device() override;

  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* argument) override;
  void* mmap(void* address, std::size_t length, int protection, int flags, int fd, off_t offset) override;
  int munmap(void* address, std::size_t length) override;
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override;
  [[nodiscard]] std::string describe() const override;

  // Test control; thread-safe.
  void unplug();  ///< pull the cable: ENODEV, POLLERR|POLLHUP, the node disappears
  void replug();  ///< the node comes back with default format and controls
  /// poll() fails with `error` (not EINTR: EINVAL, ENOMEM) for the next `seconds`.
  void fail_polls(double seconds, int error);
  [[nodiscard]] FakeDeviceStats stats() const;
  [[nodiscard]] std::optional<std::int32_t> control_value(std::uint32_t id) const;
  [[nodiscard]] const FakeDeviceConfig& config() const { return config_; }
  [[nodiscard]] FrameFormat source_format() const { return native_; }
  /// Timestamps pacing: the first kPacingLogSize deliveries (a test's view of the schedule).
  [[nodiscard]] std::vector<PacedDelivery> pacing_log() const;
  static constexpr std::size_t kPacingLogSize = 4096;

 private:
  using Clock = std::chrono::steady_clock;
  using Memory = std::shared_ptr<std::vector<std::uint8_t>>;

  struct Buffer {
    enum class State { dequeued, queued, done };
    Memory memory;
    std::uint32_t offset = 0;
    State state = State::dequeued;
    v4l2_buffer info{};
  };
  struct OpenFile {
    UniqueFd event;  // the fd number handed out; readable when the device's state changed
    bool nonblocking = false;
    std::uint64_t instance = 0;
  };
  struct Mapping {
    Memory memory;
    std::size_t length = 0;
    int count = 0;
  };

  // ioctl handlers; return 0 or an errno value. Called with mutex_ held.
  int do_ioctl(int fd, OpenFile& file, unsigned long request, void* argument, std::unique_lock<std::mutex>& lock);
  int querycap(v4l2_capability& cap) const;
  int enum_fmt(v4l2_fmtdesc& desc) const;
  int g_fmt(v4l2_format& fmt) const;
  int try_fmt(v4l2_format& fmt) const;
  int s_fmt(v4l2_format& fmt);
  int enum_framesizes(v4l2_frmsizeenum& size) const;
  int enum_frameintervals(v4l2_frmivalenum& interval) const;
  int g_parm(v4l2_streamparm& parm) const;
  int s_parm(v4l2_streamparm& parm);
  int reqbufs(int fd, v4l2_requestbuffers& req);
  int querybuf(v4l2_buffer& buf) const;
  int qbuf(int fd, v4l2_buffer& buf);
  int dqbuf(int fd, OpenFile& file, v4l2_buffer& buf, std::unique_lock<std::mutex>& lock);
  int streamon(int fd, const std::uint32_t& type);
  int streamoff(int fd, const std::uint32_t& type);

  [[nodiscard]] bool alive(const OpenFile& file) const;
  [[nodiscard]] short readiness(int fd, const OpenFile& file) const;
  [[nodiscard]] bool offers(std::uint32_t fourcc) const;
  [[nodiscard]] FrameFormat default_format() const;
  void fill_info(std::uint32_t index, v4l2_buffer& buf) const;
  void release_queue();  // like vb2_queue_release: stop, forget the buffers (mappings keep their memory)
  void notify();
  void do_unplug(std::optional<Clock::time_point> replug_at);
  void do_replug();

  void driver_loop();
  bool apply_pre_faults(std::int64_t index);
  [[nodiscard]] const Fault* fault(FaultKind kind, std::int64_t index) const;
  std::span<const std::uint8_t> convert(const SourceFrame& frame, const FrameFormat& format, std::int64_t index,
                                        bool& error_flag);
  void fill(const SourceFrame& frame, std::span<const std::uint8_t> payload, bool error_flag);

  FakeDeviceConfig config_;
  LogSink log_;
  std::unique_ptr<FrameSource> source_;  // driver thread only
  std::string source_description_;
  FrameFormat native_;
  std::vector<PixelFormat> offered_;
  double fps_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  FakeControls controls_;
  bool connected_ = true;
  std::uint64_t instance_ = 1;
  std::optional<Clock::time_point> replug_at_;
  FrameFormat format_;
  std::map<int, OpenFile> files_;
  std::vector<Buffer> buffers_;
  int owner_ = -1;
  bool streaming_ = false;
  bool waiting_for_buffers_ = true;
  bool queue_error_ = false;
  bool last_dequeued_ = false;
  bool last_sent_ = false;
  bool stray_pending_ = false;
  std::deque<std::uint32_t> queued_;
  std::deque<std::uint32_t> done_;
  std::map<const void*, Mapping> mappings_;
  std::vector<bool> fault_done_;
  std::optional<Clock::time_point> anchor_;  // wall time of the first frame (timestamps pacing)
  std::int64_t first_timestamp_us_ = 0;
  Clock::duration pause_{};  // stalls push the schedule back
  std::optional<Clock::time_point> stall_until_;
  std::optional<Clock::time_point> poll_failures_until_;
  int poll_failure_errno_ = 0;
  FakeDeviceStats stats_;
  std::vector<PacedDelivery> pacing_log_;  // reserved once: no allocation while streaming
  bool stopping_ = false;

  // Driver thread scratch (outside the lock).
  MjpegEncoder encoder_;
  std::vector<std::uint8_t> converted_;
  std::vector<std::uint8_t> faulty_;

  std::thread driver_;  // last: started after everything above exists
};

}  // namespace gyrod::capture
