#pragma once
// Requests a client sends on the socket: one JSON object per line with a "class"
// (docs/protocol.md, "Requests"). Parsing is strict: an unknown class or field, a wrong
// type or an out-of-range value is a RequestError whose message says what to send,
// answered with an ERROR record. Nothing a client sends can crash or stall gyrod: a
// line's length, depth and bytes are checked before it is parsed, and a message quotes
// at most a few dozen bytes of what was sent.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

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
/// Circle readings of a tracking measurement (docs/protocol.md, READING): one reading
/// (`hz`, stamped by gyrod's clock unless `t` is given) or an import of many.
struct ReadingRequest {
  std::optional<std::string> id;  ///< empty: the running measurement
  std::optional<double> t_s;      ///< the reading's time on the measurement's axis; empty: now
  double hz_gon = 0.0;
  std::vector<CircleReading> readings;  ///< an import ([[t, hz], ...]); then no hz, t
};
/// z read from the total station into a gyro measurement (docs/protocol.md, TARGET):
/// the running one, or the latest result, unless `id` names another.
struct TargetRequest {
  std::optional<std::string> id;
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

using RequestBody = std::variant<VersionRequest, StatusRequest, ResultsRequest, WatchRequest, StartRequest, StopRequest,
                                 AnnotateRequest, ExportRequest, RecordRequest, SnapshotRequest, ReadingRequest,
                                 HistoryRequest, JournalRequest, TargetRequest>;

struct Request {
  std::string tag;  ///< echoed in the direct reply, so a client can match replies to requests
  RequestBody body;
};

struct RequestError {
  std::string message;
  std::string tag;
};

inline constexpr std::size_t kMaxNoteBytes = 1024;
/// Longest request line parse_request() takes (socket.max_line_bytes is at most this).
inline constexpr std::size_t kMaxRequestBytes = 65536;
/// Deepest nesting of arrays and objects in a request line: requests are flat objects,
/// so anything deeper is refused before it is parsed.
inline constexpr std::size_t kMaxRequestDepth = 4;
inline constexpr std::size_t kMaxTagBytes = 64;
inline constexpr std::int64_t kMaxHistoryPoints = 1024;

[[nodiscard]] std::variant<Request, RequestError> parse_request(std::string_view line);

}  // namespace gyrod::daemon
