#include "capture/fake_v4l2_device.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include <fcntl.h>
#include <linux/version.h>
#include <sys/eventfd.h>
#include <sys/mman.h>

#include "capture/fixed_string.hpp"
#include "capture/monotonic_clock.hpp"
#include "capture/thread_name.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

namespace {

constexpr std::uint32_t kPageBytes = 4096;
constexpr std::uint32_t kStrayIndexOffset = 7;

const char* description(PixelFormat f) {
  switch (f) {
    case PixelFormat::grey:
      return "8-bit Greyscale";
    case PixelFormat::yuyv:
      return "YUYV 4:2:2";
    case PixelFormat::mjpeg:
      return "Motion-JPEG";
  }
  return "?";
}

void drain(int event_fd) {
  std::uint64_t value = 0;
  [[maybe_unused]] const auto n = ::read(event_fd, &value, sizeof value);
}

}  // namespace

FakeV4l2Device::FakeV4l2Device(std::unique_ptr<FrameSource> source, FakeDeviceConfig config, LogSink log)
    : config_(std::move(config)),
      log_(std::move(log)),
      source_(std::move(source)),
      source_description_(source_->describe()),
      native_(source_->format()),
      fps_(source_->nominal_fps()),
      controls_(config_.controls),
      encoder_(config_.mjpeg_quality, config_.mjpeg_huffman_tables) {
  // Whatever the source read from a file: no buffer of zero or 4 GiB (mmap EINVAL for
  // ever), no frame beyond the size cap.
  validate_frame_format(native_, source_description_);
  if (config_.formats.empty()) {
    offered_.push_back(native_.pixel_format);
  } else {
    for (const auto f : config_.formats) {
      if (f != native_.pixel_format && native_.pixel_format != PixelFormat::grey) {
        throw InputError("fake device: a " + std::string(to_string(native_.pixel_format)) +
                         " source can only be offered as " + std::string(to_string(native_.pixel_format)));
      }
      if (std::find(offered_.begin(), offered_.end(), f) == offered_.end()) offered_.push_back(f);
    }
  }
  format_ = default_format();
  fault_done_.assign(config_.faults.size(), false);
  if (config_.pacing.mode == Pacing::Mode::timestamps) pacing_log_.reserve(kPacingLogSize);
  driver_ = std::thread([this] {
    name_this_thread("gyrod-fake-v4l2", log_);  // the sim and replay sources' camera
    driver_loop();
  });
}

FakeV4l2Device::~FakeV4l2Device() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  driver_.join();
}

std::string FakeV4l2Device::describe() const {
  return "fake V4L2 device " + config_.path + " replaying " + source_description_ + ", pacing " +
         config_.pacing.describe();
}

FrameFormat FakeV4l2Device::default_format() const {
  const PixelFormat f = offered_.front();
  FrameFormat out = packed_format(f, native_.width_px, native_.height_px);
  if (f == native_.pixel_format) {
    out.fourcc = native_.fourcc;
    if (f != PixelFormat::mjpeg) out.bytes_per_line = native_.bytes_per_line;
    out.size_image = std::max(out.size_image, native_.size_image);
  }
  return out;
}

bool FakeV4l2Device::offers(std::uint32_t fourcc) const {
  const auto f = pixel_format_from_fourcc(fourcc);
  return f && std::find(offered_.begin(), offered_.end(), *f) != offered_.end();
}

bool FakeV4l2Device::alive(const OpenFile& file) const {
  return connected_ && file.instance == instance_;
}

void FakeV4l2Device::notify() {
  const std::uint64_t one = 1;
  for (const auto& [fd, file] : files_) {
    [[maybe_unused]] const auto n = ::write(file.event.get(), &one, sizeof one);
  }
  changed_.notify_all();
}

// ---- open, close, mmap, munmap, poll -------------------------------------------------

int FakeV4l2Device::open(const char* path, int flags) {
  std::unique_lock lock(mutex_);
  if (!connected_ && replug_at_ && Clock::now() >= *replug_at_) do_replug();
  const std::string p(path);
  const bool ours =
      p == config_.path || std::find(config_.aliases.begin(), config_.aliases.end(), p) != config_.aliases.end();
  if (!ours || !connected_) {
    errno = ENOENT;
    return -1;
  }
  if ((flags & O_ACCMODE) != O_RDWR && (flags & O_ACCMODE) != O_RDONLY) {
    errno = EINVAL;
    return -1;
  }
  UniqueFd event(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC));
  if (!event.valid()) return -1;
  const int fd = event.get();
  OpenFile file;
  file.event = std::move(event);
  file.nonblocking = (flags & O_NONBLOCK) != 0;
  file.instance = instance_;
  files_.emplace(fd, std::move(file));
  ++stats_.opens;
  return fd;
}

