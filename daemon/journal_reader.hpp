#pragma once
// Reads a measurement's journal file back, up to its last complete, valid line.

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
  std::uint64_t valid_bytes = 0;         ///< offset just after the last good line
  std::uint64_t file_bytes = 0;
  std::vector<JournalSample> sample_list;  ///< filled only if asked for
};

/// Throws SystemError if the file cannot be read. Never throws for bad content: a bad
/// or torn line ends the valid part.
[[nodiscard]] JournalContents read_journal_file(const std::string& path, bool with_samples = false);

}  // namespace gyrod::daemon
