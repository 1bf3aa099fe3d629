#include "daemon/frame_recorder.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <poll.h>
#include <sys/eventfd.h>
#include <sys/stat.h>
#include <sys/statvfs.h>

#include "capture/recording_format.hpp"
#include "capture/recording_writer.hpp"
#include "capture/thread_name.hpp"
#include "core/error.hpp"
#include "daemon/log.hpp"
#include "daemon/snapshot_writer.hpp"
#include "daemon/state_directory.hpp"
#include "daemon/utc_time.hpp"

namespace gyrod::daemon {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kRecordingFrame = 1;
constexpr std::uint32_t kSnapshotFrame = 2;
constexpr std::size_t kMaxFileName = 200;
constexpr const char* kRecordingExtension = ".gyrodrec";
constexpr const char* kSnapshotExtension = ".pgm";

// A plain file name in one of gyrod's own directories: no path, nothing hidden.
bool plain_file_name(const std::string& file, const char* extension, std::string& name, std::string& why) {
  if (file.empty() || file.size() > kMaxFileName || file.find('/') != std::string::npos || file.front() == '.' ||
      std::any_of(file.begin(), file.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
    why = "\"file\" must be a plain file name (no '/', not starting with '.', at most " + std::to_string(kMaxFileName) +
          " bytes), e.g. \"mount-check" + extension + "\": gyrod writes it into its state directory";
    return false;
  }
  name = file;
  const std::string_view ext(extension);
  if (name.size() < ext.size() || name.compare(name.size() - ext.size(), ext.size(), ext) != 0) name += extension;
  return true;
}

std::optional<std::uint64_t> free_bytes_of(const std::string& path) {
  struct statvfs fs {};
  if (::statvfs(path.c_str(), &fs) != 0) return std::nullopt;
  return static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
}

std::string describe(const SystemError& e) {
  return std::string(e.what()) + ": " + std::strerror(e.error_number());
}

// STATE/<sub>/<name>, or for a default name the first of <base>, <base>-2, ... not taken.
std::string choose_path(const std::string& directory, const std::string& name, bool default_name,
                        const char* extension) {
  const std::string first = directory + "/" + name;
  if (!default_name) return first;
  const std::string base = first.substr(0, first.size() - std::strlen(extension));
  std::string path = first;
  for (int n = 2; std::filesystem::exists(path) && n < 1000; ++n) path = base + "-" + std::to_string(n) + extension;
  return path;
}

}  // namespace

const char* to_string(RecordingEnd end) {
  switch (end) {
    case RecordingEnd::stopped:
      return "stopped";
    case RecordingEnd::limit:
      return "limit";
    case RecordingEnd::end_of_stream:
      return "end-of-stream";
    case RecordingEnd::shutdown:
      return "shutdown";
    case RecordingEnd::source_lost:
      return "source-lost";
    case RecordingEnd::error:
      break;
  }
  return "error";
}

// ---------------------------------------------------------------------------------
// The recorder's thread.

class FrameRecorder::Writer {
 public:
  explicit Writer(FrameRecorder& owner) : owner_(owner) {}
  void run();

 private:
  void handle(const Control& c);
  void start(const Control& c);
  void stop(std::uint64_t job);
  void fail(const std::string& message);
  void drain();
  void write_frame(const FrameRing::Entry& e);
  void write_snapshot(const FrameRing::Entry& e);
  void maintain(Clock::time_point now);
  void look_at_free_space();
  std::string directory(const char* sub);
  void report(Outcome o) { owner_.outcomes_.push(std::move(o)); }

