#include "daemon/journal.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <poll.h>
#include <unistd.h>

#include "capture/thread_name.hpp"
#include "core/error.hpp"
#include "daemon/journal_format.hpp"
#include "daemon/log.hpp"
#include "daemon/protocol.hpp"
#include "daemon/record_serializer.hpp"
#include "daemon/state_directory.hpp"
#include "daemon/utc_time.hpp"

namespace gyrod::daemon {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::size_t kWriteThreshold = 1 << 15;       // bytes of records gathered before a write
constexpr std::size_t kMaxFinishedAnnotations = 4096;  // META events for finished results waiting at once

void write_metadata_line(JsonWriter& w, const MeasurementId& id, const MeasurementMetadata& metadata) {
  w.begin_object();
  w.field("class", "META");
  w.field("id", id.view());
  write_metadata_members(w, metadata, true);
  w.end_object();
  w.end_line();
}

bool disk_full(int error_number) {
  return error_number == ENOSPC || error_number == EDQUOT;
}

}  // namespace

Journal::Journal(const std::string& state_directory, std::chrono::duration<double> fsync_interval, DaemonStats& stats,
                 std::size_t queue_capacity, JournalFileSystem io)
    : directory_(state_directory + "/" + std::string(journal::kSubdirectory)),
      fsync_interval_(fsync_interval),
      stats_(stats),
      events_(queue_capacity),
      io_(std::move(io)),
      last_sync_(Clock::now()),
      last_attempt_(Clock::now()) {
  const capture::UniqueFd state = open_state_directory(state_directory);
  directory_fd_ = open_state_subdirectory(state.get(), state_directory, journal::kSubdirectory);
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

std::string Journal::file_name(const MeasurementId& id) {
  return std::string(id.view()) + std::string(journal::kExtension);
}

std::string Journal::path_of(const MeasurementId& id) const {
  return directory_ + "/" + file_name(id);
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
void Journal::fit_event(const FitEventRecord& event) {
  events_.push(JournalFitEvent{event});
}
void Journal::sample(const FrameRecord& frame) {
  if (!events_.try_push(JournalSampleEvent{frame})) stats_.journal_dropped.fetch_add(1, std::memory_order_relaxed);
}

void Journal::update_failing() {
  const bool dropped = current_ && stats_.journal_dropped.load(std::memory_order_relaxed) != dropped_at_open_;
  stats_.journal_failed.store(suspended_since_.has_value() || other_failure_ || dropped, std::memory_order_relaxed);
}

void Journal::run() {
  JournalEvent event;
  for (;;) {
    while (events_.try_pop(event)) {
      std::visit([this](const auto& e) { handle(e); }, event);
      if (current_ && current_->file.backlog_bytes() > kWriteThreshold) write_out(false);
    }
    write_out(false);
    const auto since_sync = Clock::now() - last_sync_;
    if (unsynced_ && since_sync >= fsync_interval_) sync();
    update_failing();
    if (stopping_.load() && events_.size_approx() == 0) break;
    // Sleep until new events, the next sync or the next attempt of a failing disk.
    int timeout_ms = 200;
    if (unsynced_) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(fsync_interval_ - since_sync).count();
      timeout_ms = static_cast<int>(std::clamp<long long>(left, 1, 200));
    }
    pollfd p{events_.wake_fd(), POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) > 0) events_.drain_wakeups();
  }
  // gyrod stops: one last attempt for everything, then say what could not be written.
  write_out(true);
  sync();
  std::size_t left = 0;
  for (const auto& e : finishing_) left += e.file.backlog_bytes();
  if (current_) left += current_->file.backlog_bytes();
  if (left > 0) {
    log::error(
        "journal: gyrod stops while the disk still refuses its records (%s): %zu bytes of records are lost; each "
        "file ends with its last complete record, and the next start recovers it",
        std::strerror(suspended_errno_), left);
  }
  current_.reset();
  finishing_.clear();
}

bool Journal::write(Entry& entry) {
  if (entry.file.backlog_bytes() == 0) return true;
  const bool existed = entry.file.created();
  const int error = entry.file.flush();
  if (error != 0) {
    suspend(entry.id, error);
    return false;
  }
  if (!existed) sync_directory(directory_fd_.get());  // created late: its entry must be durable too
  unsynced_ = true;
  return true;
}

