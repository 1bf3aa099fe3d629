#include "daemon/state_directory.hpp"

#include <cerrno>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "capture/unique_fd.hpp"
#include "core/error.hpp"

namespace gyrod::daemon {

void make_directory(const std::string& path, std::string_view what) {
  if (::mkdir(path.c_str(), 0750) != 0 && errno != EEXIST) {
    throw SystemError("creating " + std::string(what) + " " + path +
                          " (journal.directory must be writable by gyrod; systemd's StateDirectory= makes it)",
                      errno);
  }
}

void sync_directory(const std::string& path) {
  capture::UniqueFd dir(::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir) ::fsync(dir.get());
}

}  // namespace gyrod::daemon
