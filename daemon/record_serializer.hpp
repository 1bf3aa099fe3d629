#pragma once
// Records to NDJSON lines (docs/protocol.md has the tables). Each write_* function
// appends one complete line, newline included, to the writer; it never allocates once
// the writer's buffer has grown to the largest record (FRAME: a few hundred bytes).

#include <cstdint>
#include <string_view>

#include "daemon/json_writer.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

void write_frame(JsonWriter& w, const FrameRecord& frame);
void write_summary(JsonWriter& w, const SummaryRecord& summary, std::string_view tag = {});
/// MEASUREMENT: event "started" (with the info) or "stopped"/"annotated".
void write_measurement_event(JsonWriter& w, std::string_view event, const MeasurementInfo& info,
                             std::string_view tag = {});
void write_version(JsonWriter& w, std::string_view tag = {});
/// ERROR: `message` says what was wrong and what to send instead; `tag` echoes the request's.
void write_error(JsonWriter& w, std::string_view message, std::string_view tag = {});
/// EVENT: something the fit says once (a run of rejected frames, the state turning suspect).
void write_fit_event(JsonWriter& w, const FitEventRecord& event);
/// DROPPED: `records` records were not delivered to this client (its buffer was full).
void write_dropped(JsonWriter& w, std::int64_t records);

void write_status(JsonWriter& w, const StatusRecord& status, std::string_view tag = {});
/// WATCH: the client's subscription after its request.
void write_watch(JsonWriter& w, bool enable, std::int64_t decimate, std::string_view tag = {});

// Members shared by several records, written into an object the caller has opened.
void write_fit_members(JsonWriter& w, const FitFields& fit);
/// `with_readings`: the circle readings too (the journal; the socket's records carry only their fit).
void write_info_members(JsonWriter& w, const MeasurementInfo& info, bool with_readings);
void write_metadata_members(JsonWriter& w, const MeasurementMetadata& metadata, bool with_readings);
void write_context_members(JsonWriter& w, const MeasurementContext& context);
/// `with_w1k`: w1k and w1k_sigma from the fit (no w1k was entered), with w1k_source "readings".
void write_readings_fit_members(JsonWriter& w, const ReadingsFitFields& fit, bool with_w1k);
void write_summary_members(JsonWriter& w, const SummaryRecord& summary);

}  // namespace gyrod::daemon