int FakeV4l2Device::close(int fd) {
  std::unique_lock lock(mutex_);
  const auto it = files_.find(fd);
  if (it == files_.end()) {
    errno = EBADF;
    return -1;
  }
  if (owner_ == fd) release_queue();
  files_.erase(it);  // closes the eventfd
  notify();
  return 0;
}

void* FakeV4l2Device::mmap(void* /*address*/, std::size_t length, int protection, int flags, int fd, off_t offset) {
  std::unique_lock lock(mutex_);
  const auto it = files_.find(fd);
  if (it == files_.end()) {
    errno = EBADF;
    return MAP_FAILED;
  }
  if (!alive(it->second)) {
    errno = ENODEV;
    return MAP_FAILED;
  }
  if ((flags & MAP_SHARED) == 0 || (protection & PROT_READ) == 0) {
    errno = EINVAL;  // vb2: capture buffers must be mapped shared and readable
    return MAP_FAILED;
  }
  for (auto& b : buffers_) {
    if (b.offset == static_cast<std::uint32_t>(offset)) {
      if (length == 0 || length > b.memory->size()) break;
      void* address = b.memory->data();
      auto& m = mappings_[address];
      m.memory = b.memory;
      m.length = length;
      ++m.count;
      return address;
    }
  }
  errno = EINVAL;
  return MAP_FAILED;
}

int FakeV4l2Device::munmap(void* address, std::size_t length) {
  std::unique_lock lock(mutex_);
  const auto it = mappings_.find(address);
  if (it == mappings_.end() || it->second.length != length) {
    errno = EINVAL;
    return -1;
  }
  if (--it->second.count == 0) mappings_.erase(it);
  return 0;
}

short FakeV4l2Device::readiness(int fd, const OpenFile& file) const {
  if (!alive(file)) return POLLERR | POLLHUP | POLLPRI;
  if (owner_ >= 0 && owner_ != fd) return POLLERR;
  if (!streaming_ || queue_error_) return POLLERR;
  if (stray_pending_ || last_dequeued_ || !done_.empty()) return POLLIN | POLLRDNORM;
  if (waiting_for_buffers_) return POLLERR;  // streaming but nothing ever queued
  return 0;
}

int FakeV4l2Device::poll(pollfd* fds, nfds_t count, int timeout_ms) {
  constexpr nfds_t kMax = 16;
  if (count > kMax) {
    errno = EINVAL;
    return -1;
  }
  {
    const std::lock_guard lock(mutex_);
    if (poll_failures_until_ && Clock::now() < *poll_failures_until_) {
      ++stats_.polls_failed;
      errno = poll_failure_errno_;
      return -1;
    }
  }
  std::array<pollfd, kMax> real{};
  std::array<bool, kMax> fake{};
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (true) {
    int ready = 0;
    {
      const std::lock_guard lock(mutex_);
      for (nfds_t i = 0; i < count; ++i) {
        const auto it = files_.find(fds[i].fd);
        fake[i] = it != files_.end();
        fds[i].revents = 0;
        if (fake[i]) {
          drain(it->second.event.get());  // before looking, so a later change wakes us again
          fds[i].revents =
              static_cast<short>(readiness(fds[i].fd, it->second) & (fds[i].events | POLLERR | POLLHUP | POLLNVAL));
          if (fds[i].revents != 0) ++ready;
          real[i] = {it->second.event.get(), POLLIN, 0};
        } else {
          real[i] = fds[i];
        }
      }
    }
    int wait_ms = 0;
    if (ready == 0) {
      if (timeout_ms < 0) {
        wait_ms = -1;
      } else {
        const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
        wait_ms = static_cast<int>(std::max<std::int64_t>(0, left));
      }
    }
    const int r = ::poll(real.data(), count, wait_ms);
    if (r < 0) return -1;
    int total = ready;
    bool woken = false;
    for (nfds_t i = 0; i < count; ++i) {
      if (fake[i]) {
        woken = woken || real[i].revents != 0;
      } else {
        fds[i].revents = real[i].revents;
        if (fds[i].revents != 0) ++total;
      }
    }
    if (total > 0) return total;
    if (!woken && wait_ms >= 0 && Clock::now() >= deadline) return 0;
  }
}

// ---- ioctl ---------------------------------------------------------------------------

int FakeV4l2Device::ioctl(int fd, unsigned long request, void* argument) {
  std::unique_lock lock(mutex_);
  const auto it = files_.find(fd);
  if (it == files_.end()) {
    errno = EBADF;
    return -1;
  }
  if (!alive(it->second)) {
    errno = ENODEV;
    return -1;
  }
  if (argument == nullptr) {
    errno = EFAULT;
    return -1;
  }
  const int r = do_ioctl(fd, it->second, request, argument, lock);
  if (r != 0) {
    errno = r;
    return -1;
  }
  return 0;
}

