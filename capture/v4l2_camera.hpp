#pragma once
// One open V4L2 capture device, through the syscall seam: open by path or stable name
// (/dev/v4l/by-id/...), QUERYCAP, format and frame-rate negotiation reporting what
// the driver granted, control locking, and mmap streaming (REQBUFS, QUERYBUF, mmap,
// QBUF, STREAMON/OFF, DQBUF). Setup failures throw (SystemError with errno, InputError
// when the device cannot do what [camera] asks); per-frame calls return errno values.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "capture/camera_config.hpp"
#include "capture/camera_controls.hpp"
#include "capture/device_io.hpp"
#include "capture/log.hpp"
#include "capture/mapped_buffers.hpp"
#include "capture/pixel_format.hpp"

namespace gyrod::capture {

struct CameraIdentity {
  std::string path;
  std::string driver;
  std::string card;
  std::string bus_info;
  std::uint32_t version = 0;
  std::uint32_t device_caps = 0;
};

struct GrantedFormat {
  FrameFormat format;
  double fps = 0.0;                    ///< from VIDIOC_G_PARM; 0 if the driver does not say
  std::vector<std::uint32_t> offered;  ///< fourccs from VIDIOC_ENUM_FMT
};

class V4l2Camera {
 public:
  /// Opens `path` (O_RDWR | O_NONBLOCK | O_CLOEXEC) and checks it is a streaming
  /// video-capture device. SystemError if it cannot be opened or queried (ENOENT while
  /// unplugged), InputError if it is some other kind of device.
  V4l2Camera(DeviceIo& io, const std::string& path, LogSink log);
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;
  /// STREAMOFF, unmaps buffers it still owns (and frees them), closes the fd.
  ~V4l2Camera();

  [[nodiscard]] const CameraIdentity& identity() const { return identity_; }
  [[nodiscard]] int fd() const { return fd_; }

  /// ENUM_FMT, S_FMT (pixel format and size), S_PARM (frame rate); logs and returns
  /// what the driver granted. InputError if no acceptable format is offered.
  GrantedFormat negotiate(const CameraConfig& config);

  ControlReport lock_controls(const ControlSettings& settings) {
    return capture::lock_controls(io_, fd_, settings, log_);
  }

  /// REQBUFS (mmap), QUERYBUF + mmap each, QBUF all, STREAMON. Throws SystemError.
  /// A driver may grant more buffers than asked: only the first `max_buffers` are
  /// mapped and queued, the others stay with the application, unused (V4L2 allows it).
  void start_streaming(std::uint32_t buffer_count, std::uint32_t max_buffers, std::uint64_t generation);

  [[nodiscard]] MappedBuffers& buffers() { return *buffers_; }
  /// Hands the mappings over (the processing side still holds some of them); the
  /// camera then closes without unmapping.
  std::unique_ptr<MappedBuffers> take_buffers() { return std::move(buffers_); }

  /// VIDIOC_DQBUF; 0, or the errno value (EAGAIN: nothing ready).
  int dequeue(v4l2_buffer& buffer);
  /// VIDIOC_QBUF of buffer `index`; 0 or the errno value.
  int queue(std::uint32_t index);

  void stop_streaming() noexcept;

 private:
  DeviceIo& io_;
  LogSink log_;
  int fd_ = -1;
  CameraIdentity identity_;
  FrameFormat format_;
  bool streaming_ = false;
  std::unique_ptr<MappedBuffers> buffers_;
};

}  // namespace gyrod::capture
