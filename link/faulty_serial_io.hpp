#pragma once
// A SerialIo that passes every call to another one (the kernel, in practice) and injects
// the errors a real tty can give, with the kernel's errno: EINTR on any call, EAGAIN on
// reads and writes, short reads and writes, EIO on writes, an open that fails, a
// tcsetattr that refuses or a driver that keeps another baud rate. Tests reach the
// port's error paths through it; the simulated station cannot produce most of these.

#include <atomic>
#include <mutex>
#include <random>

#include "link/serial_io.hpp"

namespace gyrod::link {

struct SerialFaults {
  double eintr = 0.0;       ///< probability that a call fails with EINTR first
  double eagain = 0.0;      ///< probability that a read or write says EAGAIN
  double short_io = 0.0;    ///< probability that a read or write moves a single byte
  double write_eio = 0.0;   ///< probability that a write fails with EIO
  int open_errno = 0;       ///< open fails with this errno (0: passes)
  int tcsetattr_errno = 0;  ///< tcsetattr fails with this errno (0: passes)
  bool keep_baud = false;   ///< tcsetattr "succeeds" but the speed read back stays B9600
  std::uint64_t seed = 1;
};

class FaultySerialIo final : public SerialIo {
 public:
  FaultySerialIo(SerialIo& inner, SerialFaults faults);

  int open(const char* path, int flags) override;
  int close(int fd) override;
  ssize_t read(int fd, void* buffer, std::size_t count) override;
  ssize_t write(int fd, const void* buffer, std::size_t count) override;
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override;
  int tcgetattr(int fd, termios* attributes) override;
  int tcsetattr(int fd, int when, const termios* attributes) override;
  int tcflush(int fd, int queue) override;
  int ioctl(int fd, unsigned long request) override;
  [[nodiscard]] std::string describe() const override;

  /// Faults injected so far.
  [[nodiscard]] std::uint64_t injected() const { return injected_.load(); }

 private:
  bool draw(double probability);

  SerialIo& inner_;
  SerialFaults faults_;
  std::mutex mutex_;
  std::mt19937_64 random_;
  std::atomic<std::uint64_t> injected_{0};
};

}  // namespace gyrod::link
