#include "capture/kernel_device_io.hpp"

#include <cerrno>

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

namespace gyrod::capture {

int xioctl(DeviceIo& io, int fd, unsigned long request, void* argument) {
  int result = 0;
  do {
    result = io.ioctl(fd, request, argument);
  } while (result == -1 && errno == EINTR);
  return result;
}

int KernelDeviceIo::open(const char* path, int flags) {
  return ::open(path, flags);
}

int KernelDeviceIo::close(int fd) {
  return ::close(fd);
}

int KernelDeviceIo::ioctl(int fd, unsigned long request, void* argument) {
  return ::ioctl(fd, request, argument);
}

void* KernelDeviceIo::mmap(void* address, std::size_t length, int protection, int flags, int fd, off_t offset) {
  return ::mmap(address, length, protection, flags, fd, offset);
}

int KernelDeviceIo::munmap(void* address, std::size_t length) {
  return ::munmap(address, length);
}

int KernelDeviceIo::poll(pollfd* fds, nfds_t count, int timeout_ms) {
  return ::poll(fds, count, timeout_ms);
}

}  // namespace gyrod::capture
