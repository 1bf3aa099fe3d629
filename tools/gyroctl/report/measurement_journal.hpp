#pragma once
// One measurement as gyroctl report sees it: what gyrod's journal file holds
// (docs/journal.md), read line by line into plain data. Fields this gyroctl does not
// know yet (a newer gyrod's metadata, fit adequacy, events) are kept as JSON so that
// the report can show them; a field that is absent is simply not there, never a crash.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl::report {

/// One SAMPLE line: a frame's reading, or the reason it has none.
struct JournalSample {
  std::int64_t seq = 0;
  double t_s = 0.0;
  std::optional<double> position_incr;
  std::optional<double> position_sigma_incr;  ///< if the journal carries it
  std::optional<double> camera_shift_px;      ///< if the journal carries it
  std::string reason;                         ///< why there is no position ("" when there is one)
};

/// One FIT line: the running fit at a sync point (fields as in FRAME).
struct JournalFit {
  double t_s = 0.0;
  nlohmann::json fields;
};

/// A line added after the header: META (metadata given later, e.g. at STOP), RECOVERED,
/// or a class this gyroctl does not know (kept whole, in file order).
struct JournalEvent {
  std::string cls;
  nlohmann::json fields;
};

struct MeasurementJournal {
  std::string id;
  std::string origin;      ///< where it was read from: a file path, or "gyrod at SOCKET"
  nlohmann::json header;   ///< the JOURNAL line with every META merged in
  nlohmann::json summary;  ///< the SUMMARY line (META after it merged); null if none
  std::vector<JournalSample> samples;
  std::vector<JournalFit> fits;
  std::vector<JournalEvent> events;
  std::int64_t lines = 0;         ///< valid lines read
  bool torn = false;              ///< the text ended inside a line or at a line that is not JSON
  std::uint64_t valid_bytes = 0;  ///< bytes up to the end of the last valid line

  /// The result's record: the SUMMARY if there is one, else the header (a measurement
  /// still running or cut short): the fields a report shows next to `gyroctl results`.
  [[nodiscard]] const nlohmann::json& result() const { return summary.is_object() ? summary : header; }
};

/// Parses the text of a journal file. Throws InputError when the first line is not a
/// journal header (naming `origin` and what was found); a torn or bad line later ends
/// the valid part (`torn`), like gyrod's recovery.
[[nodiscard]] MeasurementJournal parse_measurement_journal(std::string_view text, const std::string& origin);

}  // namespace gyrod::tools::gyroctl::report
