#pragma once
// The real backend of the syscall seam: the kernel's open, close, ioctl, mmap, munmap, poll.

#include "capture/device_io.hpp"

namespace gyrod::capture {

class KernelDeviceIo final : public DeviceIo {
 public:
  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* argument) override;
  void* mmap(void* address, std::size_t length, int protection, int flags, int fd, off_t offset) override;
  int munmap(void* address, std::size_t length) override;
  int poll(pollfd* fds, nfds_t count, int timeout_ms) override;
  [[nodiscard]] std::string describe() const override { return "kernel V4L2"; }
};

}  // namespace gyrod::capture
