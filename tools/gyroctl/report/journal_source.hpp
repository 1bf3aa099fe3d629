#pragma once
// Where gyroctl report gets a measurement's journal: a journal directory on this
// machine (gyrod's state directory, its journal/ subdirectory, or a copy of either on
// the office laptop: no gyrod needed), a journal file named directly, or gyrod itself
// over its socket (the JOURNAL request, docs/protocol.md), which works wherever the
// socket reaches, without read access to gyrod's state directory.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tools/gyroctl/report/measurement_journal.hpp"

namespace gyrod::tools::gyroctl {
class GyrodClient;
}

namespace gyrod::tools::gyroctl::report {

class JournalSource {
 public:
  virtual ~JournalSource() = default;
  /// The journal of result `id` (or, offline, of the file `id` names). Throws
  /// InputError for an unknown id (with where to look), SystemError if it cannot be read.
  [[nodiscard]] virtual MeasurementJournal load(const std::string& id) = 0;
  /// The ids of the last `count` results, oldest first.
  [[nodiscard]] virtual std::vector<std::string> last_ids(std::size_t count) = 0;
  /// For the page footer: "journal /var/lib/gyrod/journal" or "gyrod 0.1.0 at /run/gyrod/gyrod.sock".
  [[nodiscard]] virtual std::string description() const = 0;
};

/// Offline: `directory` is a state directory (with journal/) or a journal directory.
/// Throws InputError if it holds no journal.
[[nodiscard]] std::unique_ptr<JournalSource> directory_source(const std::string& directory);

/// Through gyrod: the JOURNAL request, in parts, on `client`'s connection.
[[nodiscard]] std::unique_ptr<JournalSource> gyrod_source(GyrodClient& client);

/// Reads a whole file (SystemError naming it).
[[nodiscard]] std::string read_text_file(const std::string& path);

}  // namespace gyrod::tools::gyroctl::report
