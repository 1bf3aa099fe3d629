#include "daemon/journal.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "capture/thread_name.hpp"
#include "core/error.hpp"
#include "daemon/journal_format.hpp"
#include "daemon/log.hpp"
#include "daemon/protocol.hpp"
#include "daemon/record_serializer.hpp"
#include "daemon/state_directory.hpp"
#include "daemon/write_all.hpp"

namespace gyrod::daemon {

namespace {

void write_metadata_line(JsonWriter& w, const MeasurementId& id, const MeasurementMetadata& metadata) {
  w.begin_object();
  w.field("class", "META");
  w.field("id", id.view());
  write_metadata_members(w, metadata, true);
  w.end_object();
  w.end_line();
}

}  // namespace

Journal::Journal(const std::string& state_directory, std::chrono::duration<double> fsync_interval, DaemonStats& stats,
                 std::size_t queue_capacity)
    : directory_(state_directory + "/" + std::string(journal::kSubdirectory)),
      fsync_interval_(fsync_interval),
      stats_(stats),
      events_(queue_capacity),
      pending_(1 << 16),
      last_sync_(std::chrono::steady_clock::now()) {
  make_directory(state_directory, "state directory");
  make_directory(directory_, "journal directory");
  thread_ = std::thread([this] {
    capture::name_this_thread("gyrod-journal", log::write_capture);
    run();
  });
}

Journal::~Journal() {
  stopping_ = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(events_.wake_fd(), &one, sizeof one);
  if (thread_.joinable()) thread_.join();
}

std::string Journal::path_of(const MeasurementId& id) const {
  return directory_ + "/" + std::string(id.view()) + std::string(journal::kExtension);
}

void Journal::open(const MeasurementInfo& info) {
  events_.push(JournalOpen{info});
}
void Journal::meta(const MeasurementId& id, const MeasurementMetadata& metadata) {
  events_.push(JournalMeta{id, metadata});
}
void Journal::close(const SummaryRecord& summary) {
  events_.push(JournalClose{summary});
}
void Journal::sample(const FrameRecord& frame) {
  if (!events_.try_push(JournalSampleEvent{frame})) stats_.journal_dropped.fetch_add(1, std::memory_order_relaxed);
}

void Journal::fail(const std::string& what, int error_number) {
  if (!stats_.journal_failed.exchange(true)) {
    log::error("journal: %s: %s; measurements are no longer safe against a crash", what.c_str(),
               std::strerror(error_number));
  }
}

void Journal::run() {
  JournalEvent event;
  for (;;) {
    while (events_.try_pop(event)) {
      std::visit([this](const auto& e) { handle(e); }, event);
      if (pending_.size() > (1 << 15)) write_out();
    }
    write_out();
    const auto since_sync = std::chrono::steady_clock::now() - last_sync_;
    if (unsynced_ && since_sync >= fsync_interval_) sync();
    if (stopping_.load() && events_.size_approx() == 0) break;
    // Sleep until new events or until the next sync is due.
    int timeout_ms = 200;
    if (unsynced_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(fsync_interval_ - since_sync).count();
      timeout_ms = static_cast<int>(std::clamp<long long>(left, 1, 200));
    }
    pollfd p{events_.wake_fd(), POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) > 0) events_.drain_wakeups();
  }
  if (file_) {
    sync();
    file_.reset();
  }
}

void Journal::write_out() {
  if (pending_.size() == 0) return;
  if (file_ && !write_all(file_.get(), pending_.view())) fail("writing " + path_of(open_id_), errno);
  pending_.clear();
  unsynced_ = true;
}

void Journal::sync() {
  if (!file_) {
    unsynced_ = false;
    return;
  }
  // The running fit as of this sync point, so a recovery has the latest estimate.
  if (last_frame_ && !fit_written_since_frame_) {
    pending_.begin_object();
    pending_.field("class", "FIT");
    pending_.field("seq", last_frame_->seq);
    pending_.field("t", last_frame_->t_s);
    write_fit_members(pending_, last_frame_->fit);
    pending_.end_object();
    pending_.end_line();
    fit_written_since_frame_ = true;
    write_out();
  }
  if (::fdatasync(file_.get()) != 0) fail("fdatasync " + path_of(open_id_), errno);
  unsynced_ = false;
  last_sync_ = std::chrono::steady_clock::now();
}

void Journal::handle(const JournalOpen& e) {
  if (file_) {
    log::warning("journal: %.*s was not closed before %.*s opened", static_cast<int>(open_id_.view().size()),
                 open_id_.view().data(), static_cast<int>(e.info.id.view().size()), e.info.id.view().data());
    sync();
  }
  open_id_ = e.info.id;
  last_frame_.reset();
  const std::string path = path_of(e.info.id);
  file_ = capture::UniqueFd(::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0640));
  if (!file_) {
    fail("creating " + path, errno);
    return;
  }
  // Held while the measurement runs: a recovery (another gyrod start) leaves it alone.
  if (::flock(file_.get(), LOCK_EX | LOCK_NB) != 0) log::warning("journal: cannot lock %s", path.c_str());
  pending_.begin_object();
  pending_.field("class", "JOURNAL");
  pending_.field("format", journal::kFormatVersion);
  pending_.field("release", kRelease);
  write_info_members(pending_, e.info, true);
  pending_.end_object();
  pending_.end_line();
  write_out();
  sync();
  sync_directory(directory_);
}

void Journal::handle(const JournalSampleEvent& e) {
  if (!file_ || e.frame.measurement != open_id_) return;
  const FrameRecord& f = e.frame;
  pending_.begin_object();
  pending_.field("class", "SAMPLE");
  pending_.field("seq", f.seq);
  pending_.field("t", f.t_s);
  pending_.field("position", f.position_incr);
  pending_.field("position_px", f.position_px);
  if (!f.reason.empty()) pending_.field("reason", f.reason);
  pending_.end_object();
  pending_.end_line();
  last_frame_ = f;
  fit_written_since_frame_ = false;
}

void Journal::handle(const JournalMeta& e) {
  if (file_ && e.id == open_id_) {
    write_metadata_line(pending_, e.id, e.metadata);
    return;
  }
  // A finished measurement: append to its file and sync at once (rare, small).
  const std::string path = path_of(e.id);
  capture::UniqueFd other(::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC));
  if (!other) {
    fail("opening " + path + " to annotate it", errno);
    return;
  }
  JsonWriter line(512);
  write_metadata_line(line, e.id, e.metadata);
  if (!write_all(other.get(), line.view()) || ::fdatasync(other.get()) != 0) fail("annotating " + path, errno);
}

void Journal::handle(const JournalClose& e) {
  if (!file_ || e.summary.info.id != open_id_) return;
  write_summary(pending_, e.summary);
  fit_written_since_frame_ = true;  // the summary supersedes the running fit
  write_out();
  sync();
  file_.reset();
  open_id_ = MeasurementId();
}

}  // namespace gyrod::daemon