int FakeV4l2Device::do_ioctl(int fd, OpenFile& file, unsigned long request, void* argument,
                             std::unique_lock<std::mutex>& lock) {
  switch (request) {
    case VIDIOC_QUERYCAP:
      return querycap(*static_cast<v4l2_capability*>(argument));
    case VIDIOC_ENUM_FMT:
      return enum_fmt(*static_cast<v4l2_fmtdesc*>(argument));
    case VIDIOC_G_FMT:
      return g_fmt(*static_cast<v4l2_format*>(argument));
    case VIDIOC_TRY_FMT:
      return try_fmt(*static_cast<v4l2_format*>(argument));
    case VIDIOC_S_FMT:
      return s_fmt(*static_cast<v4l2_format*>(argument));
    case VIDIOC_ENUM_FRAMESIZES:
      return enum_framesizes(*static_cast<v4l2_frmsizeenum*>(argument));
    case VIDIOC_ENUM_FRAMEINTERVALS:
      return enum_frameintervals(*static_cast<v4l2_frmivalenum*>(argument));
    case VIDIOC_G_PARM:
      return g_parm(*static_cast<v4l2_streamparm*>(argument));
    case VIDIOC_S_PARM:
      return s_parm(*static_cast<v4l2_streamparm*>(argument));
    case VIDIOC_REQBUFS:
      return reqbufs(fd, *static_cast<v4l2_requestbuffers*>(argument));
    case VIDIOC_QUERYBUF:
      return querybuf(*static_cast<v4l2_buffer*>(argument));
    case VIDIOC_QBUF:
      return qbuf(fd, *static_cast<v4l2_buffer*>(argument));
    case VIDIOC_DQBUF:
      return dqbuf(fd, file, *static_cast<v4l2_buffer*>(argument), lock);
    case VIDIOC_STREAMON:
      return streamon(fd, *static_cast<const std::uint32_t*>(argument));
    case VIDIOC_STREAMOFF:
      return streamoff(fd, *static_cast<const std::uint32_t*>(argument));
    case VIDIOC_QUERYCTRL:
      return controls_.query(*static_cast<v4l2_queryctrl*>(argument));
    case VIDIOC_QUERY_EXT_CTRL:
      return controls_.query_ext(*static_cast<v4l2_query_ext_ctrl*>(argument));
    case VIDIOC_QUERYMENU:
      return controls_.query_menu(*static_cast<v4l2_querymenu*>(argument));
    case VIDIOC_G_CTRL:
      return controls_.get(*static_cast<v4l2_control*>(argument));
    case VIDIOC_S_CTRL:
      return controls_.set(*static_cast<v4l2_control*>(argument));
    case VIDIOC_G_EXT_CTRLS:
      return controls_.get_ext(*static_cast<v4l2_ext_controls*>(argument));
    case VIDIOC_S_EXT_CTRLS:
      return controls_.set_ext(*static_cast<v4l2_ext_controls*>(argument), false);
    case VIDIOC_TRY_EXT_CTRLS:
      return controls_.set_ext(*static_cast<v4l2_ext_controls*>(argument), true);
    default:
      return ENOTTY;  // what the kernel answers for an ioctl the driver does not implement
  }
}

int FakeV4l2Device::querycap(v4l2_capability& cap) const {
  std::memset(&cap, 0, sizeof cap);
  copy_fixed_string(cap.driver, config_.driver);
  copy_fixed_string(cap.card, config_.card);
  copy_fixed_string(cap.bus_info, config_.bus_info);
  cap.version = KERNEL_VERSION(6, 1, 0);
  cap.device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_EXT_PIX_FORMAT;
  cap.capabilities = cap.device_caps | V4L2_CAP_DEVICE_CAPS;
  return 0;
}

int FakeV4l2Device::enum_fmt(v4l2_fmtdesc& desc) const {
  if (desc.type != kCaptureType || desc.index >= offered_.size()) return EINVAL;
  const std::uint32_t index = desc.index;
  std::memset(&desc, 0, sizeof desc);
  desc.index = index;
  desc.type = kCaptureType;
  const PixelFormat f = offered_[index];
  desc.pixelformat = f == native_.pixel_format ? native_.fourcc : static_cast<std::uint32_t>(f);
  desc.flags = f == PixelFormat::mjpeg ? V4L2_FMT_FLAG_COMPRESSED : 0;
  copy_fixed_string(desc.description, description(f));
  return 0;
}

