#pragma once
// The measurement journal's writer: its own thread, fed by the processing thread
// through a lock-free handoff, so a slow disk (fsync on an SD card can take 100 ms)
// never holds up a frame. Every event is written (write(2), into the page cache: it
// survives a SIGKILL) as soon as the thread gets to it, and fdatasync'ed at most
// journal.fsync_interval_s later (what survives a power loss). A journal that cannot
// keep up or cannot write is reported (DaemonStats: journal_dropped, journal_failed;
// the fault LED; STATUS "journal":"failing"), never waited for.

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <variant>

#include "capture/unique_fd.hpp"
#include "daemon/daemon_stats.hpp"
#include "daemon/handoff.hpp"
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
  /// Creates STATE_DIR/journal if needed (throws SystemError) and starts the thread.
  Journal(const std::string& state_directory, std::chrono::duration<double> fsync_interval, DaemonStats& stats,
          std::size_t queue_capacity = 4096);
  ~Journal();  ///< writes and syncs everything queued, then stops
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
  void run();
  void handle(const JournalOpen& e);
  void handle(const JournalSampleEvent& e);
  void handle(const JournalMeta& e);
  void handle(const JournalClose& e);
  void handle(const JournalFitEvent& e);
  void write_out();
  void sync();
  void fail(const std::string& what, int error_number);

  std::string directory_;
  std::chrono::duration<double> fsync_interval_;
  DaemonStats& stats_;
  Handoff<JournalEvent> events_;
  std::atomic<bool> stopping_{false};

  // Journal thread only.
  capture::UniqueFd file_;
  MeasurementId open_id_;
  JsonWriter pending_;  ///< serialised, not yet written
  bool unsynced_ = false;
  std::chrono::steady_clock::time_point last_sync_;
  std::optional<FrameRecord> last_frame_;  ///< for the FIT line at the next sync
  bool fit_written_since_frame_ = true;

  std::thread thread_;
};

}  // namespace gyrod::daemon