  FrameRecorder& owner_;
  std::uint64_t job_ = 0;  ///< the recording the producer may write frames of; 0: none
  std::unique_ptr<capture::recording::Writer> file_;
  bool failed_ = false;
  std::string path_;
  std::int64_t frames_ = 0;
  std::uint64_t bytes_ = 0;
  std::optional<std::int64_t> first_us_;
  std::int64_t last_us_ = 0;
  bool unsynced_ = false;
  Clock::time_point last_sync_{};
  Clock::time_point last_space_check_{};
  /// Bytes that may still be written before the disk has only min_free_bytes left, as of
  /// the last look (statvfs), less what was written since: checked before every frame,
  /// so a fast recording stops at the threshold, not a second of frames below it.
  std::uint64_t space_budget_ = 0;
  struct ExpectedSnapshot {
    std::uint64_t job = 0;
    std::string file;
    bool default_name = false;
  };
  std::vector<ExpectedSnapshot> snapshots_;
  SnapshotWriter snapshot_writer_;
  bool ring_dirty_ = false;
};

std::string FrameRecorder::Writer::directory(const char* sub) {
  // Checked every time (a symlink, or a directory someone else could write, is refused):
  // the files are then created in it with O_EXCL, which follows no link either.
  (void)open_state_subdirectory(owner_.settings_.state_directory, sub);
  return owner_.settings_.state_directory + "/" + sub;
}

void FrameRecorder::Writer::run() {
  Control control;
  for (;;) {
    while (owner_.controls_.try_pop(control)) handle(control);
    drain();
    maintain(Clock::now());
    if (owner_.stopping_.load() && owner_.controls_.size_approx() == 0) break;
    if (job_ == 0 && snapshots_.empty() && ring_dirty_ && owner_.ring_.empty()) {
      owner_.ring_.discard();  // an idle recorder holds no resident memory
      ring_dirty_ = false;
    }
    pollfd fds[2] = {{owner_.controls_.wake_fd(), POLLIN, 0}, {owner_.frames_wake_.get(), POLLIN, 0}};
    if (::poll(fds, 2, job_ != 0 ? 200 : 1000) > 0) {
      if ((fds[0].revents & POLLIN) != 0) owner_.controls_.drain_wakeups();
      if ((fds[1].revents & POLLIN) != 0) {
        std::uint64_t count = 0;
        [[maybe_unused]] const ssize_t n = ::read(owner_.frames_wake_.get(), &count, sizeof count);
      }
    }
  }
  // gyrod stops: the producer is gone; complete what it handed over.
  drain();
  if (job_ != 0) stop(job_);
}

void FrameRecorder::Writer::handle(const Control& c) {
  switch (c.kind) {
    case Control::Kind::start_recording:
      start(c);
      break;
    case Control::Kind::stop_recording:
      drain();  // every frame the producer pushed before it stopped
      stop(c.job);
      break;
    case Control::Kind::snapshot:
      snapshots_.push_back({c.job, c.file, c.default_name});
      ring_dirty_ = true;
      report(outcome(Outcome::Kind::snapshot_ready, c.job));
      break;
    case Control::Kind::cancel_snapshot:
      std::erase_if(snapshots_, [&](const ExpectedSnapshot& s) { return s.job == c.job; });
      break;
  }
}

void FrameRecorder::Writer::start(const Control& c) {
  Outcome refused = outcome(Outcome::Kind::open_failed, c.job);
  try {
    const std::string path = choose_path(directory("recordings"), c.file, c.default_name, kRecordingExtension);
    nlohmann::json metadata = nlohmann::json::object();
    if (owner_.settings_.header_metadata) {
      try {
        metadata = owner_.settings_.header_metadata();
      } catch (const std::exception& e) {
        log::warning("recording: the header lacks the camera description: %s", e.what());
      }
    }
    // Synced here, not by the writer: also when frames stop coming (camera unplugged).
    file_ = std::make_unique<capture::recording::Writer>(path, std::move(metadata), 0.0);
    path_ = path;
  } catch (const InputError& e) {
    refused.message = e.what();
  } catch (const SystemError& e) {
    refused.message = describe(e);
  }
  if (!file_) {
    log::warning("RECORD refused: %s", refused.message.c_str());
    report(std::move(refused));
    return;
  }
  job_ = c.job;
  failed_ = false;
  frames_ = 0;
  bytes_ = file_->bytes_written();
  look_at_free_space();
  first_us_.reset();
  unsynced_ = false;
  last_sync_ = last_space_check_ = Clock::now();
  // The ring's pages are resident before the first frame comes (~50-100 ms here, on this
  // thread): the processing thread's copies then cost a memcpy, not 75 page faults each
  // (which lost frames behind processing at 20x pacing). The producer pushes nothing
  // into the ring until it hears `opened`, except a snapshot it was told to take.
  if (snapshots_.empty()) (void)owner_.ring_.prefault();
  ring_dirty_ = true;
  log::info("recording to %s", path_.c_str());
  Outcome opened = outcome(Outcome::Kind::opened, c.job);
  opened.path = path_;
  report(std::move(opened));
}

void FrameRecorder::Writer::stop(std::uint64_t job) {
  Outcome closed = outcome(Outcome::Kind::closed, job);
  closed.path = path_;
  closed.frames = frames_;
  closed.bytes = bytes_;
  if (first_us_) closed.duration_s = static_cast<double>(last_us_ - *first_us_) * 1e-6;
  if (job == job_ && file_) {
    try {
      file_->sync();
    } catch (const SystemError& e) {
      closed.message = describe(e);
    }
    file_.reset();
    log::info("recording %s ended: %lld frames, %llu bytes", path_.c_str(), static_cast<long long>(frames_),
              static_cast<unsigned long long>(bytes_));
  }
  if (job == job_) job_ = 0;
  report(std::move(closed));
}

void FrameRecorder::Writer::fail(const std::string& message) {
  log::error("recording %s stopped: %s", path_.c_str(), message.c_str());
  file_.reset();  // what was written stays: a recording reads back up to its last complete frame
  failed_ = true;
  Outcome failed = outcome(Outcome::Kind::failed, job_);
  failed.path = path_;
  failed.message = message;
  report(std::move(failed));
}

void FrameRecorder::Writer::drain() {
  FrameRing::Entry entry;
  while (owner_.ring_.peek(entry)) {
    if (entry.tag.kind == kRecordingFrame) {
      write_frame(entry);
    } else if (entry.tag.kind == kSnapshotFrame) {
      write_snapshot(entry);
    }
    owner_.ring_.pop();
  }
}

void FrameRecorder::Writer::look_at_free_space() {
  last_space_check_ = Clock::now();
  const auto free = owner_.settings_.free_bytes ? owner_.settings_.free_bytes(path_) : free_bytes_of(path_);
  if (!free) {
    space_budget_ = std::numeric_limits<std::uint64_t>::max();  // unknown: the write itself will tell
    return;
  }
  space_budget_ = *free > owner_.settings_.min_free_bytes ? *free - owner_.settings_.min_free_bytes : 0;
}

void FrameRecorder::Writer::write_frame(const FrameRing::Entry& e) {
  if (e.tag.job != job_ || failed_ || !file_) return;  // a failed or finished recording's frames
  const std::uint64_t needed = e.raw.bytes.size() + capture::recording::kFrameHeaderBytes;
  if (needed > space_budget_) {
    look_at_free_space();  // someone may have made room
    if (needed > space_budget_) {
      const auto free = owner_.settings_.free_bytes ? owner_.settings_.free_bytes(path_) : free_bytes_of(path_);
      fail("the disk is nearly full (" + std::to_string(free.value_or(0) >> 20) + " MiB left, " +
           std::to_string(owner_.settings_.min_free_bytes >> 20) +
           " MiB are kept free); the recording stopped to leave room for the journal");
      return;
    }
  }
  space_budget_ -= needed;
  try {
    file_->append(e.raw);
  } catch (const InputError& error) {
    fail(error.what());
    return;
  } catch (const SystemError& error) {
    fail(describe(error));
    return;
  }
  ++frames_;
  bytes_ = file_->bytes_written();
  if (!first_us_) first_us_ = e.raw.timestamp_us;
  last_us_ = e.raw.timestamp_us;
  unsynced_ = true;
}

void FrameRecorder::Writer::write_snapshot(const FrameRing::Entry& e) {
  const auto it =
      std::find_if(snapshots_.begin(), snapshots_.end(), [&](const ExpectedSnapshot& s) { return s.job == e.tag.job; });
  if (it == snapshots_.end()) return;  // cancelled
  Outcome o = outcome(Outcome::Kind::snapshot_failed, it->job);
  try {
    const std::string path = choose_path(directory("snapshots"), it->file, it->default_name, kSnapshotExtension);
    const SnapshotInfo info = snapshot_writer_.write(e.raw, path);
    o.kind = Outcome::Kind::snapshot_written;
    o.path = info.path;
    o.sequence = info.sequence;
    o.width_px = info.width_px;
    o.height_px = info.height_px;
    o.format = info.source_format;
    log::info("snapshot of frame %lld written to %s", static_cast<long long>(info.sequence), info.path.c_str());
  } catch (const InputError& error) {
    o.kind = Outcome::Kind::snapshot_failed;
    o.message = error.what();
  } catch (const SystemError& error) {
    o.kind = Outcome::Kind::snapshot_failed;
    o.message = describe(error);
  }
  snapshots_.erase(it);
  report(std::move(o));
}

void FrameRecorder::Writer::maintain(Clock::time_point now) {
  if (!file_ || failed_) return;
  const auto interval = std::chrono::duration<double>(owner_.settings_.sync_interval_s);
  if (unsynced_ && now - last_sync_ >= interval) {
    try {
      file_->sync();
    } catch (const SystemError& e) {
      fail(describe(e));
      return;
    }
    unsynced_ = false;
    last_sync_ = now;
  }
  // Other writers (the journal, a user) use the disk too: look again every second.
  if (now - last_space_check_ >= std::chrono::seconds(1)) look_at_free_space();
}

// ---------------------------------------------------------------------------------
// The processing thread's side.

FrameRecorder::FrameRecorder(RecorderSettings settings)
    : settings_(std::move(settings)),
      ring_(settings_.ring_bytes),
      controls_(64),
      outcomes_(64),
      frames_wake_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (!frames_wake_) throw SystemError("eventfd for the recorder", errno);
  pending_.reserve(8);
  writer_ = std::make_unique<Writer>(*this);
  thread_ = std::thread([this] {
    capture::name_this_thread("gyrod-recorder", log::write_capture);
    writer_->run();
  });
}

