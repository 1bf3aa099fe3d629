// The fake V4L2 device, driven through raw ioctls as a kernel driver would be: the
// capabilities, format negotiation, the vb2 buffer-queue state machine, its errno
// values, poll readiness, timestamps, sequence numbers, LAST/EPIPE, unplug and faults.
#include "capture/fake_v4l2_device.hpp"

#include <cerrno>
#include <cstring>
#include <thread>

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mman.h>

#include "capture_test_support.hpp"

namespace gyrod::capture {
namespace {

using testing::PatternSource;

class FakeDeviceTest : public ::testing::Test {
 protected:
  void make(std::int64_t frames = 20, FakeDeviceConfig config = {}) {
    config.pacing = Pacing::as_fast_as_possible();
    device_ = std::make_unique<FakeV4l2Device>(std::make_unique<PatternSource>(frames), std::move(config));
    fd_ = device_->open("/dev/video0", O_RDWR | O_NONBLOCK);
    ASSERT_GE(fd_, 0);
  }
  int ioctl(unsigned long request, void* arg) { return device_->ioctl(fd_, request, arg); }
  std::uint32_t reqbufs(std::uint32_t count) {
    v4l2_requestbuffers req{};
    req.count = count;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    EXPECT_EQ(ioctl(VIDIOC_REQBUFS, &req), 0) << std::strerror(errno);
    return req.count;
  }
  int reqbufs_would_fail() {
    v4l2_requestbuffers req{};
    req.count = 0;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    return ioctl(VIDIOC_REQBUFS, &req) == 0 ? 0 : errno;
  }
  v4l2_buffer buffer(std::uint32_t index) {
    v4l2_buffer b{};
    b.index = index;
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    return b;
  }
  // REQBUFS, then QBUF of every buffer; returns the count granted.
  std::uint32_t queue_all(std::uint32_t count) {
    const std::uint32_t n = reqbufs(count);
    for (std::uint32_t i = 0; i < n; ++i) {
      auto b = buffer(i);
      EXPECT_EQ(ioctl(VIDIOC_QBUF, &b), 0) << std::strerror(errno);
    }
    return n;
  }
  int streamon() {
    std::uint32_t type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    return ioctl(VIDIOC_STREAMON, &type);
  }
  int streamoff() {
    std::uint32_t type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    return ioctl(VIDIOC_STREAMOFF, &type);
  }
  // Waits for a buffer with poll, then dequeues it.
  int wait_dequeue(v4l2_buffer& b, int timeout_ms = 2000) {
    pollfd p{fd_, POLLIN, 0};
    if (device_->poll(&p, 1, timeout_ms) != 1) return ETIMEDOUT;
    b = buffer(0);
    return ioctl(VIDIOC_DQBUF, &b) == 0 ? 0 : errno;
  }

