#pragma once
// The measurement journal on disk (docs/journal.md): one NDJSON file per measurement,
// STATE_DIR/journal/<id>.ndjson, append-only:
//   JOURNAL    first line: format version, gyrod release, the measurement's info
//   SAMPLE     one per frame: seq, t, position, position_px (or reason)
//   FIT        the running fit at each sync point (at most journal.fsync_interval_s apart)
//   META       metadata added or corrected later (ANNOTATE, STOP)
//   RECOVERED  written by the recovery after a crash: what was found
//   SUMMARY    last line: the result, as on the socket
// A line counts only if it is complete (ends in '\n') and parses; a torn last line is
// what a crash or power loss leaves, and recovery cuts it off.

#include <string_view>

namespace gyrod::daemon::journal {

inline constexpr int kFormatVersion = 1;
inline constexpr std::string_view kSubdirectory = "journal";
inline constexpr std::string_view kExtension = ".ndjson";

}  // namespace gyrod::daemon::journal
