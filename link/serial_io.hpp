#pragma once
// The serial-port seam (LESSONS.md: one seam per kernel interface; capture/device_io.hpp
// is the V4L2 one): every call the link makes on a tty goes through SerialIo.
// KernelSerialIo is the kernel; FaultySerialIo wraps another SerialIo and injects the
// kernel's errors (EINTR, EAGAIN, short reads and writes, EIO, a refused baud rate) so
// that tests reach every error path, and the simulated total station is a real pty
// behind the kernel one. All keep the kernel's convention: -1 and errno.

#include <cstddef>
#include <string>

#include <poll.h>
#include <sys/types.h>
#include <termios.h>

namespace gyrod::link {

class SerialIo {
 public:
  SerialIo() = default;
  SerialIo(const SerialIo&) = delete;
  SerialIo& operator=(const SerialIo&) = delete;
  virtual ~SerialIo() = default;

  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual ssize_t read(int fd, void* buffer, std::size_t count) = 0;
  virtual ssize_t write(int fd, const void* buffer, std::size_t count) = 0;
  virtual int poll(pollfd* fds, nfds_t count, int timeout_ms) = 0;
  virtual int tcgetattr(int fd, termios* attributes) = 0;
  virtual int tcsetattr(int fd, int when, const termios* attributes) = 0;
  virtual int tcflush(int fd, int queue) = 0;
  /// TIOCEXCL (exclusive use, as gpsd and minicom take it) and nothing else today.
  virtual int ioctl(int fd, unsigned long request) = 0;

  /// One line for logs: "kernel", or what a wrapper injects.
  [[nodiscard]] virtual std::string describe() const = 0;
};

}  // namespace gyrod::link
