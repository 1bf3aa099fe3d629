#pragma once
// A part of a measurement's journal file for the JOURNAL request (docs/protocol.md):
// complete lines only, starting at a byte offset, at most a given number of bytes, so
// that a client (gyroctl report on another computer) reads a whole journal through the
// socket in parts that fit its output buffer, without access to gyrod's state directory.

#include <cstdint>
#include <string>

namespace gyrod::daemon {

struct JournalPart {
  std::string data;               ///< complete lines (each ends in '\n')
  std::uint64_t offset = 0;       ///< where `data` starts in the file
  std::uint64_t next_offset = 0;  ///< where the next part starts (offset + data.size())
  std::uint64_t size = 0;         ///< the file's size now (it grows while the measurement runs)
};

/// Reads from `path` at `offset`: whole lines, at most `max_bytes` (a longer line is
/// returned alone, cut, only if it is the first). Throws SystemError if the file cannot
/// be read; an offset at or beyond the end gives an empty part.
[[nodiscard]] JournalPart read_journal_part(const std::string& path, std::uint64_t offset, std::size_t max_bytes);

}  // namespace gyrod::daemon