int FakeV4l2Device::g_fmt(v4l2_format& fmt) const {
  if (fmt.type != kCaptureType) return EINVAL;
  std::memset(&fmt.fmt, 0, sizeof fmt.fmt);
  auto& pix = fmt.fmt.pix;
  pix.width = format_.width_px;
  pix.height = format_.height_px;
  pix.pixelformat = format_.fourcc;
  pix.field = config_.field;
  pix.bytesperline = format_.bytes_per_line;
  pix.sizeimage = format_.size_image;
  pix.colorspace = format_.pixel_format == PixelFormat::mjpeg ? V4L2_COLORSPACE_JPEG : V4L2_COLORSPACE_SRGB;
  return 0;
}

int FakeV4l2Device::try_fmt(v4l2_format& fmt) const {
  if (fmt.type != kCaptureType) return EINVAL;
  // Like a driver: an unsupported pixel format becomes the default, the size becomes
  // the one size this camera has.
  const std::uint32_t fourcc = offers(fmt.fmt.pix.pixelformat) ? fmt.fmt.pix.pixelformat : default_format().fourcc;
  const PixelFormat f = *pixel_format_from_fourcc(fourcc);
  FrameFormat out = packed_format(f, native_.width_px, native_.height_px);
  out.fourcc = fourcc;
  if (f == native_.pixel_format) {
    if (f != PixelFormat::mjpeg) out.bytes_per_line = native_.bytes_per_line;
    out.size_image = std::max(out.size_image, native_.size_image);
  }
  std::memset(&fmt.fmt, 0, sizeof fmt.fmt);
  auto& pix = fmt.fmt.pix;
  pix.width = out.width_px;
  pix.height = out.height_px;
  pix.pixelformat = out.fourcc;
  pix.field = config_.field;
  pix.bytesperline = out.bytes_per_line;
  pix.sizeimage = out.size_image;
  pix.colorspace = f == PixelFormat::mjpeg ? V4L2_COLORSPACE_JPEG : V4L2_COLORSPACE_SRGB;
  return 0;
}

int FakeV4l2Device::s_fmt(v4l2_format& fmt) {
  if (fmt.type != kCaptureType) return EINVAL;
  if (!buffers_.empty()) return EBUSY;  // vb2_is_busy
  if (const int r = try_fmt(fmt); r != 0) return r;
  const auto& pix = fmt.fmt.pix;
  format_.pixel_format = *pixel_format_from_fourcc(pix.pixelformat);
  format_.fourcc = pix.pixelformat;
  format_.width_px = pix.width;
  format_.height_px = pix.height;
  format_.bytes_per_line = pix.bytesperline;
  format_.size_image = pix.sizeimage;
  return 0;
}

int FakeV4l2Device::enum_framesizes(v4l2_frmsizeenum& size) const {
  if (size.index != 0 || !offers(size.pixel_format)) return EINVAL;
  size.type = V4L2_FRMSIZE_TYPE_DISCRETE;
  size.discrete.width = native_.width_px;
  size.discrete.height = native_.height_px;
  return 0;
}

int FakeV4l2Device::enum_frameintervals(v4l2_frmivalenum& interval) const {
  if (interval.index != 0 || !offers(interval.pixel_format) || interval.width != native_.width_px ||
      interval.height != native_.height_px) {
    return EINVAL;
  }
  interval.type = V4L2_FRMIVAL_TYPE_DISCRETE;
  interval.discrete.numerator = 1000;
  interval.discrete.denominator = static_cast<std::uint32_t>(std::lround(fps_ * 1000.0));
  return 0;
}

int FakeV4l2Device::g_parm(v4l2_streamparm& parm) const {
  if (parm.type != kCaptureType) return EINVAL;
  std::memset(&parm.parm, 0, sizeof parm.parm);
  parm.parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
  parm.parm.capture.timeperframe.numerator = 1000;
  parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(std::lround(fps_ * 1000.0));
  parm.parm.capture.readbuffers = 0;
  return 0;
}

int FakeV4l2Device::s_parm(v4l2_streamparm& parm) {
  if (parm.type != kCaptureType) return EINVAL;
  if (streaming_) return EBUSY;  // uvcvideo refuses a rate change while streaming
  return g_parm(parm);           // the source has one rate; the driver answers what it granted
}

void FakeV4l2Device::release_queue() {
  streaming_ = false;
  queue_error_ = false;
  last_dequeued_ = false;
  waiting_for_buffers_ = true;
  queued_.clear();
  done_.clear();
  buffers_.clear();  // the memory of mapped buffers lives on in mappings_
  owner_ = -1;
}