FrameRecorder::~FrameRecorder() {
  stopping_ = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(frames_wake_.get(), &one, sizeof one);
  if (thread_.joinable()) thread_.join();
}

const std::string& FrameRecorder::recording_path() const {
  static const std::string none;
  return recording_ ? recording_->path : none;
}

void FrameRecorder::send(Control control) {
  controls_.push(std::move(control));
}

bool FrameRecorder::start_recording(const std::string& file, const RecordingLimits& limits, ClientId client,
                                    const std::string& tag, std::string& why) {
  if (recording_) {
    why = recording_->path.empty() ? "a recording is starting"
                                   : "a recording to " + recording_->path + " is running; stop it first";
    return false;
  }
  const bool default_name = file.empty();
  std::string name;
  if (default_name) {
    name = utc_compact(std::chrono::system_clock::now()) + "-recording" + kRecordingExtension;
  } else if (!plain_file_name(file, kRecordingExtension, name, why)) {
    return false;
  }
  Recording r;
  r.job = next_job_++;
  r.client = client;
  r.tag = tag;
  r.limits = limits;
  recording_ = std::move(r);
  send(control(Control::Kind::start_recording, recording_->job, name, default_name));
  return true;
}

void FrameRecorder::stop_recording(RecordingEnd end, ClientId client, const std::string& tag) {
  if (!recording_) return;
  if (client != 0) {
    recording_->stop_client = client;
    recording_->stop_tag = tag;
  }
  if (recording_->phase != Recording::Phase::closing) begin_close(end, "");
}

