#pragma once
// One open serial port, set up for GeoCOM: raw 8N1, no flow control (GeoCOM uses none),
// the configured baud rate, exclusive use (TIOCEXCL: a second program opening it, say
// ModemManager probing, gets EBUSY). Reads and writes wait in poll() against a
// deadline; a port that hangs up (a USB-serial adapter unplugged, a Bluetooth link out
// of range, a pty whose master closed) is reported as `lost`, never as a hang.
//
// Why termios and not libserialport: the port needs a dozen lines of termios, and the
// seam must speak the kernel's calls and errno so that a fake can answer with the same
// calls and errors; libserialport would put its own return codes (and its own port
// enumeration, which /dev/serial/by-id already gives) between gyrod and the kernel.

#include <chrono>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "link/serial_io.hpp"

namespace gyrod::link {

using Clock = std::chrono::steady_clock;
using Deadline = Clock::time_point;

enum class PortStatus { ok, timeout, lost };

struct PortResult {
  PortStatus status = PortStatus::ok;
  std::size_t bytes = 0;  ///< moved (ok), dropped (discard_input)
  int error_number = 0;   ///< lost: the call's errno; 0 for a hang-up (POLLHUP, end of file)
  const char* what = "";  ///< lost: the call or event that said so ("read", "POLLHUP", ...)
};

/// The baud rates gyrod accepts (those termios has, 1200 to 230400); nullopt for others.
[[nodiscard]] std::optional<speed_t> termios_speed(int baud);

class SerialPort {
 public:
  /// Opens `path` and sets it up. Throws SystemError with the call and errno (ENOENT: not
  /// plugged in, EACCES: not in group dialout, EBUSY: another program has it, ENOTTY: not
  /// a serial port) or InputError for a baud rate termios does not have.
  SerialPort(SerialIo& io, std::string path, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Writes every byte (short writes and EAGAIN are waited out) unless the deadline passes
  /// or the port is lost.
  PortResult write_all(std::string_view bytes, Deadline deadline);
  /// Waits until bytes arrive (returns what is there, up to `capacity`), the deadline
  /// passes (timeout) or the port is lost.
  PortResult read_some(char* buffer, std::size_t capacity, Deadline deadline);
  /// Reads and drops what has arrived (a late reply to a request that timed out); never
  /// waits. `bytes` is how many were dropped.
  PortResult discard_input();

  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  /// Waits for `events` on the port; ok, timeout or lost (POLLERR, POLLNVAL, a POLLHUP
  /// without data).
  PortResult wait_for(short events, Deadline deadline);

  SerialIo& io_;
  std::string path_;
  int fd_ = -1;
};

}  // namespace gyrod::link