int FakeV4l2Device::reqbufs(int fd, v4l2_requestbuffers& req) {
  if (req.type != kCaptureType || req.memory != V4L2_MEMORY_MMAP) return EINVAL;
  if (owner_ >= 0 && owner_ != fd) return EBUSY;
  if (streaming_) return EBUSY;
  for (const auto& b : buffers_) {
    if (mappings_.count(b.memory->data()) != 0) return EBUSY;  // "memory in use, cannot free"
  }
  buffers_.clear();
  queued_.clear();
  done_.clear();
  queue_error_ = false;
  last_dequeued_ = false;
  waiting_for_buffers_ = true;
  req.capabilities = V4L2_BUF_CAP_SUPPORTS_MMAP;
  if (req.count == 0) {
    owner_ = -1;
    return 0;
  }
  // Like vb2: raised to what the driver needs (a driver may grant more than asked), capped at its maximum.
  const std::uint32_t count =
      std::clamp<std::uint32_t>(req.count, std::max(2U, config_.min_buffers), config_.max_buffers);
  const std::uint32_t length = (format_.size_image + kPageBytes - 1) / kPageBytes * kPageBytes;
  buffers_.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    auto& b = buffers_[i];
    b.memory = std::make_shared<std::vector<std::uint8_t>>(length);
    b.offset = i * length;
    b.state = Buffer::State::dequeued;
    b.info = {};
  }
  req.count = count;
  owner_ = fd;
  return 0;
}

