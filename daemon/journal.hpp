#pragma once
// The measurement journal's writer: its own thread, fed by the processing thread
// through a lock-free handoff, so a slow disk (fsync on an SD card can take 100 ms)
// never holds up a frame. Every event is written (into the page cache: it survives a
// SIGKILL) as soon as the thread gets to it, and fdatasync'ed at most
// journal.fsync_interval_s later (what survives a power loss).
//
// Files are written in whole records (daemon/journal_file.hpp): a full disk or an I/O
// error never tears a line. The measurement goes on; its records wait in memory (up to
// kMaxBacklogBytes; beyond that samples are counted as dropped) and are written, in
// order and with a SUSPENDED record saying what happened, as soon as the disk takes
// them again, a SUMMARY included. Meanwhile the journal reports itself failing
// (DaemonStats::journal_failed, the fault LED, STATUS "journal":"failing", the log);
// it never waits for the disk. Annotations of finished results are gathered and
// written once per sync interval, so a flood of them cannot starve the running
// measurement's samples.

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "capture/unique_fd.hpp"
#include "daemon/daemon_stats.hpp"
#include "daemon/handoff.hpp"
#include "daemon/journal_file.hpp"
#include "daemon/json_writer.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

struct JournalOpen {
  MeasurementInfo info;
};
struct JournalSampleEvent {
  FrameRecord frame;  ///< the sample, and the running fit for the next FIT line
};
struct JournalMeta {
  MeasurementId id;
  MeasurementMetadata metadata;
};
struct JournalClose {
  SummaryRecord summary;
};
struct JournalFitEvent {
  FitEventRecord event;
};
using JournalEvent = std::variant<JournalOpen, JournalSampleEvent, JournalMeta, JournalClose, JournalFitEvent>;

class Journal {
 public:
  /// Records of a measurement kept in memory while its file cannot be written.
  static constexpr std::size_t kMaxBacklogBytes = std::size_t{16} << 20;
  /// How often a failing journal tries to write again.
  static constexpr std::chrono::milliseconds kRetryInterval{1000};

  /// Opens (creates) STATE_DIR and STATE_DIR/journal, checked as state_directory.hpp
  /// says (throws InputError or SystemError), and starts the thread. `io`: tests only.
  Journal(const std::string& state_directory, std::chrono::duration<double> fsync_interval, DaemonStats& stats,
          std::size_t queue_capacity = 4096, JournalFileSystem io = {});
  ~Journal();  ///< writes and syncs everything queued (one last attempt if failing), then stops
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Producer side (the processing thread). Never blocks; a sample that does not fit
  // the queue is counted in DaemonStats::journal_dropped. Open, meta and close are
  // never dropped.
  void open(const MeasurementInfo& info);
  void sample(const FrameRecord& frame);
  void meta(const MeasurementId& id, const MeasurementMetadata& metadata);
  void close(const SummaryRecord& summary);
  /// An EVENT line of the fit (never dropped).
  void fit_event(const FitEventRecord& event);

  [[nodiscard]] const std::string& directory() const { return directory_; }
  /// STATE_DIR/journal/<id>.ndjson
  [[nodiscard]] std::string path_of(const MeasurementId& id) const;

 private:
  /// A measurement's file and what it still has to write.
  struct Entry {
    MeasurementId id;
    JournalFile file;
    bool closed = false;  ///< its SUMMARY is in the backlog or written
  };

  void run();
  void handle(const JournalOpen& e);
  void handle(const JournalSampleEvent& e);
  void handle(const JournalMeta& e);
  void handle(const JournalClose& e);
  void handle(const JournalFitEvent& e);
  /// Writes every backlog (retrying a failing one at most every kRetryInterval unless `force`).
  void write_out(bool force);
  bool write(Entry& entry);
  void sync();
  void write_finished_metadata();
  void suspend(const MeasurementId& id, int error_number);
  void resume();
  void update_failing();
  [[nodiscard]] static std::string file_name(const MeasurementId& id);

  std::string directory_;
  std::chrono::duration<double> fsync_interval_;
  DaemonStats& stats_;
  Handoff<JournalEvent> events_;
  std::atomic<bool> stopping_{false};
  JournalFileSystem io_;
  capture::UniqueFd directory_fd_;

  // Journal thread only.
  std::optional<Entry> current_;  ///< the running measurement
  std::vector<Entry> finishing_;  ///< ended measurements whose records are not all on disk yet
  std::map<std::string, std::vector<MeasurementMetadata>> finished_meta_;  ///< file name -> its annotations
  bool unsynced_ = false;
  std::chrono::steady_clock::time_point last_sync_;
  std::optional<FrameRecord> last_frame_;  ///< for the FIT line at the next sync
  bool fit_written_since_frame_ = true;
  // Failing: since when, why, what was lost.
  std::optional<std::chrono::steady_clock::time_point> suspended_since_;
  std::chrono::system_clock::time_point suspended_utc_;
  int suspended_errno_ = 0;
  std::chrono::steady_clock::time_point last_attempt_;
  std::int64_t backlog_dropped_ = 0;   ///< samples of the current measurement left out (backlog full)
  std::uint64_t dropped_at_open_ = 0;  ///< stats_.journal_dropped when the current measurement opened
  bool other_failure_ = false;         ///< a file could not be created or annotated

  std::thread thread_;
};

}  // namespace gyrod::daemon
