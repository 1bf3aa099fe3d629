#pragma once
// Reads a measurement's journal file back: every complete, valid line. A damaged line
// in the middle (a torn write of an older gyrod, with the next record glued to it, or
// other damage) is skipped, after the record glued to its end is read if there is one,
// so a SUMMARY written after the damage still counts.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "daemon/records.hpp"

namespace gyrod::daemon {

struct JournalSample {
  std::int64_t seq = 0;
  std::optional<double> t_s;
  std::optional<double> position_incr;
  std::optional<double> position_px;
};

struct JournalContents {
  std::optional<MeasurementInfo> info;  ///< from the JOURNAL line (with META merged); empty: unreadable
  std::int64_t samples = 0;
  std::optional<JournalSample> first_sample;
  std::optional<JournalSample> last_sample;
  std::optional<FitFields> last_fit;     ///< the latest FIT line
  std::optional<SummaryRecord> summary;  ///< present if the measurement was completed
  bool recovered = false;                ///< a RECOVERED line is present
  std::int64_t annotations = 0;          ///< META lines
  std::int64_t damaged_lines = 0;        ///< complete lines before the last good one that were not valid
  std::uint64_t valid_bytes = 0;         ///< offset just after the last good line
  std::uint64_t file_bytes = 0;
  std::vector<JournalSample> sample_list;  ///< filled only if asked for
};

/// Throws SystemError if the file cannot be read. Never throws for bad content: what
/// follows the last good line (a torn tail) is not part of the valid part.
[[nodiscard]] JournalContents read_journal_file(const std::string& path, bool with_samples = false);

}  // namespace gyrod::daemon
