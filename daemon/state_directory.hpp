#pragma once
// Directories under gyrod's state directory (journal/, recordings/, snapshots/): made
// with the service's mode and synced so that a new entry survives a power loss.

#include <string>
#include <string_view>

namespace gyrod::daemon {

/// mkdir with mode 0750, an existing directory is fine. Throws SystemError naming
/// `what` (e.g. "journal directory") and the path.
void make_directory(const std::string& path, std::string_view what);

/// fsync of the directory itself: makes a new file's directory entry durable.
/// Best effort: a directory that cannot be opened is left alone.
void sync_directory(const std::string& path);

}  // namespace gyrod::daemon
