#pragma once
// The recorder's replies as NDJSON lines (docs/protocol.md, RECORDING and SNAPSHOT).

#include <string_view>

#include "daemon/frame_recorder.hpp"
#include "daemon/json_writer.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

/// RECORDING, event "started" (`measurement`: the one RECORD's "start" began, if any)
/// or "ended" (from a recording_ended event).
void write_recording(JsonWriter& w, const RecorderEvent& e, std::string_view tag,
                     const MeasurementId& measurement = MeasurementId());
/// SNAPSHOT, from a snapshot_written event.
void write_snapshot(JsonWriter& w, const RecorderEvent& e, std::string_view tag);

}  // namespace gyrod::daemon
