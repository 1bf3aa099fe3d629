#pragma once
// gyrod's state directory (journal.directory) and its subdirectories (journal/,
// recordings/, snapshots/), checked as the socket's directory is (chrony's way): a real
// directory, not a symlink, owned by gyrod's user, not writable by its group and not
// accessible to others. Only then can nobody else swap a file or a directory under
// gyrod between a check and a write. A missing directory is created with mode 0750.
// Everything under it is opened relative to the directory's fd (openat, O_NOFOLLOW).

#include <string>
#include <string_view>

#include "capture/unique_fd.hpp"

namespace gyrod::daemon {

/// Opens (creating it if missing) the state directory `path`. Throws InputError naming
/// the directory and the fix if it is a symlink, not a directory, someone else's or
/// too open (mode & 0027), SystemError if it cannot be made or opened.
[[nodiscard]] capture::UniqueFd open_state_directory(const std::string& path);

/// Opens (creating it if missing) `name` inside the state directory `state` (its fd;
/// `state_path` for messages), checked the same way; a symlink is refused, not followed.
[[nodiscard]] capture::UniqueFd open_state_subdirectory(int state, const std::string& state_path,
                                                        std::string_view name);

/// STATE/<name> checked and opened, from the path: for callers that hold no fd.
[[nodiscard]] capture::UniqueFd open_state_subdirectory(const std::string& state_path, std::string_view name);

/// fsync of a directory: makes a new file's directory entry durable. Best effort.
void sync_directory(int directory);

}  // namespace gyrod::daemon