void FakeV4l2Device::fill_info(std::uint32_t index, v4l2_buffer& buf) const {
  const auto& b = buffers_[index];
  std::memset(&buf, 0, sizeof buf);
  buf = b.info;
  buf.index = index;
  buf.type = kCaptureType;
  buf.memory = V4L2_MEMORY_MMAP;
  buf.length = static_cast<std::uint32_t>(b.memory->size());
  buf.m.offset = b.offset;
  buf.field = config_.field;
  buf.flags &= ~(V4L2_BUF_FLAG_QUEUED | V4L2_BUF_FLAG_DONE | V4L2_BUF_FLAG_MAPPED);
  if (b.state == Buffer::State::queued) buf.flags |= V4L2_BUF_FLAG_QUEUED;
  if (b.state == Buffer::State::done) buf.flags |= V4L2_BUF_FLAG_DONE;
  if (mappings_.count(b.memory->data()) != 0) buf.flags |= V4L2_BUF_FLAG_MAPPED;
  if ((buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == 0) {
    buf.flags |= config_.monotonic_timestamps ? V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC : V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN;
  }
}

int FakeV4l2Device::querybuf(v4l2_buffer& buf) const {
  if (buf.type != kCaptureType || buf.index >= buffers_.size()) return EINVAL;
  fill_info(buf.index, buf);
  return 0;
}

int FakeV4l2Device::qbuf(int fd, v4l2_buffer& buf) {
  if (owner_ >= 0 && owner_ != fd) return EBUSY;  // vb2_queue_is_busy
  if (buf.type != kCaptureType || buf.memory != V4L2_MEMORY_MMAP || buf.index >= buffers_.size()) return EINVAL;
  if (queue_error_) return EIO;
  auto& b = buffers_[buf.index];
  if (b.state != Buffer::State::dequeued) return EINVAL;  // already queued or done
  b.state = Buffer::State::queued;
  queued_.push_back(buf.index);
  waiting_for_buffers_ = false;
  fill_info(buf.index, buf);
  notify();
  return 0;
}

int FakeV4l2Device::dqbuf(int fd, OpenFile& file, v4l2_buffer& buf, std::unique_lock<std::mutex>& lock) {
  if (owner_ >= 0 && owner_ != fd) return EBUSY;  // vb2_queue_is_busy
  if (buf.type != kCaptureType || buf.memory != V4L2_MEMORY_MMAP) return EINVAL;
  while (true) {
    if (!alive(file)) return ENODEV;
    if (queue_error_) return EIO;
    if (!streaming_) return EINVAL;
    if (stray_pending_) {  // a buggy driver hands back an index nobody queued
      stray_pending_ = false;
      std::memset(&buf, 0, sizeof buf);
      buf.index = static_cast<std::uint32_t>(buffers_.size()) + kStrayIndexOffset;
      buf.type = kCaptureType;
      buf.memory = V4L2_MEMORY_MMAP;
      buf.flags = V4L2_BUF_FLAG_DONE | V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
      return 0;
    }
    if (!done_.empty()) break;
    if (last_dequeued_) return EPIPE;
    if (file.nonblocking) return EAGAIN;
    changed_.wait(lock);
  }
  const std::uint32_t index = done_.front();
  done_.pop_front();
  buffers_[index].state = Buffer::State::dequeued;
  fill_info(index, buf);
  if ((buf.flags & V4L2_BUF_FLAG_LAST) != 0) last_dequeued_ = true;
  return 0;
}

int FakeV4l2Device::streamon(int fd, const std::uint32_t& type) {
  if (owner_ >= 0 && owner_ != fd) return EBUSY;  // vb2_queue_is_busy
  if (type != kCaptureType) return EINVAL;
  if (buffers_.empty()) return EINVAL;
  if (streaming_) return 0;
  streaming_ = true;
  ++stats_.stream_ons;
  notify();
  return 0;
}

int FakeV4l2Device::streamoff(int fd, const std::uint32_t& type) {
  if (owner_ >= 0 && owner_ != fd) return EBUSY;
  if (type != kCaptureType) return EINVAL;
  streaming_ = false;
  queue_error_ = false;
  last_dequeued_ = false;
  waiting_for_buffers_ = true;
  for (auto& b : buffers_) b.state = Buffer::State::dequeued;
  queued_.clear();
  done_.clear();
  notify();
  return 0;
}

// ---- test control ----------------------------------------------------------------------

void FakeV4l2Device::do_unplug(std::optional<Clock::time_point> replug_at) {
  if (!connected_) return;
  connected_ = false;
  replug_at_ = replug_at;
  release_queue();
  stats_.connected = false;
  logf(log_, LogLevel::notice, "fake device %s: unplugged", config_.path.c_str());
  notify();
}

void FakeV4l2Device::do_replug() {
  connected_ = true;
  ++instance_;  // fds opened before the unplug stay dead
  replug_at_.reset();
  controls_.reset();
  format_ = default_format();
  last_sent_ = false;
  stats_.connected = true;
  logf(log_, LogLevel::notice, "fake device %s: plugged in again", config_.path.c_str());
  notify();
}

void FakeV4l2Device::unplug() {
  const std::lock_guard lock(mutex_);
  do_unplug(std::nullopt);
}

void FakeV4l2Device::replug() {
  const std::lock_guard lock(mutex_);
  if (!connected_) do_replug();
}

FakeDeviceStats FakeV4l2Device::stats() const {
  const std::lock_guard lock(mutex_);
  return stats_;
}

void FakeV4l2Device::fail_polls(double seconds, int error) {
  const std::lock_guard lock(mutex_);
  poll_failures_until_ =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  poll_failure_errno_ = error;
}

std::vector<PacedDelivery> FakeV4l2Device::pacing_log() const {
  const std::lock_guard lock(mutex_);
  return pacing_log_;
}

std::optional<std::int32_t> FakeV4l2Device::control_value(std::uint32_t id) const {
  const std::lock_guard lock(mutex_);
  return controls_.value(id);
}

// ---- the driver thread -------------------------------------------------------------------

const Fault* FakeV4l2Device::fault(FaultKind kind, std::int64_t index) const {
  for (const auto& f : config_.faults) {
    if (f.kind != kind) continue;
    if (kind == FaultKind::sequence_gap ? (index >= f.frame && index < f.frame + f.count) : index == f.frame) {
      return &f;
    }
  }
  return nullptr;
}

// Faults that happen before frame `index` is delivered. True if one changed the state.
bool FakeV4l2Device::apply_pre_faults(std::int64_t index) {
  for (std::size_t i = 0; i < config_.faults.size(); ++i) {
    const Fault& f = config_.faults[i];
    if (fault_done_[i] || f.frame != index) continue;
    switch (f.kind) {
      case FaultKind::unplug:
        if (!connected_ || !streaming_) continue;  // unplug a camera that is in use
        fault_done_[i] = true;
        ++stats_.faults_applied;
        do_unplug(f.seconds > 0.0 ? std::optional(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                                     std::chrono::duration<double>(f.seconds)))
                                  : std::nullopt);
        return true;
      case FaultKind::stall: {
        if (!streaming_) continue;
        fault_done_[i] = true;
        ++stats_.faults_applied;
        const auto length = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(f.seconds));
        stall_until_ = Clock::now() + length;
        pause_ += length;
        logf(log_, LogLevel::notice, "fake device %s: stalling %.3f s before frame %lld", config_.path.c_str(),
             f.seconds, static_cast<long long>(index));
        return true;
      }
      case FaultKind::io_error:
        if (!connected_ || !streaming_) continue;
        fault_done_[i] = true;
        ++stats_.faults_applied;
        queue_error_ = true;
        logf(log_, LogLevel::notice, "fake device %s: queue error before frame %lld", config_.path.c_str(),
             static_cast<long long>(index));
        notify();
        return true;
      case FaultKind::stray_index:
        if (!streaming_) continue;
        fault_done_[i] = true;
        ++stats_.faults_applied;
        stray_pending_ = true;
        notify();
        return true;
      default:
        break;  // per-frame faults are applied when the frame is filled
    }
  }
  return false;
}

