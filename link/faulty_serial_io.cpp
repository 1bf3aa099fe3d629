#include "link/faulty_serial_io.hpp"

#include <cerrno>

namespace gyrod::link {

FaultySerialIo::FaultySerialIo(SerialIo& inner, SerialFaults faults)
    : inner_(inner), faults_(faults), random_(faults.seed) {}

bool FaultySerialIo::draw(double probability) {
  if (probability <= 0.0) return false;
  const std::lock_guard lock(mutex_);
  const bool hit = std::uniform_real_distribution<double>(0.0, 1.0)(random_) < probability;
  if (hit) injected_.fetch_add(1);
  return hit;
}

int FaultySerialIo::open(const char* path, int flags) {
  if (faults_.open_errno != 0) {
    injected_.fetch_add(1);
    errno = faults_.open_errno;
    return -1;
  }
  return inner_.open(path, flags);
}

int FaultySerialIo::close(int fd) {
  return inner_.close(fd);
}

ssize_t FaultySerialIo::read(int fd, void* buffer, std::size_t count) {
  if (draw(faults_.eintr)) {
    errno = EINTR;
    return -1;
  }
  if (draw(faults_.eagain)) {
    errno = EAGAIN;
    return -1;
  }
  if (count > 1 && draw(faults_.short_io)) count = 1;
  return inner_.read(fd, buffer, count);
}

ssize_t FaultySerialIo::write(int fd, const void* buffer, std::size_t count) {
  if (draw(faults_.eintr)) {
    errno = EINTR;
    return -1;
  }
  if (draw(faults_.write_eio)) {
    errno = EIO;
    return -1;
  }
  if (draw(faults_.eagain)) {
    errno = EAGAIN;
    return -1;
  }
  if (count > 1 && draw(faults_.short_io)) count = 1;
  return inner_.write(fd, buffer, count);
}

int FaultySerialIo::poll(pollfd* fds, nfds_t count, int timeout_ms) {
  if (draw(faults_.eintr)) {
    errno = EINTR;
    return -1;
  }
  return inner_.poll(fds, count, timeout_ms);
}

int FaultySerialIo::tcgetattr(int fd, termios* attributes) {
  const int r = inner_.tcgetattr(fd, attributes);
  if (r == 0 && faults_.keep_baud) {
    ::cfsetispeed(attributes, B9600);
    ::cfsetospeed(attributes, B9600);
  }
  return r;
}

int FaultySerialIo::tcsetattr(int fd, int when, const termios* attributes) {
  if (faults_.tcsetattr_errno != 0) {
    injected_.fetch_add(1);
    errno = faults_.tcsetattr_errno;
    return -1;
  }
  return inner_.tcsetattr(fd, when, attributes);
}

int FaultySerialIo::tcflush(int fd, int queue) {
  return inner_.tcflush(fd, queue);
}

int FaultySerialIo::ioctl(int fd, unsigned long request) {
  return inner_.ioctl(fd, request);
}

std::string FaultySerialIo::describe() const {
  return "faults over " + inner_.describe();
}

}  // namespace gyrod::link