void Journal::write_out(bool force) {
  const auto now = Clock::now();
  if (suspended_since_) {
    if (!force && now - last_attempt_ < kRetryInterval) return;
    last_attempt_ = now;
  }
  bool ok = true;
  for (auto& e : finishing_) ok = ok && write(e);
  if (ok && current_) ok = write(*current_);
  if (ok && suspended_since_) {
    resume();
    for (auto& e : finishing_) ok = ok && write(e);
    if (ok && current_) ok = write(*current_);
  }
  // An ended measurement whose records are all written is synced and closed.
  for (auto it = finishing_.begin(); it != finishing_.end();) {
    if (it->file.backlog_bytes() != 0) {
      ++it;
      continue;
    }
    if (const int error = it->file.sync(); error != 0) {
      log::error("journal: fdatasync %s: %s", path_of(it->id).c_str(), std::strerror(error));
    }
    it = finishing_.erase(it);
  }
}

void Journal::suspend(const MeasurementId& id, int error_number) {
  last_attempt_ = Clock::now();
  if (suspended_since_) return;
  suspended_since_ = Clock::now();
  suspended_utc_ = std::chrono::system_clock::now();
  suspended_errno_ = error_number;
  log::error(
      "journal: writing %s: %s; %s: the measurement goes on, its records wait in memory (up to %zu MiB) and are "
      "written as soon as the disk takes them again (tried every %lld s)",
      path_of(id).c_str(), std::strerror(error_number),
      disk_full(error_number) ? "the state directory's disk is full" : "the state directory cannot be written",
      kMaxBacklogBytes >> 20, static_cast<long long>(kRetryInterval.count() / 1000));
  update_failing();
}

void Journal::resume() {
  const double seconds = std::chrono::duration<double>(Clock::now() - *suspended_since_).count();
  log::notice("journal: the disk takes records again after %.1f s (%s); everything kept in memory is written%s",
              seconds, std::strerror(suspended_errno_),
              backlog_dropped_ > 0 ? ", except the samples that did not fit (see the SUSPENDED record)" : "");
  // The file says what happened, where it happened.
  auto note = [&](JsonWriter& w) {
    w.begin_object();
    w.field("class", "SUSPENDED");
    w.field("from", utc_iso8601(suspended_utc_));
    w.field("seconds", seconds);
    w.field("error", std::strerror(suspended_errno_));
    w.field("dropped", backlog_dropped_);
    w.end_object();
    w.end_line();
  };
  if (current_) note(current_->file.backlog());
  for (auto& e : finishing_) note(e.file.backlog());
  suspended_since_.reset();
  backlog_dropped_ = 0;
  update_failing();
}

void Journal::sync() {
  write_finished_metadata();
  // The running fit as of this sync point, so a recovery has the latest estimate.
  if (current_ && last_frame_ && !fit_written_since_frame_) {
    JsonWriter& w = current_->file.backlog();
    w.begin_object();
    w.field("class", "FIT");
    w.field("seq", last_frame_->seq);
    w.field("t", last_frame_->t_s);
    write_fit_members(w, last_frame_->fit);
    w.end_object();
    w.end_line();
    fit_written_since_frame_ = true;
  }
  write_out(false);
  if (current_ && current_->file.backlog_bytes() == 0) {
    if (const int error = current_->file.sync(); error != 0) suspend(current_->id, error);
  }
  unsynced_ = false;
  last_sync_ = Clock::now();
}

void Journal::write_finished_metadata() {
  for (auto it = finished_meta_.begin(); it != finished_meta_.end();) {
    auto file = JournalFile::open_existing(directory_fd_.get(), it->first, io_);
    if (!file) {
      log::error("journal: cannot annotate %s/%s: %s", directory_.c_str(), it->first.c_str(), std::strerror(errno));
      it = finished_meta_.erase(it);
      continue;
    }
    const MeasurementId id(it->first.substr(0, it->first.size() - journal::kExtension.size()));
    for (const auto& m : it->second) write_metadata_line(file->backlog(), id, m);
    int error = file->flush();
    if (error == 0) error = file->sync();
    if (error != 0 && (disk_full(error) || error == EIO)) {
      suspend(id, error);  // kept: written when the disk takes records again
      ++it;
      continue;
    }
    if (error != 0) log::error("journal: annotating %s: %s", path_of(id).c_str(), std::strerror(error));
    it = finished_meta_.erase(it);
  }
}