std::span<const std::uint8_t> FakeV4l2Device::convert(const SourceFrame& frame, const FrameFormat& format,
                                                      std::int64_t index, bool& error_flag) {
  std::span<const std::uint8_t> payload(frame.bytes);
  const int width = static_cast<int>(native_.width_px);
  const int height = static_cast<int>(native_.height_px);
  if (format.pixel_format != native_.pixel_format) {  // native is GREY here
    if (format.pixel_format == PixelFormat::yuyv) {
      converted_.resize(static_cast<std::size_t>(format.bytes_per_line) * native_.height_px);
      for (int y = 0; y < height; ++y) {
        const std::uint8_t* in = frame.bytes.data() + static_cast<std::size_t>(y) * native_.bytes_per_line;
        std::uint8_t* out = converted_.data() + static_cast<std::size_t>(y) * format.bytes_per_line;
        for (int x = 0; x < width; ++x) {
          out[2 * x] = in[x];
          out[2 * x + 1] = 128;
        }
      }
      payload = converted_;
    } else {
      payload = encoder_.encode(frame.bytes.data(), width, static_cast<int>(native_.bytes_per_line), height);
    }
  }
  const bool jpeg = format.pixel_format == PixelFormat::mjpeg;
  error_flag = fault(FaultKind::error_flag, index) != nullptr;
  if (error_flag) return payload.first(payload.size() / 2);  // a transfer that broke off
  if (fault(FaultKind::empty_buffer, index) != nullptr) return payload.first(0);
  if (fault(FaultKind::tiny_buffer, index) != nullptr) return payload.first(std::min<std::size_t>(16, payload.size()));
  if (jpeg && fault(FaultKind::truncated_mjpeg, index) != nullptr) return payload.first(payload.size() / 2);
  if (jpeg && fault(FaultKind::corrupt_mjpeg, index) != nullptr) {
    // Keep the headers, cut the entropy-coded data to a third, end with EOI: SOI and
    // EOI look fine, only decoding finds the damage.
    std::size_t sos = 2;
    while (sos + 4 <= payload.size() && !(payload[sos] == 0xFF && payload[sos + 1] == 0xDA)) {
      sos += 2 + ((static_cast<std::size_t>(payload[sos + 2]) << 8) | payload[sos + 3]);
    }
    if (sos + 4 > payload.size()) return payload;
    const std::size_t header_end = sos + 2 + ((static_cast<std::size_t>(payload[sos + 2]) << 8) | payload[sos + 3]);
    const std::size_t keep = header_end + (payload.size() - header_end) / 3;
    faulty_.assign(payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(keep));
    faulty_.push_back(0xFF);
    faulty_.push_back(0xD9);
    return faulty_;
  }
  return payload;
}

void FakeV4l2Device::fill(const SourceFrame& frame, std::span<const std::uint8_t> payload, bool error_flag) {
  const std::uint32_t index = queued_.front();
  queued_.pop_front();
  auto& b = buffers_[index];
  const std::size_t n = std::min(payload.size(), b.memory->size());
  std::memcpy(b.memory->data(), payload.data(), n);
  b.info = {};
  b.info.bytesused = static_cast<std::uint32_t>(n);
  // The flags say what the time is: the source's own, or (clock) when the frame was complete.
  const std::uint32_t source_flags = config_.timestamps == FakeTimestamps::source
                                         ? frame.timestamp_flags
                                         : timestamp_flags(TimestampSource::end_of_frame);
  b.info.flags = config_.monotonic_timestamps ? source_flags : V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN;
  if (error_flag) b.info.flags |= V4L2_BUF_FLAG_ERROR;
  b.info.sequence = static_cast<std::uint32_t>(static_cast<std::uint64_t>(frame.sequence) + config_.sequence_base);
  // Whatever the source's time (a recording may hold INT64_MIN): floor division
  // without overflow; the capture judges whether the time makes sense.
  const std::int64_t t_us = config_.timestamps == FakeTimestamps::source ? frame.timestamp_us : monotonic_now_us();
  std::int64_t sec = t_us / 1000000;
  std::int64_t usec = t_us % 1000000;
  if (usec < 0) {
    sec -= 1;
    usec += 1000000;
  }
  b.info.timestamp.tv_sec = static_cast<time_t>(sec);
  b.info.timestamp.tv_usec = static_cast<suseconds_t>(usec);
  b.state = Buffer::State::done;
  done_.push_back(index);
  ++stats_.frames_delivered;
  notify();
}

