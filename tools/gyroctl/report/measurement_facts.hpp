#pragma once
// The text of a measurement's report pages, as rows: the fit's parameters with their
// sigmas, the state and its reason, frames and readout quality, and the metadata. Values
// come from the journal's SUMMARY (exactly as `gyroctl results` and `gyroctl stop` show
// them); optional fields a newer gyrod adds are shown when present, and a field that is
// absent gives no row. Known fields get words and units; any other field of the header
// or summary is listed as it is, so nothing a newer gyrod records is hidden.

#include <string>
#include <vector>

#include "tools/gyroctl/report/measurement_analysis.hpp"
#include "tools/gyroctl/report/measurement_journal.hpp"
#include "tools/gyroctl/report/table_drawing.hpp"

namespace gyrod::tools::gyroctl::report {

/// "gyro measurement", "tape-zero measurement", ...
[[nodiscard]] std::string measurement_title(const MeasurementJournal& journal);
/// Started, ended, duration, end, station: one line under the title.
[[nodiscard]] std::string measurement_subtitle(const MeasurementJournal& journal);

/// parameter | value ± sigma | unit
[[nodiscard]] std::vector<TableRow> parameter_rows(const MeasurementJournal& journal, const MeasurementAnalysis& a);
/// The state, its reason, and the fit's adequacy.
[[nodiscard]] std::vector<KeyValue> state_rows(const MeasurementJournal& journal, const MeasurementAnalysis& a);
/// Frames, lost frames, readings, reasons, camera shift, readout sigma.
[[nodiscard]] std::vector<KeyValue> frame_rows(const MeasurementJournal& journal, const MeasurementAnalysis& a);
/// Kind, station, instrument, operator, note, readings, source, config, release, times, others.
[[nodiscard]] std::vector<KeyValue> metadata_rows(const MeasurementJournal& journal);
/// META lines and other events of the journal, in order, with their times when given.
[[nodiscard]] std::vector<KeyValue> event_rows(const MeasurementJournal& journal);

/// A JSON value in one line for a reader: strings without quotes, objects as "k v, k v".
[[nodiscard]] std::string plain_text(const nlohmann::json& value);

}  // namespace gyrod::tools::gyroctl::report
