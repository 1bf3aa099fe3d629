#include "link/serial_port.hpp"

#include <algorithm>
#include <cerrno>

#include <fcntl.h>
#include <sys/ioctl.h>

#include "core/error.hpp"

namespace gyrod::link {

namespace {

struct BaudSpeed {
  int baud;
  speed_t speed;
};
constexpr BaudSpeed kSpeeds[] = {{1200, B1200},   {2400, B2400},   {4800, B4800},     {9600, B9600},    {19200, B19200},
                                 {38400, B38400}, {57600, B57600}, {115200, B115200}, {230400, B230400}};

bool lost_errno(int e) {
  return e != EAGAIN && e != EWOULDBLOCK && e != EINTR;
}

int remaining_ms(Deadline deadline) {
  const auto left = deadline - Clock::now();
  if (left <= Clock::duration::zero()) return 0;
  // Round up: a 0.4 ms remainder must still wait, not spin.
  return static_cast<int>(std::min<long long>(std::chrono::ceil<std::chrono::milliseconds>(left).count(), 60000));
}

}  // namespace

std::optional<speed_t> termios_speed(int baud) {
  for (const auto& s : kSpeeds) {
    if (s.baud == baud) return s.speed;
  }
  return std::nullopt;
}

SerialPort::SerialPort(SerialIo& io, std::string path, int baud) : io_(io), path_(std::move(path)) {
  const auto speed = termios_speed(baud);
  if (!speed) {
    throw InputError("total_station.baud: " + std::to_string(baud) +
                     " is not a serial baud rate; use the instrument's, e.g. 9600, 19200, 38400 or 115200");
  }
  fd_ = io_.open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw SystemError("open " + path_, errno);
  try {
    if (io_.ioctl(fd_, TIOCEXCL) != 0) throw SystemError("TIOCEXCL on " + path_, errno);
    termios t{};
    if (io_.tcgetattr(fd_, &t) != 0) throw SystemError("tcgetattr on " + path_ + " (is it a serial port?)", errno);
    ::cfmakeraw(&t);  // no echo, no line editing, no CR/NL translation, 8 bits
    t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
    t.c_cflag |= CS8 | CLOCAL | CREAD;  // CLOCAL: no modem lines (USB adapters, Bluetooth)
    t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
    // VMIN 1 with O_NONBLOCK: an empty read is EAGAIN, and 0 bytes means a hang-up
    // (with VMIN 0 the kernel returns 0 for "nothing yet" as well).
    t.c_cc[VMIN] = 1;
    t.c_cc[VTIME] = 0;
    ::cfsetispeed(&t, *speed);
    ::cfsetospeed(&t, *speed);
    if (io_.tcsetattr(fd_, TCSANOW, &t) != 0) throw SystemError("tcsetattr on " + path_, errno);
    termios granted{};
    if (io_.tcgetattr(fd_, &granted) != 0) throw SystemError("tcgetattr on " + path_, errno);
    if (::cfgetospeed(&granted) != *speed) {
      throw InputError(path_ + " does not take " + std::to_string(baud) +
                       " baud (the driver kept another rate); set total_station.baud to a rate the adapter has");
    }
    if (io_.tcflush(fd_, TCIOFLUSH) != 0) throw SystemError("tcflush on " + path_, errno);
  } catch (...) {
    io_.close(fd_);
    fd_ = -1;
    throw;
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) io_.close(fd_);
}

PortResult SerialPort::wait_for(short events, Deadline deadline) {
  for (;;) {
    pollfd p{fd_, events, 0};
    const int n = io_.poll(&p, 1, remaining_ms(deadline));
    if (n < 0) {
      if (errno == EINTR) continue;
      return {PortStatus::lost, 0, errno, "poll"};
    }
    if (n == 0) {
      if (Clock::now() >= deadline) return {PortStatus::timeout, 0, 0, ""};
      continue;
    }
    if ((p.revents & POLLNVAL) != 0) return {PortStatus::lost, 0, EBADF, "POLLNVAL"};
    if ((p.revents & events) != 0) return {PortStatus::ok, 0, 0, ""};  // read first: data may precede a hang-up
    if ((p.revents & POLLERR) != 0) return {PortStatus::lost, 0, 0, "POLLERR"};
    if ((p.revents & POLLHUP) != 0) return {PortStatus::lost, 0, 0, "POLLHUP"};
  }
}

PortResult SerialPort::write_all(std::string_view bytes, Deadline deadline) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = io_.write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && lost_errno(errno)) return {PortStatus::lost, done, errno, "write"};
    PortResult w = wait_for(POLLOUT, deadline);  // EAGAIN (or a 0-byte write): the output queue is full
    if (w.status != PortStatus::ok) {
      w.bytes = done;
      return w;
    }
  }
  return {PortStatus::ok, done, 0, ""};
}

PortResult SerialPort::read_some(char* buffer, std::size_t capacity, Deadline deadline) {
  for (;;) {
    const ssize_t n = io_.read(fd_, buffer, capacity);
    if (n > 0) return {PortStatus::ok, static_cast<std::size_t>(n), 0, ""};
    if (n == 0) return {PortStatus::lost, 0, 0, "end of file (hung up)"};
    if (errno == EINTR) continue;
    if (lost_errno(errno)) return {PortStatus::lost, 0, errno, "read"};
    const PortResult w = wait_for(POLLIN, deadline);
    if (w.status != PortStatus::ok) return w;
  }
}

PortResult SerialPort::discard_input() {
  char scratch[256];
  std::size_t dropped = 0;
  for (;;) {
    const ssize_t n = io_.read(fd_, scratch, sizeof scratch);
    if (n > 0) {
      dropped += static_cast<std::size_t>(n);
      continue;
    }
    if (n == 0) return {PortStatus::lost, dropped, 0, "end of file (hung up)"};
    if (errno == EINTR) continue;
    if (lost_errno(errno)) return {PortStatus::lost, dropped, errno, "read"};
    return {PortStatus::ok, dropped, 0, ""};
  }
}

}  // namespace gyrod::link