void FakeV4l2Device::driver_loop() {
  std::unique_lock lock(mutex_);
  SourceFrame staged;
  bool have_staged = false;
  std::int64_t staged_index = -1;
  Clock::time_point staged_due{};  // timestamps pacing
  bool paced = false;
  while (!stopping_) {
    const auto now = Clock::now();
    if (!connected_ && replug_at_ && now >= *replug_at_) {
      do_replug();
      continue;
    }
    if (!have_staged && !stats_.source_ended) {
      lock.unlock();
      bool ok = false;
      try {
        ok = source_->next(staged);
      } catch (const std::exception& e) {
        logf(log_, LogLevel::error, "fake device %s: source failed: %s", config_.path.c_str(), e.what());
      }
      lock.lock();
      if (!ok) {
        stats_.source_ended = true;
        logf(log_, LogLevel::info, "fake device %s: source ended after %lld frames", config_.path.c_str(),
             static_cast<long long>(stats_.frames_read));
        notify();
        continue;
      }
      have_staged = true;
      staged_index = stats_.frames_read++;
      if (staged_index == 0) first_timestamp_us_ = staged.timestamp_us;
      continue;
    }
    std::optional<Clock::time_point> wake = replug_at_;
    auto wait = [&](std::optional<Clock::time_point> until) {
      if (until && (!wake || *until < *wake)) wake = until;
      if (wake) {
        changed_.wait_until(lock, *wake);
      } else {
        changed_.wait(lock);
      }
    };
    if (stall_until_) {
      if (now < *stall_until_) {
        wait(stall_until_);
        continue;
      }
      stall_until_.reset();
    }
    const bool can_deliver = connected_ && streaming_ && !queue_error_;
    if (!have_staged) {  // the source has ended: hand back one empty LAST buffer
      if (can_deliver && !last_sent_ && !queued_.empty()) {
        const std::uint32_t index = queued_.front();
        queued_.pop_front();
        auto& b = buffers_[index];
        b.info = {};
        b.info.flags = V4L2_BUF_FLAG_LAST | V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
        b.state = Buffer::State::done;
        done_.push_back(index);
        last_sent_ = true;
        notify();
        continue;
      }
      wait(std::nullopt);
      continue;
    }
    if (apply_pre_faults(staged_index)) continue;
    if (fault(FaultKind::sequence_gap, staged_index) != nullptr) {
      have_staged = false;  // lost without a trace but the sequence number
      ++stats_.frames_dropped;
      continue;
    }
    if (config_.pacing.mode == Pacing::Mode::timestamps) {
      if (!anchor_) {
        if (!can_deliver) {
          wait(std::nullopt);
          continue;
        }
        anchor_ = now;
      }
      // In doubles and bounded (+-1e12 us, 11 days): any two source times, however
      // absurd, give a schedule, never an overflow.
      const double offset_us = std::clamp(
          (static_cast<double>(staged.timestamp_us) - static_cast<double>(first_timestamp_us_)) / config_.pacing.speed,
          -1e12, 1e12);
      const auto due =
          *anchor_ + pause_ +
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::micro>(offset_us));
      if (now < due) {
        wait(due);
        continue;
      }
      if (!can_deliver || queued_.empty()) {  // a camera does not wait: the frame is lost
        have_staged = false;
        ++stats_.frames_dropped;
        continue;
      }
      staged_due = due;
      paced = true;
    } else if (!can_deliver || queued_.empty()) {
      wait(std::nullopt);
      continue;
    }
    const FrameFormat format = format_;
    const std::uint64_t instance = instance_;
    lock.unlock();
    bool error_flag = false;
    std::span<const std::uint8_t> payload;
    try {
      payload = convert(staged, format, staged_index, error_flag);
    } catch (const std::exception& e) {
      logf(log_, LogLevel::error, "fake device %s: cannot convert frame %lld: %s", config_.path.c_str(),
           static_cast<long long>(staged_index), e.what());
      lock.lock();
      have_staged = false;
      continue;
    }
    lock.lock();
    if (instance_ != instance || !streaming_ || queue_error_ || queued_.empty() || !(format_ == format)) {
      if (config_.pacing.mode == Pacing::Mode::timestamps) {
        have_staged = false;
        ++stats_.frames_dropped;
      }
      continue;
    }
    fill(staged, payload, error_flag);
    if (paced && anchor_ && pacing_log_.size() < kPacingLogSize) {
      using Seconds = std::chrono::duration<double>;
      pacing_log_.push_back(
          {staged_index, Seconds(staged_due - *anchor_).count(), Seconds(Clock::now() - staged_due).count()});
    }
    paced = false;
    have_staged = false;
  }
}

}  // namespace gyrod::capture
