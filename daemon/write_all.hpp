#pragma once
// write(2) until all of `data` is written, retrying on EINTR and short writes.

#include <string_view>

namespace gyrod::daemon {

/// False on a write error; errno tells which.
[[nodiscard]] bool write_all(int fd, std::string_view data);

}  // namespace gyrod::daemon
