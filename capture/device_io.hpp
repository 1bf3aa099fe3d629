#pragma once
// The syscall seam (v4l-utils' struct v4l_fd idea): every call the capture code makes
// on a V4L2 device goes through this interface. KernelDeviceIo is the kernel;
// FakeV4l2Device implements the same calls with V4L2 semantics. Both keep the kernel's
// convention: -1 (MAP_FAILED for mmap) and errno.

#include <cstddef>
#include <cstdint>
#include <string>

#include <linux/videodev2.h>
#include <poll.h>
#include <sys/types.h>

namespace gyrod::capture {

/// The only buffer type gyrod uses: single-planar video capture.
inline constexpr std::uint32_t kCaptureType = V4L2_BUF_TYPE_VIDEO_CAPTURE;

class DeviceIo {
 public:
  DeviceIo() = default;
  DeviceIo(const DeviceIo&) = delete;
  DeviceIo& operator=(const DeviceIo&) = delete;
  virtual ~DeviceIo() = default;

  virtual int open(const char* path, int flags) = 0;
  virtual int close(int fd) = 0;
  virtual int ioctl(int fd, unsigned long request, void* argument) = 0;
  virtual void* mmap(void* address, std::size_t length, int protection, int flags, int fd, off_t offset) = 0;
  virtual int munmap(void* address, std::size_t length) = 0;
  /// Polls any mix of device fds and ordinary fds (the capture thread's wake-up eventfd).
  virtual int poll(pollfd* fds, nfds_t count, int timeout_ms) = 0;

  /// One line for logs: "kernel" or what the fake device replays.
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// ioctl through the seam, retried on EINTR (as v4l2-ctl's xioctl).
int xioctl(DeviceIo& io, int fd, unsigned long request, void* argument);

}  // namespace gyrod::capture
