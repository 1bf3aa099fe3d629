#include "daemon/socket_listener.hpp"

#include <cerrno>
#include <cstring>
#include <optional>
#include <vector>

#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "core/error.hpp"
#include "daemon/log.hpp"
#include "daemon/octal_mode.hpp"

namespace gyrod::daemon {

namespace {

sockaddr_un address_of(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.size() >= sizeof address.sun_path) {
    throw InputError("socket path " + path + " is too long (at most " + std::to_string(sizeof address.sun_path - 1) +
                     " bytes); choose a shorter socket.path");
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  return address;
}

// True if a server answers on `path`.
bool someone_listens(const std::string& path) {
  capture::UniqueFd probe(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!probe) return false;
  const sockaddr_un address = address_of(path);
  return ::connect(probe.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
}

gid_t group_id(const std::string& name) {
  std::vector<char> buffer(16384);
  group g{};
  group* found = nullptr;
  const int rc = ::getgrnam_r(name.c_str(), &g, buffer.data(), buffer.size(), &found);
  if (rc != 0) throw SystemError("looking up group " + name, rc);
  if (found == nullptr) {
    throw InputError("socket.group \"" + name + "\" does not exist; create it (groupadd " + name +
                     ") or set socket.group = \"\"");
  }
  return found->gr_gid;
}

}  // namespace

void check_socket_directory(const std::string& directory) {
  struct stat st {};
  if (::lstat(directory.c_str(), &st) != 0) {
    if (errno != ENOENT) throw SystemError("stat " + directory, errno);
    if (::mkdir(directory.c_str(), 0750) != 0 && errno != EEXIST) {
      throw SystemError("creating the socket directory " + directory, errno);
    }
    if (::lstat(directory.c_str(), &st) != 0) throw SystemError("stat " + directory, errno);
  }
  if (!S_ISDIR(st.st_mode)) {
    throw InputError("socket directory " + directory +
                     " is not a directory (a symlink or a file); remove it or choose "
                     "another socket.path");
  }
  if (st.st_uid != ::geteuid()) {
    throw InputError("socket directory " + directory + " is owned by uid " + std::to_string(st.st_uid) +
                     ", not by gyrod's uid " + std::to_string(::geteuid()) + "; chown it to gyrod's user " +
                     "(systemd's RuntimeDirectory=gyrod does)");
  }
  if ((st.st_mode & 0027u) != 0) {
    throw InputError("socket directory " + directory + " has mode " + octal_mode(st.st_mode) +
                     ": writable by its group or accessible to others; chmod 0750 it "
                     "(systemd: RuntimeDirectoryMode=0750)");
  }
}

SocketListener::SocketListener(const config::SocketConfig& config) : path_(config.path) {
  const auto slash = path_.rfind('/');
  const std::string directory = slash == 0 ? "/" : path_.substr(0, slash);
  check_socket_directory(directory);
  const sockaddr_un address = address_of(path_);
  std::optional<gid_t> gid;
  if (!config.group.empty()) {
    gid = group_id(config.group);
    // Members of socket.group must be able to reach the socket through its directory
    // (0750): the directory gets the group too.
    if (::chown(directory.c_str(), static_cast<uid_t>(-1), *gid) != 0) {
      throw SystemError("chown " + directory + " to group " + config.group + " (is gyrod's user in that group?)",
                        errno);
    }
  }

  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      throw InputError(path_ + " exists and is not a socket; remove it or choose another socket.path");
    }
    if (someone_listens(path_)) {
      throw InputError("another gyrod is already listening on " + path_ +
                       "; stop it first or choose another "
                       "socket.path");
    }
    log::notice("removing stale socket %s (left by an earlier run)", path_.c_str());
    if (::unlink(path_.c_str()) != 0) throw SystemError("removing stale socket " + path_, errno);
  }

  fd_ = capture::UniqueFd(::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd_) throw SystemError("socket(AF_UNIX)", errno);
  // The socket file appears with mode 0600 whatever the umask; the final mode is set
  // below. The directory check above keeps others out of the short window in between.
  const mode_t old_umask = ::umask(0177);
  const int bound = ::bind(fd_.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address);
  const int bind_errno = errno;
  ::umask(old_umask);
  if (bound != 0) throw SystemError("bind " + path_, bind_errno);
  if (::lstat(path_.c_str(), &st) == 0) {
    device_ = st.st_dev;
    inode_ = st.st_ino;
  }
  if (gid && ::chown(path_.c_str(), static_cast<uid_t>(-1), *gid) != 0) {
    throw SystemError("chown " + path_ + " to group " + config.group + " (is gyrod's user in that group?)", errno);
  }
  if (::chmod(path_.c_str(), static_cast<mode_t>(config.mode)) != 0) throw SystemError("chmod " + path_, errno);
  if (::listen(fd_.get(), 64) != 0) throw SystemError("listen " + path_, errno);
  log::info("listening on %s (mode %s%s%s)", path_.c_str(), octal_mode(config.mode).c_str(),
            config.group.empty() ? "" : ", group ", config.group.c_str());
}

SocketListener::~SocketListener() {
  struct stat st {};
  // Remove the socket file only if it is still ours (not one a successor created).
  if (inode_ != 0 && ::lstat(path_.c_str(), &st) == 0 && st.st_dev == device_ && st.st_ino == inode_) {
    ::unlink(path_.c_str());
  }
}

}  // namespace gyrod::daemon
