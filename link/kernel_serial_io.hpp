#pragma once
// The kernel behind the serial-port seam: each call is the system call of that name.

#include "link/serial_io.hpp"

namespace gyrod::link {

class KernelSerialIo final : public SerialIo {
 public:
  int open(const char* path, int flags) override;
  int close(int fd) override;
  ssize_t read(int fd, void* buffer, std::size_t count) override;
  ssize_t write(int fd, const void* buffer, std::size_t count) override;
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override;
  int tcgetattr(int fd, termios* attributes) override;
  int tcsetattr(int fd, int when, const termios* attributes) override;
  int tcflush(int fd, int queue) override;
  int ioctl(int fd, unsigned long request) override;
  [[nodiscard]] std::string describe() const override { return "kernel"; }
};

}  // namespace gyrod::link
