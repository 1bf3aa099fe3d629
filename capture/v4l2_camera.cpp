#include "capture/v4l2_camera.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <numeric>

#include <fcntl.h>
#include <sys/mman.h>

#include "core/error.hpp"

namespace gyrod::capture {

namespace {

const char* field_name(std::uint32_t field) {
  switch (field) {
    case V4L2_FIELD_TOP:
      return "TOP (top field only)";
    case V4L2_FIELD_BOTTOM:
      return "BOTTOM (bottom field only)";
    case V4L2_FIELD_INTERLACED:
      return "INTERLACED";
    case V4L2_FIELD_SEQ_TB:
      return "SEQ_TB";
    case V4L2_FIELD_SEQ_BT:
      return "SEQ_BT";
    case V4L2_FIELD_ALTERNATE:
      return "ALTERNATE";
    case V4L2_FIELD_INTERLACED_TB:
      return "INTERLACED_TB";
    case V4L2_FIELD_INTERLACED_BT:
      return "INTERLACED_BT";
    default:
      return "unknown";
  }
}

[[noreturn]] void fail(const std::string& path, const char* what, int error) {
  throw SystemError(path + ": " + what + " failed: " + std::strerror(error), error);
}

std::string list(const std::vector<std::uint32_t>& fourccs) {
  std::string s;
  for (const auto f : fourccs) s += (s.empty() ? "" : ", ") + fourcc_string(f);
  return s.empty() ? "nothing" : s;
}

}  // namespace

V4l2Camera::V4l2Camera(DeviceIo& io, const std::string& path, LogSink log) : io_(io), log_(std::move(log)) {
  identity_.path = path;
  fd_ = io_.open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail(path, "open", errno);
  v4l2_capability cap{};
  if (xioctl(io_, fd_, VIDIOC_QUERYCAP, &cap) != 0) {
    const int e = errno;
    io_.close(fd_);
    fd_ = -1;
    fail(path, "VIDIOC_QUERYCAP", e);
  }
  identity_.driver = reinterpret_cast<const char*>(cap.driver);
  identity_.card = reinterpret_cast<const char*>(cap.card);
  identity_.bus_info = reinterpret_cast<const char*>(cap.bus_info);
  identity_.version = cap.version;
  identity_.device_caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  const std::uint32_t needed = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  if ((identity_.device_caps & needed) != needed) {
    io_.close(fd_);
    fd_ = -1;
    throw InputError(path + " ('" + identity_.card + "', driver " + identity_.driver +
                     ") is not a streaming video-capture device: [source] must name the camera's capture node, "
                     "e.g. /dev/v4l/by-id/...-video-index0");
  }
  logf(log_, LogLevel::info, "opened %s: '%s', driver %s %u.%u.%u, bus %s", path.c_str(), identity_.card.c_str(),
       identity_.driver.c_str(), (cap.version >> 16) & 0xFF, (cap.version >> 8) & 0xFF, cap.version & 0xFF,
       identity_.bus_info.c_str());
}

V4l2Camera::~V4l2Camera() {
  stop_streaming();
  if (buffers_) {
    buffers_.reset();  // munmap while the fd is still open
    v4l2_requestbuffers req{};
    req.count = 0;
    req.type = kCaptureType;
    req.memory = V4L2_MEMORY_MMAP;
    xioctl(io_, fd_, VIDIOC_REQBUFS, &req);
  }
  if (fd_ >= 0) io_.close(fd_);
}

GrantedFormat V4l2Camera::negotiate(const CameraConfig& config) {
  const std::string& path = identity_.path;
  GrantedFormat granted;
  for (std::uint32_t index = 0; index < 64; ++index) {
    v4l2_fmtdesc desc{};
    desc.index = index;
    desc.type = kCaptureType;
    if (xioctl(io_, fd_, VIDIOC_ENUM_FMT, &desc) != 0) break;
    granted.offered.push_back(desc.pixelformat);
  }
  logf(log_, LogLevel::info, "%s offers %s", path.c_str(), list(granted.offered).c_str());

  std::uint32_t chosen = 0;
  const PixelFormat preference[] = {PixelFormat::grey, PixelFormat::yuyv, PixelFormat::mjpeg};
  for (const PixelFormat want : preference) {
    if (config.format && *config.format != want) continue;
    for (const auto f : granted.offered) {
      if (chosen == 0 && pixel_format_from_fourcc(f) == want) chosen = f;
    }
  }
  if (chosen == 0) {
    if (config.format) {
      throw InputError("[camera] format = \"" + std::string(to_string(*config.format)) + "\": " + path + " ('" +
                       identity_.card + "') offers " + list(granted.offered) +
                       "; choose one of grey, yuyv, mjpeg that it offers");
    }
    throw InputError(path + " ('" + identity_.card + "') offers " + list(granted.offered) +
                     ", none of which gyrod decodes (GREY, YUYV, MJPEG)");
  }

  v4l2_format fmt{};
  fmt.type = kCaptureType;
  if (xioctl(io_, fd_, VIDIOC_G_FMT, &fmt) != 0) fail(path, "VIDIOC_G_FMT", errno);
  if (config.width_px != 0) {
    fmt.fmt.pix.width = config.width_px;
    fmt.fmt.pix.height = config.height_px;
  }
  fmt.fmt.pix.pixelformat = chosen;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  fmt.fmt.pix.bytesperline = 0;  // the driver's choice
  if (xioctl(io_, fd_, VIDIOC_S_FMT, &fmt) != 0) {
    const int e = errno;
    if (e == EBUSY) {
      throw SystemError(path + ": VIDIOC_S_FMT: device busy (is another program streaming from it?)", e);
    }
    fail(path, "VIDIOC_S_FMT", e);
  }
  const auto& pix = fmt.fmt.pix;
  if (pix.field != V4L2_FIELD_NONE && pix.field != V4L2_FIELD_ANY) {
    // Two fields are two instants: the pointer would be combed and its time ambiguous.
    throw InputError(path + ": the driver delivers interlaced frames (field order " + std::to_string(pix.field) + ", " +
                     field_name(pix.field) +
                     "); gyrod needs progressive frames: choose a progressive format, size or frame rate in "
                     "[camera] (list them with v4l2-ctl -d " +
                     path + " --list-formats-ext) or use a progressive camera");
  }
  const auto kind = pixel_format_from_fourcc(pix.pixelformat);
  if (!kind || pix.pixelformat != chosen) {
    throw InputError(path + ": asked for " + fourcc_string(chosen) + ", the driver granted " +
                     fourcc_string(pix.pixelformat));
  }
  FrameFormat& f = granted.format;
  f.pixel_format = *kind;
  f.fourcc = pix.pixelformat;
  f.width_px = pix.width;
  f.height_px = pix.height;
  f.bytes_per_line = *kind == PixelFormat::mjpeg ? 0 : std::max(pix.bytesperline, pix.width * bytes_per_pixel(*kind));
  f.size_image = pix.sizeimage;
  if (f.width_px == 0 || f.height_px == 0) throw InputError(path + ": the driver granted an empty frame size");
  if (*kind != PixelFormat::mjpeg) {
    f.size_image = std::max(f.size_image, f.bytes_per_line * f.height_px);
  } else if (f.size_image == 0) {
    f.size_image = packed_format(*kind, f.width_px, f.height_px).size_image;
  }
  if (config.width_px != 0 && (f.width_px != config.width_px || f.height_px != config.height_px)) {
    logf(log_, LogLevel::warning, "%s: asked for %ux%u, the driver granted %ux%u", path.c_str(), config.width_px,
         config.height_px, f.width_px, f.height_px);
  }

  v4l2_streamparm parm{};
  parm.type = kCaptureType;
  const bool have_parm = xioctl(io_, fd_, VIDIOC_G_PARM, &parm) == 0;
  if (config.fps > 0.0) {
    if (have_parm && (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0) {
      auto numerator = 1000U;
      auto denominator = static_cast<std::uint32_t>(std::lround(config.fps * 1000.0));
      const std::uint32_t g = std::gcd(numerator, denominator);
      parm.parm.capture.timeperframe.numerator = numerator / g;
      parm.parm.capture.timeperframe.denominator = denominator / g;
      if (xioctl(io_, fd_, VIDIOC_S_PARM, &parm) != 0) {
        logf(log_, LogLevel::warning, "%s: VIDIOC_S_PARM (%.3g fps) failed: %s", path.c_str(), config.fps,
             std::strerror(errno));
      }
    } else {
      logf(log_, LogLevel::warning, "%s: the driver cannot set the frame rate; %.3g fps not applied", path.c_str(),
           config.fps);
    }
  }
  parm = {};
  parm.type = kCaptureType;
  if (xioctl(io_, fd_, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator != 0) {
    granted.fps =
        static_cast<double>(parm.parm.capture.timeperframe.denominator) / parm.parm.capture.timeperframe.numerator;
  }
  if (config.fps > 0.0 && granted.fps > 0.0 && std::abs(granted.fps - config.fps) > 0.01 * config.fps) {
    logf(log_, LogLevel::warning, "%s: asked for %.3g fps, the driver granted %.3g fps", path.c_str(), config.fps,
         granted.fps);
  }
  logf(log_, LogLevel::info, "%s: streaming %s %ux%u (bytesperline %u, sizeimage %u) at %.3g fps", path.c_str(),
       fourcc_string(f.fourcc).c_str(), f.width_px, f.height_px, f.bytes_per_line, f.size_image, granted.fps);
  format_ = f;
  return granted;
}

void V4l2Camera::start_streaming(std::uint32_t buffer_count, std::uint32_t max_buffers, std::uint64_t generation) {
  const std::string& path = identity_.path;
  v4l2_requestbuffers req{};
  req.count = buffer_count;
  req.type = kCaptureType;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(io_, fd_, VIDIOC_REQBUFS, &req) != 0) fail(path, "VIDIOC_REQBUFS", errno);
  if (req.count < 2) throw SystemError(path + ": the driver granted only " + std::to_string(req.count) + " buffers", 0);
  if (req.count != buffer_count) {
    logf(log_, LogLevel::notice, "%s: asked for %u buffers, the driver granted %u", path.c_str(), buffer_count,
         req.count);
  }
  const std::uint32_t used = std::min(req.count, max_buffers);
  if (used < req.count) {
    logf(log_, LogLevel::notice, "%s: using %u of the %u buffers granted (gyrod handles at most %u)", path.c_str(),
         used, req.count, max_buffers);
  }
  buffers_ = std::make_unique<MappedBuffers>(io_, generation);
  for (std::uint32_t i = 0; i < used; ++i) {
    v4l2_buffer buf{};
    buf.index = i;
    buf.type = kCaptureType;
    buf.memory = V4L2_MEMORY_MMAP;
    if (xioctl(io_, fd_, VIDIOC_QUERYBUF, &buf) != 0) fail(path, "VIDIOC_QUERYBUF", errno);
    void* address = io_.mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
    if (address == MAP_FAILED) fail(path, "mmap", errno);
    buffers_->add(address, buf.length);
  }
  for (std::uint32_t i = 0; i < used; ++i) {
    if (const int e = queue(i); e != 0) fail(path, "VIDIOC_QBUF", e);
  }
  std::uint32_t type = kCaptureType;
  if (xioctl(io_, fd_, VIDIOC_STREAMON, &type) != 0) fail(path, "VIDIOC_STREAMON", errno);
  streaming_ = true;
}

int V4l2Camera::dequeue(v4l2_buffer& buffer) {
  std::memset(&buffer, 0, sizeof buffer);
  buffer.type = kCaptureType;
  buffer.memory = V4L2_MEMORY_MMAP;
  return xioctl(io_, fd_, VIDIOC_DQBUF, &buffer) == 0 ? 0 : errno;
}

int V4l2Camera::queue(std::uint32_t index) {
  v4l2_buffer buf{};
  buf.index = index;
  buf.type = kCaptureType;
  buf.memory = V4L2_MEMORY_MMAP;
  return xioctl(io_, fd_, VIDIOC_QBUF, &buf) == 0 ? 0 : errno;
}

void V4l2Camera::stop_streaming() noexcept {
  if (!streaming_ || fd_ < 0) return;
  std::uint32_t type = kCaptureType;
  xioctl(io_, fd_, VIDIOC_STREAMOFF, &type);  // fails with ENODEV after an unplug: nothing to stop then
  streaming_ = false;
}

}  // namespace gyrod::capture