  std::unique_ptr<FakeV4l2Device> device_;
  int fd_ = -1;
};

TEST_F(FakeDeviceTest, OpensOnlyItsPathsAndReportsCapabilities) {
  make();
  EXPECT_EQ(device_->open("/dev/video7", O_RDWR), -1);
  EXPECT_EQ(errno, ENOENT);
  const int by_id = device_->open("/dev/v4l/by-id/usb-gyrod_Fake_Camera_0001-video-index0", O_RDWR);
  EXPECT_GE(by_id, 0);
  EXPECT_NE(by_id, fd_);
  EXPECT_EQ(device_->close(by_id), 0);
  EXPECT_EQ(device_->close(by_id), -1);
  EXPECT_EQ(errno, EBADF);

  v4l2_capability cap{};
  ASSERT_EQ(ioctl(VIDIOC_QUERYCAP, &cap), 0);
  EXPECT_STREQ(reinterpret_cast<const char*>(cap.driver), "gyrod-fake");
  EXPECT_NE(cap.capabilities & V4L2_CAP_DEVICE_CAPS, 0U);
  EXPECT_EQ(cap.device_caps & (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING),
            V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING);
  int dummy = 0;
  EXPECT_EQ(ioctl(VIDIOC_G_STD, &dummy), -1);
  EXPECT_EQ(errno, ENOTTY);
}

TEST_F(FakeDeviceTest, FormatsAreEnumeratedAndAdjustedLikeADriver) {
  FakeDeviceConfig config;
  config.formats = {PixelFormat::yuyv, PixelFormat::mjpeg, PixelFormat::grey};
  make(5, config);
  std::vector<std::uint32_t> offered;
  for (std::uint32_t i = 0;; ++i) {
    v4l2_fmtdesc d{};
    d.index = i;
    d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (ioctl(VIDIOC_ENUM_FMT, &d) != 0) {
      EXPECT_EQ(errno, EINVAL);
      break;
    }
    offered.push_back(d.pixelformat);
    EXPECT_EQ((d.flags & V4L2_FMT_FLAG_COMPRESSED) != 0, d.pixelformat == V4L2_PIX_FMT_MJPEG);
  }
  EXPECT_EQ(offered, (std::vector<std::uint32_t>{V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_GREY}));

  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  f.fmt.pix.width = 1920;
  f.fmt.pix.height = 1080;
  f.fmt.pix.pixelformat = V4L2_PIX_FMT_RGB24;  // not offered: the driver picks its default
  ASSERT_EQ(ioctl(VIDIOC_S_FMT, &f), 0);
  EXPECT_EQ(f.fmt.pix.pixelformat, V4L2_PIX_FMT_YUYV);
  EXPECT_EQ(f.fmt.pix.width, 64U);
  EXPECT_EQ(f.fmt.pix.height, 48U);
  EXPECT_EQ(f.fmt.pix.bytesperline, 128U);
  EXPECT_EQ(f.fmt.pix.sizeimage, 128U * 48U);

  f.fmt.pix.pixelformat = V4L2_PIX_FMT_GREY;
  ASSERT_EQ(ioctl(VIDIOC_S_FMT, &f), 0);
  v4l2_format g{};
  g.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  ASSERT_EQ(ioctl(VIDIOC_G_FMT, &g), 0);
  EXPECT_EQ(g.fmt.pix.pixelformat, V4L2_PIX_FMT_GREY);
  EXPECT_EQ(g.fmt.pix.bytesperline, 64U);

  g.type = V4L2_BUF_TYPE_VIDEO_OUTPUT;
  EXPECT_EQ(ioctl(VIDIOC_G_FMT, &g), -1);
  EXPECT_EQ(errno, EINVAL);

  v4l2_frmsizeenum size{};
  size.pixel_format = V4L2_PIX_FMT_MJPEG;
  ASSERT_EQ(ioctl(VIDIOC_ENUM_FRAMESIZES, &size), 0);
  EXPECT_EQ(size.type, static_cast<std::uint32_t>(V4L2_FRMSIZE_TYPE_DISCRETE));
  size.index = 1;
  EXPECT_EQ(ioctl(VIDIOC_ENUM_FRAMESIZES, &size), -1);

  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe = {1, 60};
  ASSERT_EQ(ioctl(VIDIOC_S_PARM, &parm), 0);  // the fake can only do its source's rate
  EXPECT_NE(parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME, 0U);
  EXPECT_NEAR(
      static_cast<double>(parm.parm.capture.timeperframe.denominator) / parm.parm.capture.timeperframe.numerator, 25.0,
      1e-9);
}

TEST_F(FakeDeviceTest, BufferQueueFollowsTheVb2StateMachine) {
  make(50);
  // Streaming needs buffers; DQBUF needs streaming.
  EXPECT_EQ(streamon(), -1);
  EXPECT_EQ(errno, EINVAL);
  EXPECT_EQ(reqbufs(1), 2U);  // the driver's minimum
  const std::uint32_t n = reqbufs(4);
  ASSERT_EQ(n, 4U);
  v4l2_requestbuffers user{};
  user.count = 2;
  user.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  user.memory = V4L2_MEMORY_USERPTR;
  EXPECT_EQ(ioctl(VIDIOC_REQBUFS, &user), -1);
  EXPECT_EQ(errno, EINVAL);

  std::vector<void*> maps;
  for (std::uint32_t i = 0; i < n; ++i) {
    auto b = buffer(i);
    ASSERT_EQ(ioctl(VIDIOC_QUERYBUF, &b), 0);
    EXPECT_EQ(b.flags & V4L2_BUF_FLAG_MAPPED, 0U);
    EXPECT_EQ(device_->mmap(nullptr, b.length, PROT_READ, MAP_PRIVATE, fd_, b.m.offset), MAP_FAILED);
    void* m = device_->mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
    ASSERT_NE(m, MAP_FAILED);
    maps.push_back(m);
    ASSERT_EQ(ioctl(VIDIOC_QUERYBUF, &b), 0);
    EXPECT_NE(b.flags & V4L2_BUF_FLAG_MAPPED, 0U);
  }
  auto bad = buffer(n);
  EXPECT_EQ(ioctl(VIDIOC_QBUF, &bad), -1);
  EXPECT_EQ(errno, EINVAL);
  auto b0 = buffer(0);
  ASSERT_EQ(ioctl(VIDIOC_QBUF, &b0), 0);
  EXPECT_NE(b0.flags & V4L2_BUF_FLAG_QUEUED, 0U);
  EXPECT_EQ(ioctl(VIDIOC_QBUF, &b0), -1);  // already queued
  EXPECT_EQ(errno, EINVAL);
  EXPECT_EQ(ioctl(VIDIOC_DQBUF, &b0), -1);  // not streaming
  EXPECT_EQ(errno, EINVAL);

  // A second open file cannot touch the queue it does not own.
  const int other = device_->open("/dev/video0", O_RDWR | O_NONBLOCK);
  v4l2_requestbuffers req{};
  req.count = 2;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  EXPECT_EQ(device_->ioctl(other, VIDIOC_REQBUFS, &req), -1);
  EXPECT_EQ(errno, EBUSY);
  auto b1 = buffer(1);
  EXPECT_EQ(device_->ioctl(other, VIDIOC_QBUF, &b1), -1);
  EXPECT_EQ(errno, EBUSY);
  device_->close(other);

  // Format changes and reallocation are refused while buffers exist or stream.
  v4l2_format f{};
  f.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  ASSERT_EQ(ioctl(VIDIOC_G_FMT, &f), 0);
  EXPECT_EQ(ioctl(VIDIOC_S_FMT, &f), -1);
  EXPECT_EQ(errno, EBUSY);
  for (std::uint32_t i = 1; i < n; ++i) {
    auto b = buffer(i);
    ASSERT_EQ(ioctl(VIDIOC_QBUF, &b), 0);
  }
  ASSERT_EQ(streamon(), 0);
  EXPECT_EQ(reqbufs_would_fail(), EBUSY);

  // Frames arrive with sequence numbers, MONOTONIC start-of-exposure timestamps and data.
  PatternSource reference(50);
  for (std::int64_t k = 0; k < 10; ++k) {
    v4l2_buffer b{};
    ASSERT_EQ(wait_dequeue(b), 0);
    EXPECT_EQ(b.sequence, static_cast<std::uint32_t>(k));
    EXPECT_EQ(b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK, static_cast<std::uint32_t>(V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC));
    EXPECT_EQ(b.flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK, static_cast<std::uint32_t>(V4L2_BUF_FLAG_TSTAMP_SRC_SOE));
    EXPECT_EQ(static_cast<std::int64_t>(b.timestamp.tv_sec) * 1000000 + b.timestamp.tv_usec, reference.timestamp_us(k));
    EXPECT_EQ(b.bytesused, 64U * 48U);
    std::int64_t index = -1;
    std::memcpy(&index, maps[b.index], sizeof index);
    EXPECT_EQ(index, k);
    EXPECT_EQ(static_cast<const std::uint8_t*>(maps[b.index])[64 * 5 + 9], PatternSource::pixel(k, 9, 5));
    ASSERT_EQ(ioctl(VIDIOC_QBUF, &b), 0);
  }
  // STREAMOFF returns every buffer; the mapped ones cannot be freed.
  ASSERT_EQ(streamoff(), 0);
  for (std::uint32_t i = 0; i < n; ++i) {
    auto b = buffer(i);
    ASSERT_EQ(ioctl(VIDIOC_QUERYBUF, &b), 0);
    EXPECT_EQ(b.flags & (V4L2_BUF_FLAG_QUEUED | V4L2_BUF_FLAG_DONE), 0U);
  }
  EXPECT_EQ(reqbufs_would_fail(), EBUSY);
  for (std::uint32_t i = 0; i < n; ++i) {
    auto b = buffer(i);
    ASSERT_EQ(ioctl(VIDIOC_QUERYBUF, &b), 0);
    EXPECT_EQ(device_->munmap(maps[i], b.length + 1), -1);
    EXPECT_EQ(device_->munmap(maps[i], b.length), 0);
  }
  EXPECT_EQ(reqbufs(0), 0U);
}

TEST_F(FakeDeviceTest, NonBlockingDequeueSaysEagainAndPollWaits) {
  FakeDeviceConfig config;
  config.pacing = Pacing::realtime();
  device_ = std::make_unique<FakeV4l2Device>(std::make_unique<PatternSource>(100, 64, 48, 10.0), config);
  fd_ = device_->open("/dev/video0", O_RDWR | O_NONBLOCK);
  ASSERT_EQ(queue_all(2), 2U);
  pollfd p{fd_, POLLIN, 0};
  EXPECT_EQ(device_->poll(&p, 1, 0), 1);  // streaming off: POLLERR at once
  EXPECT_NE(p.revents & POLLERR, 0);
  ASSERT_EQ(streamon(), 0);
  v4l2_buffer b{};
  ASSERT_EQ(wait_dequeue(b), 0);  // the first frame is due at once
  auto again = buffer(0);
  EXPECT_EQ(ioctl(VIDIOC_DQBUF, &again), -1);
  EXPECT_EQ(errno, EAGAIN);
  const auto start = std::chrono::steady_clock::now();
  p = {fd_, POLLIN, 0};
  EXPECT_EQ(device_->poll(&p, 1, 20), 0);  // the next one is 100 ms away
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(19));
  EXPECT_EQ(p.revents, 0);
  ASSERT_EQ(wait_dequeue(b), 0);
  EXPECT_EQ(b.sequence, 1U);
}

TEST_F(FakeDeviceTest, TheEndOfTheSourceIsALastBufferThenEpipe) {
  make(3);
  ASSERT_EQ(queue_all(4), 4U);
  ASSERT_EQ(streamon(), 0);
  for (int k = 0; k < 3; ++k) {
    v4l2_buffer b{};
    ASSERT_EQ(wait_dequeue(b), 0);
    EXPECT_EQ(b.flags & V4L2_BUF_FLAG_LAST, 0U);
  }
  v4l2_buffer last{};
  ASSERT_EQ(wait_dequeue(last), 0);
  EXPECT_NE(last.flags & V4L2_BUF_FLAG_LAST, 0U);
  EXPECT_EQ(last.bytesused, 0U);
  v4l2_buffer after{};
  EXPECT_EQ(wait_dequeue(after), EPIPE);
}

TEST_F(FakeDeviceTest, UnplugMakesEveryCallFailWithEnodevUntilReplugged) {
  make(1000);
  const std::uint32_t n = reqbufs(3);
  void* map = nullptr;
  std::size_t length = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    auto b = buffer(i);
    ASSERT_EQ(ioctl(VIDIOC_QUERYBUF, &b), 0);
    if (i == 0) {
      map = device_->mmap(nullptr, b.length, PROT_READ, MAP_SHARED, fd_, b.m.offset);
      length = b.length;
    }
    ASSERT_EQ(ioctl(VIDIOC_QBUF, &b), 0);
  }
  ASSERT_EQ(streamon(), 0);
  device_->unplug();
  pollfd p{fd_, POLLIN, 0};
  EXPECT_EQ(device_->poll(&p, 1, 100), 1);
  EXPECT_EQ(p.revents & (POLLERR | POLLHUP), POLLERR | POLLHUP);
  auto b = buffer(0);
  EXPECT_EQ(ioctl(VIDIOC_DQBUF, &b), -1);
  EXPECT_EQ(errno, ENODEV);
  v4l2_capability cap{};
  EXPECT_EQ(ioctl(VIDIOC_QUERYCAP, &cap), -1);
  EXPECT_EQ(errno, ENODEV);
  EXPECT_EQ(device_->open("/dev/video0", O_RDWR), -1);
  EXPECT_EQ(errno, ENOENT);
  // The mapping stays readable after the unplug, as with the kernel.
  volatile std::uint8_t first = static_cast<const std::uint8_t*>(map)[0];
  (void)first;
  EXPECT_EQ(device_->munmap(map, length), 0);
  device_->replug();
  EXPECT_EQ(ioctl(VIDIOC_QUERYCAP, &cap), -1);  // an fd from before the unplug stays dead
  const int fresh = device_->open("/dev/video0", O_RDWR);
  ASSERT_GE(fresh, 0);
  EXPECT_EQ(device_->ioctl(fresh, VIDIOC_QUERYCAP, &cap), 0);
  EXPECT_EQ(device_->close(fd_), 0);
}

