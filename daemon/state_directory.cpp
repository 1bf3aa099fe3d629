#include "daemon/state_directory.hpp"

#include <cerrno>
#include <cstdio>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.hpp"
#include "daemon/octal_mode.hpp"

namespace gyrod::daemon {

namespace {

constexpr int kDirectoryFlags = O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC;

// The checks of an opened directory; `path` names it in the message.
void check_directory(int fd, const std::string& path) {
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw SystemError("stat " + path, errno);
  if (st.st_uid != ::geteuid()) {
    throw InputError(path + " is owned by uid " + std::to_string(st.st_uid) + ", not by gyrod's uid " +
                     std::to_string(::geteuid()) +
                     "; chown it to gyrod's user (systemd's StateDirectory=gyrod does) or choose another "
                     "journal.directory");
  }
  if ((st.st_mode & 0027u) != 0) {
    throw InputError(path + " has mode " + octal_mode(st.st_mode) +
                     ": writable by its group or accessible to others, who could swap gyrod's files; chmod 0750 "
                     "it (systemd: StateDirectoryMode=0750)");
  }
}

// Opens `name` relative to `at` (AT_FDCWD for a path), creating it first if missing.
capture::UniqueFd open_checked(int at, const std::string& name, const std::string& path) {
  capture::UniqueFd fd(::openat(at, name.c_str(), kDirectoryFlags));
  if (!fd && errno == ENOENT) {
    if (::mkdirat(at, name.c_str(), 0750) != 0 && errno != EEXIST) {
      throw SystemError("creating " + path +
                            " (journal.directory must be writable by gyrod; systemd's StateDirectory= "
                            "makes it)",
                        errno);
    }
    fd = capture::UniqueFd(::openat(at, name.c_str(), kDirectoryFlags));
  }
  if (!fd) {
    if (errno == ELOOP || errno == ENOTDIR) {
      throw InputError(path +
                       " is not a directory (a symlink or a file): gyrod does not follow links in its state "
                       "directory; remove it (gyrod creates the directory) or choose another journal.directory");
    }
    throw SystemError("opening " + path, errno);
  }
  check_directory(fd.get(), path);
  return fd;
}

}  // namespace

capture::UniqueFd open_state_directory(const std::string& path) {
  if (path.empty() || path.front() != '/') throw InputError("journal.directory " + path + " is not an absolute path");
  return open_checked(AT_FDCWD, path, path);
}

capture::UniqueFd open_state_subdirectory(int state, const std::string& state_path, std::string_view name) {
  return open_checked(state, std::string(name), state_path + "/" + std::string(name));
}

capture::UniqueFd open_state_subdirectory(const std::string& state_path, std::string_view name) {
  const capture::UniqueFd state = open_state_directory(state_path);
  return open_state_subdirectory(state.get(), state_path, name);
}

void sync_directory(int directory) {
  if (directory >= 0) ::fsync(directory);
}

}  // namespace gyrod::daemon
