#pragma once
// Requests a client sends on the socket: one JSON object per line with a "class"
// (docs/protocol.md, "Requests"). Parsing is strict: an unknown class or field, a wrong
// type or an out-of-range value is a RequestError whose message says what to send,
// answered with an ERROR record. Nothing a client sends can crash or stall gyrod.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "daemon/measurement_set.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

struct VersionRequest {};
struct StatusRequest {};
/// The finished results, oldest first: all, the `last` N, or the one with `id`.
struct ResultsRequest {
  std::optional<std::int64_t> last;
  std::optional<std::string> id;
};
/// Subscribe to (or stop) the FRAME stream; every `decimate`-th frame is sent.
struct WatchRequest {
  std::optional<bool> enable;
  std::optional<std::int64_t> decimate;
};
struct StartRequest {
  MeasurementKind kind = MeasurementKind::gyro;
  MeasurementMetadata metadata;
};
struct StopRequest {
  MeasurementMetadata metadata;
};
/// Adds or corrects metadata of a finished (or the running) measurement.
struct AnnotateRequest {
  std::string id;
  MeasurementMetadata metadata;
};
struct ExportRequest {
  ExportSelection selection;
};
/// Starts (enable, the default) or stops a native recording of the processed frames,
/// written by gyrod into STATE/recordings (docs/protocol.md, RECORD).
struct RecordRequest {
  bool enable = true;
  std::string file;  ///< a plain file name; empty: one from the UTC time
  std::optional<double> seconds;
  std::optional<std::int64_t> frames;
  std::optional<MeasurementKind> start;  ///< begin a measurement of this kind with the first recorded frame
  MeasurementMetadata metadata;          ///< for that measurement
};
/// The running (or last) measurement's positions in time bins and the current fitted
/// curve (docs/protocol.md, HISTORY): at most `points` bins.
struct HistoryRequest {
  std::optional<std::int64_t> points;
};
/// A part of a result's journal file from byte `offset` (docs/protocol.md, JOURNAL).
struct JournalRequest {
  std::string id;
  std::uint64_t offset = 0;
};
/// Writes the next frame as a PGM into STATE/snapshots (docs/protocol.md, SNAPSHOT).
struct SnapshotRequest {
  std::string file;  ///< a plain file name; empty: one from the UTC time
};

using RequestBody =
    std::variant<VersionRequest, StatusRequest, ResultsRequest, WatchRequest, StartRequest, StopRequest,
                 AnnotateRequest, ExportRequest, RecordRequest, SnapshotRequest, HistoryRequest, JournalRequest>;

struct Request {
  std::string tag;  ///< echoed in the direct reply, so a client can match replies to requests
  RequestBody body;
};

struct RequestError {
  std::string message;
  std::string tag;
};

inline constexpr std::size_t kMaxNoteBytes = 1024;
inline constexpr std::size_t kMaxTagBytes = 64;
inline constexpr std::int64_t kMaxHistoryPoints = 1024;

[[nodiscard]] std::variant<Request, RequestError> parse_request(std::string_view line);

}  // namespace gyrod::daemon