TEST_F(FakeDeviceTest, QueueErrorFaultGivesPollerrAndEio) {
  FakeDeviceConfig config;
  config.faults = parse_fault_plan("eio@3");
  make(100, config);
  const std::uint32_t n = queue_all(4);
  ASSERT_EQ(streamon(), 0);
  int error = 0;
  for (int k = 0; k < 10 && error == 0; ++k) {
    v4l2_buffer b{};
    error = wait_dequeue(b);
    if (error == 0) {
      ASSERT_EQ(ioctl(VIDIOC_QBUF, &b), 0);
    }
  }
  EXPECT_EQ(error, EIO);
  pollfd p{fd_, POLLIN, 0};
  EXPECT_EQ(device_->poll(&p, 1, 0), 1);
  EXPECT_NE(p.revents & POLLERR, 0);
  ASSERT_EQ(streamoff(), 0);  // clears the error, as vb2 does
  for (std::uint32_t i = 0; i < n; ++i) {
    auto b = buffer(i);
    ASSERT_EQ(ioctl(VIDIOC_QBUF, &b), 0);
  }
}

TEST_F(FakeDeviceTest, PerFrameFaultsChangeExactlyTheirFrames) {
  FakeDeviceConfig config;
  config.faults = parse_fault_plan("error@2,gap@4:3,tiny@8,empty@9,stray@11");
  config.sequence_base = 1000;
  make(14, config);
  const std::uint32_t n = queue_all(4);
  ASSERT_EQ(streamon(), 0);
  std::vector<std::uint32_t> sequences;
  bool saw_stray = false;
  while (true) {
    v4l2_buffer b{};
    ASSERT_EQ(wait_dequeue(b), 0);
    if (b.index >= n) {
      saw_stray = true;  // never queued: not requeued either
      continue;
    }
    if ((b.flags & V4L2_BUF_FLAG_LAST) != 0) break;
    sequences.push_back(b.sequence);
    const std::uint32_t k = b.sequence - 1000;
    EXPECT_EQ((b.flags & V4L2_BUF_FLAG_ERROR) != 0, k == 2) << k;
    EXPECT_EQ(b.bytesused, k == 2 ? 64U * 48U / 2 : k == 8 ? 16U : k == 9 ? 0U : 64U * 48U) << k;
    ASSERT_EQ(ioctl(VIDIOC_QBUF, &b), 0);
  }
  EXPECT_TRUE(saw_stray);
  EXPECT_EQ(sequences, (std::vector<std::uint32_t>{1000, 1001, 1002, 1003, 1007, 1008, 1009, 1010, 1011, 1012, 1013}));
  EXPECT_EQ(device_->stats().frames_dropped, 3);
}

