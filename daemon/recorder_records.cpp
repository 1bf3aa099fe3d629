#include "daemon/recorder_records.hpp"

namespace gyrod::daemon {

void write_recording(JsonWriter& w, const RecorderEvent& e, std::string_view tag, const MeasurementId& measurement) {
  const bool ended = e.kind == RecorderEvent::Kind::recording_ended;
  w.begin_object();
  w.field("class", "RECORDING");
  if (!tag.empty()) w.field("tag", tag);
  w.field("event", ended ? "ended" : "started");
  w.field("path", e.path);
  if (!measurement.empty()) w.field("measurement", measurement.view());
  if (ended) {
    w.field("end", to_string(e.end));
    w.field("frames", e.frames);
    w.field("dropped", e.dropped);
    w.field("bytes", static_cast<std::int64_t>(e.bytes));
    w.field("t", e.duration_s);
    if (!e.message.empty()) w.field("message", e.message);
  }
  w.end_object();
  w.end_line();
}

void write_snapshot(JsonWriter& w, const RecorderEvent& e, std::string_view tag) {
  w.begin_object();
  w.field("class", "SNAPSHOT");
  if (!tag.empty()) w.field("tag", tag);
  w.field("path", e.path);
  w.field("seq", e.sequence);
  w.field("width", e.width_px);
  w.field("height", e.height_px);
  w.field("format", e.format);
  w.end_object();
  w.end_line();
}

}  // namespace gyrod::daemon