void FrameRecorder::begin_close(RecordingEnd end, const std::string& message) {
  Recording& r = *recording_;
  const bool was_recording = r.phase == Recording::Phase::recording;
  r.phase = Recording::Phase::closing;
  r.end = end;
  r.message = message;
  send(control(Control::Kind::stop_recording, r.job));
  if (was_recording) {
    RecorderEvent e;
    e.kind = RecorderEvent::Kind::recording_stopping;
    e.job = r.job;
    e.client = r.client;
    e.end = end;
    e.message = message;
    pending_.push_back(std::move(e));
  }
}

bool FrameRecorder::take_snapshot(const std::string& file, ClientId client, const std::string& tag, std::string& why) {
  if (snapshot_) {
    why = "a snapshot is being taken; ask again in a moment";
    return false;
  }
  const bool default_name = file.empty();
  std::string name;
  if (default_name) {
    name = utc_compact(std::chrono::system_clock::now()) + "-snapshot" + kSnapshotExtension;
  } else if (!plain_file_name(file, kSnapshotExtension, name, why)) {
    return false;
  }
  Snapshot s;
  s.job = next_job_++;
  s.client = client;
  s.tag = tag;
  s.deadline = Clock::now() + settings_.snapshot_timeout;
  snapshot_ = std::move(s);
  send(control(Control::Kind::snapshot, snapshot_->job, name, default_name));
  return true;
}

void FrameRecorder::on_frame(const capture::RawBuffer& raw) {
  bool pushed = false;
  if (recording_ && recording_->phase == Recording::Phase::recording) {
    Recording& r = *recording_;
    if (!r.first_timestamp_us) r.first_timestamp_us = raw.timestamp_us;
    ++r.seen;
    if (ring_.try_push({kRecordingFrame, r.job}, raw)) {
      pushed = true;
    } else {
      ++r.dropped;
    }
    // The frame that reaches a limit is the recording's last (so `seconds` records at least that long).
    const bool frames_done = r.limits.frames && r.seen >= *r.limits.frames;
    const bool time_done =
        r.limits.seconds && raw.timestamp_us - *r.first_timestamp_us >= std::llround(*r.limits.seconds * 1e6);
    if (frames_done || time_done) begin_close(RecordingEnd::limit, "");
  }
  if (snapshot_ && snapshot_->phase == Snapshot::Phase::wanted &&
      ring_.try_push({kSnapshotFrame, snapshot_->job}, raw)) {
    snapshot_->phase = Snapshot::Phase::in_ring;
    pushed = true;
  }
  if (pushed) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(frames_wake_.get(), &one, sizeof one);
  }
}

