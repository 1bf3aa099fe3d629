#pragma once
// At start: every measurement the journal holds becomes a result again, and one that
// a crash or power loss interrupted is recovered: its torn last line (if any) is cut
// off, a RECOVERED line and a SUMMARY (end "recovered", the running fit of the last
// sync point) are appended, and gyrod logs what it found. A file whose SUMMARY is
// there is complete, whatever damage lies before it (the damaged lines are skipped
// and logged). A journal file another gyrod still writes (flock held) is left alone;
// a symlink or anything but a regular file is never opened.

#include <string>
#include <unordered_map>
#include <vector>

#include "daemon/records.hpp"

namespace gyrod::daemon {

struct RecoveredMeasurement {
  MeasurementId id;
  std::int64_t samples = 0;
  std::optional<double> last_t_s;
  std::uint64_t discarded_bytes = 0;  ///< the torn tail cut off
  std::string damaged_copy;           ///< set if more than a torn last line was cut: the original's copy
};

struct JournalScan {
  std::vector<SummaryRecord> results;                         ///< every readable measurement, oldest first
  std::vector<RecoveredMeasurement> recovered;                ///< recovered now
  std::vector<std::string> unreadable;                        ///< files set aside as <name>.unreadable
  std::unordered_map<std::string, std::int64_t> annotations;  ///< META lines per result id
};

/// Scans `journal_directory` (STATE_DIR/journal); a missing directory is an empty
/// journal. Throws SystemError only if the directory cannot be listed.
[[nodiscard]] JournalScan scan_and_recover(const std::string& journal_directory);

}  // namespace gyrod::daemon
