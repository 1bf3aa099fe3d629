#include "link/kernel_serial_io.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <unistd.h>

namespace gyrod::link {

int KernelSerialIo::open(const char* path, int flags) {
  return ::open(path, flags);
}

int KernelSerialIo::close(int fd) {
  return ::close(fd);
}

ssize_t KernelSerialIo::read(int fd, void* buffer, std::size_t count) {
  return ::read(fd, buffer, count);
}

ssize_t KernelSerialIo::write(int fd, const void* buffer, std::size_t count) {
  return ::write(fd, buffer, count);
}

int KernelSerialIo::poll(pollfd* fds, nfds_t count, int timeout_ms) {
  return ::poll(fds, count, timeout_ms);
}

int KernelSerialIo::tcgetattr(int fd, termios* attributes) {
  return ::tcgetattr(fd, attributes);
}

int KernelSerialIo::tcsetattr(int fd, int when, const termios* attributes) {
  return ::tcsetattr(fd, when, attributes);
}

int KernelSerialIo::tcflush(int fd, int queue) {
  return ::tcflush(fd, queue);
}

int KernelSerialIo::ioctl(int fd, unsigned long request) {
  return ::ioctl(fd, request);
}

}  // namespace gyrod::link