void FrameRecorder::translate(Outcome& o) {
  const bool ours = recording_ && recording_->job == o.job;
  RecorderEvent e;
  e.job = o.job;
  switch (o.kind) {
    case Outcome::Kind::opened:
      if (!ours) return;
      recording_->path = o.path;
      if (recording_->phase != Recording::Phase::opening) return;  // stopped before it began
      recording_->phase = Recording::Phase::recording;
      e.kind = RecorderEvent::Kind::recording_started;
      e.client = recording_->client;
      e.tag = recording_->tag;
      e.path = o.path;
      break;
    case Outcome::Kind::open_failed:
      if (!ours) return;
      e.kind = RecorderEvent::Kind::recording_refused;
      e.client = recording_->client;
      e.tag = recording_->tag;
      e.message = o.message;
      recording_.reset();
      break;
    case Outcome::Kind::failed:
      if (!ours) return;
      if (recording_->phase == Recording::Phase::closing) {
        recording_->message = o.message;
      } else {
        begin_close(RecordingEnd::error, o.message);
      }
      return;
    case Outcome::Kind::closed: {
      if (!ours) return;
      const Recording& r = *recording_;
      e.kind = RecorderEvent::Kind::recording_ended;
      e.client = r.client;
      e.tag = r.tag;
      e.stop_client = r.stop_client;
      e.stop_tag = r.stop_tag;
      e.path = o.path.empty() ? r.path : o.path;
      e.end = r.end;
      e.message = r.message.empty() ? o.message : r.message;
      e.frames = o.frames;
      e.dropped = r.dropped;
      e.bytes = o.bytes;
      e.duration_s = o.duration_s;
      recording_.reset();
      break;
    }
    case Outcome::Kind::snapshot_ready:
      if (snapshot_ && snapshot_->job == o.job && snapshot_->phase == Snapshot::Phase::waiting_for_writer) {
        snapshot_->phase = Snapshot::Phase::wanted;
      }
      return;
    case Outcome::Kind::snapshot_written:
    case Outcome::Kind::snapshot_failed:
      if (!snapshot_ || snapshot_->job != o.job) return;
      e.kind = o.kind == Outcome::Kind::snapshot_written ? RecorderEvent::Kind::snapshot_written
                                                         : RecorderEvent::Kind::snapshot_failed;
      e.client = snapshot_->client;
      e.tag = snapshot_->tag;
      e.path = o.path;
      e.message = o.message;
      e.sequence = o.sequence;
      e.width_px = o.width_px;
      e.height_px = o.height_px;
      e.format = o.format;
      snapshot_.reset();
      break;
  }
  pending_.push_back(std::move(e));
}

bool FrameRecorder::next_event(RecorderEvent& out) {
  if (pending_.empty()) {
    Outcome o;
    while (pending_.empty() && outcomes_.try_pop(o)) translate(o);
  }
  if (pending_.empty() && snapshot_ && snapshot_->phase != Snapshot::Phase::in_ring &&
      Clock::now() > snapshot_->deadline) {
    send(control(Control::Kind::cancel_snapshot, snapshot_->job));
    RecorderEvent e;
    e.kind = RecorderEvent::Kind::snapshot_failed;
    e.job = snapshot_->job;
    e.client = snapshot_->client;
    e.tag = snapshot_->tag;
    e.message = "no frame came within " + std::to_string(settings_.snapshot_timeout.count() / 1000) +
                " s; is the camera streaming? (gyroctl status)";
    snapshot_.reset();
    pending_.push_back(std::move(e));
  }
  if (pending_.empty()) return false;
  out = std::move(pending_.front());
  pending_.erase(pending_.begin());
  return true;
}

void FrameRecorder::finish(RecordingEnd end, std::chrono::milliseconds timeout,
                           const std::function<void(const RecorderEvent&)>& on_event) {
  stop_recording(end);
  const auto deadline = Clock::now() + timeout;
  RecorderEvent e;
  for (;;) {
    while (next_event(e)) on_event(e);
    if (!recording_ || Clock::now() > deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace gyrod::daemon