void Journal::handle(const JournalOpen& e) {
  if (current_) {
    log::warning("journal: %.*s was not closed before %.*s opened", static_cast<int>(current_->id.view().size()),
                 current_->id.view().data(), static_cast<int>(e.info.id.view().size()), e.info.id.view().data());
    finishing_.push_back(std::move(*current_));
    current_.reset();
  }
  last_frame_.reset();
  fit_written_since_frame_ = true;
  other_failure_ = false;
  dropped_at_open_ = stats_.journal_dropped.load(std::memory_order_relaxed);
  const std::string path = path_of(e.info.id);
  auto file = JournalFile::create(directory_fd_.get(), file_name(e.info.id), io_);
  if (!file) {
    log::error("journal: creating %s: %s; measurement %.*s is not journaled", path.c_str(), std::strerror(errno),
               static_cast<int>(e.info.id.view().size()), e.info.id.view().data());
    other_failure_ = true;
    update_failing();
    return;
  }
  current_.emplace(Entry{e.info.id, std::move(*file), false});
  JsonWriter& w = current_->file.backlog();
  w.begin_object();
  w.field("class", "JOURNAL");
  w.field("format", journal::kFormatVersion);
  w.field("release", kRelease);
  write_info_members(w, e.info, true);
  w.end_object();
  w.end_line();
  write_out(false);
  if (current_->file.backlog_bytes() == 0 && current_->file.sync() == 0) sync_directory(directory_fd_.get());
  if (!current_->file.created()) suspend(current_->id, ENOSPC);  // created when the disk takes it
  update_failing();
}

void Journal::handle(const JournalSampleEvent& e) {
  if (!current_ || e.frame.measurement != current_->id) return;
  if (current_->file.backlog_bytes() > kMaxBacklogBytes) {
    // The disk has refused records for a long time: memory is bounded, samples go first.
    ++backlog_dropped_;
    stats_.journal_dropped.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const FrameRecord& f = e.frame;
  JsonWriter& w = current_->file.backlog();
  w.begin_object();
  w.field("class", "SAMPLE");
  w.field("seq", f.seq);
  w.field("t", f.t_s);
  w.field("position", f.position_incr);
  w.field("position_px", f.position_px);
  if (!f.reason.empty()) w.field("reason", f.reason);
  w.end_object();
  w.end_line();
  last_frame_ = f;
  fit_written_since_frame_ = false;
}

void Journal::handle(const JournalMeta& e) {
  if (current_ && e.id == current_->id) {
    write_metadata_line(current_->file.backlog(), e.id, e.metadata);
    return;
  }
  for (auto& f : finishing_) {
    if (f.id == e.id) {
      write_metadata_line(f.file.backlog(), e.id, e.metadata);
      return;
    }
  }
  // A finished measurement: gathered and appended to its file once per sync interval,
  // so annotations cost one open, write and sync per file and interval, whatever their rate.
  std::size_t waiting = 0;
  for (const auto& [name, list] : finished_meta_) waiting += list.size();
  if (waiting >= kMaxFinishedAnnotations) {
    log::warning("journal: %zu annotations of finished results wait already; one for %.*s is dropped", waiting,
                 static_cast<int>(e.id.view().size()), e.id.view().data());
    return;
  }
  finished_meta_[file_name(e.id)].push_back(e.metadata);
  unsynced_ = true;
}

void Journal::handle(const JournalFitEvent& e) {
  if (!current_ || e.event.measurement != current_->id) return;
  write_fit_event(current_->file.backlog(), e.event);
}

void Journal::handle(const JournalClose& e) {
  if (!current_ || e.summary.info.id != current_->id) return;
  write_summary(current_->file.backlog(), e.summary);
  fit_written_since_frame_ = true;  // the summary supersedes the running fit
  current_->closed = true;
  finishing_.push_back(std::move(*current_));
  current_.reset();
  last_frame_.reset();
  write_out(false);  // written, synced and closed now, or as soon as the disk takes it
}

}  // namespace gyrod::daemon
