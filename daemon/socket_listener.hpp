#pragma once
// The listening Unix socket, made the careful way (as chrony does for its command
// socket): the socket's directory must be a real directory (not a symlink) owned by
// gyrod's user and not writable or accessible by others, or gyrod refuses to start;
// a missing directory is created with mode 0750. A stale socket file left by a crash
// is replaced; a live one (another gyrod answering) is an error. The socket gets the
// configured mode and group, and is removed again when the listener goes away.

#include <string>

#include <sys/types.h>

#include "capture/unique_fd.hpp"
#include "config/config.hpp"

namespace gyrod::daemon {

class SocketListener {
 public:
  /// Throws SystemError (a failed call, with errno) or InputError (a directory or
  /// group that is not as it must be, with the fix).
  explicit SocketListener(const config::SocketConfig& config);
  ~SocketListener();
  SocketListener(const SocketListener&) = delete;
  SocketListener& operator=(const SocketListener&) = delete;

  [[nodiscard]] int fd() const { return fd_.get(); }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
  capture::UniqueFd fd_;
  dev_t device_ = 0;  ///< the socket file we created, so we only ever unlink our own
  ino_t inode_ = 0;
};

/// Checks `directory` as described above; creates it (0750) if missing. Throws InputError.
void check_socket_directory(const std::string& directory);

}  // namespace gyrod::daemon