TEST_F(FakeDeviceTest, RealtimePacingDropsFramesWhenNoBufferIsQueued) {
  FakeDeviceConfig config;
  config.pacing = Pacing::realtime();
  device_ = std::make_unique<FakeV4l2Device>(std::make_unique<PatternSource>(30, 64, 48, 200.0), config);
  fd_ = device_->open("/dev/video0", O_RDWR | O_NONBLOCK);
  ASSERT_EQ(queue_all(2), 2U);
  ASSERT_EQ(streamon(), 0);
  // Wait for the drops themselves, not for a time: a starved driver thread drops late.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (device_->stats().frames_dropped < 10 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::vector<std::uint32_t> sequences;
  while (true) {
    v4l2_buffer b{};
    if (wait_dequeue(b) != 0 || (b.flags & V4L2_BUF_FLAG_LAST) != 0) break;
    sequences.push_back(b.sequence);
    ASSERT_EQ(ioctl(VIDIOC_QBUF, &b), 0);
  }
  ASSERT_GE(sequences.size(), 3U);
  EXPECT_EQ(sequences[0], 0U);
  EXPECT_EQ(sequences[1], 1U);
  EXPECT_GE(sequences[2], 12U);  // frames 2..11 at least were lost meanwhile: a sequence gap
  EXPECT_GE(device_->stats().frames_dropped, 10);
}

TEST_F(FakeDeviceTest, NonMonotonicTimestampsAndClockTimestampsAreOptions) {
  FakeDeviceConfig config;
  config.monotonic_timestamps = false;
  config.timestamps = FakeTimestamps::clock;
  make(5, config);
  ASSERT_EQ(queue_all(2), 2U);
  timespec before{};
  clock_gettime(CLOCK_MONOTONIC, &before);
  ASSERT_EQ(streamon(), 0);
  v4l2_buffer b{};
  ASSERT_EQ(wait_dequeue(b), 0);
  EXPECT_EQ(b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK, static_cast<std::uint32_t>(V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN));
  EXPECT_GE(b.timestamp.tv_sec, before.tv_sec);
}

}  // namespace
}  // namespace gyrod::capture
