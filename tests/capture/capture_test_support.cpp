#include "capture_test_support.hpp"

#include <cstring>
#include <random>

#include <gtest/gtest.h>
#include <unistd.h>

namespace gyrod::capture::testing {

PatternSource::PatternSource(std::int64_t count, std::uint32_t width, std::uint32_t height, double fps,
                             std::int64_t t0_us)
    : count_(count), format_(packed_format(PixelFormat::grey, width, height)), fps_(fps), t0_us_(t0_us) {}

std::int64_t PatternSource::timestamp_us(std::int64_t index) const {
  return t0_us_ + static_cast<std::int64_t>(static_cast<double>(index) * 1e6 / fps_);
}

bool PatternSource::next(SourceFrame& frame) {
  if (next_ >= count_) return false;
  const std::int64_t n = next_++;
  frame.bytes.resize(static_cast<std::size_t>(format_.width_px) * format_.height_px);
  for (std::uint32_t y = 0; y < format_.height_px; ++y) {
    for (std::uint32_t x = 0; x < format_.width_px; ++x) {
      frame.bytes[y * format_.width_px + x] = pixel(n, static_cast<int>(x), static_cast<int>(y));
    }
  }
  std::memcpy(frame.bytes.data(), &n, sizeof n);
  frame.sequence = n;
  for (const auto& [from, by] : skips_) {
    if (n >= from) frame.sequence += by;
  }
  frame.timestamp_us = timestamp_us(n);
  return true;
}

std::int64_t PatternSource::index_of(const cv::Mat& grey) {
  std::int64_t n = 0;
  std::memcpy(&n, grey.ptr(0), sizeof n);
  return n;
}

LogSink LogCollector::sink() {
  return [this](LogLevel level, std::string_view message) {
    const std::lock_guard lock(mutex_);
    lines_.push_back(std::string(to_string(level)) + ": " + std::string(message));
  };
}

std::vector<std::string> LogCollector::lines() const {
  const std::lock_guard lock(mutex_);
  return lines_;
}

bool LogCollector::contains(const std::string& text) const {
  const std::lock_guard lock(mutex_);
  for (const auto& l : lines_) {
    if (l.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string LogCollector::dump() const {
  std::string all;
  for (const auto& l : lines()) all += l + "\n";
  return all;
}

StateCallback StateLog::callback() {
  return [this](CaptureState state, std::string_view) {
    const std::lock_guard lock(mutex_);
    states_.push_back(state);
  };
}

std::vector<CaptureState> StateLog::states() const {
  const std::lock_guard lock(mutex_);
  return states_;
}

bool StateLog::saw(CaptureState state) const {
  const std::lock_guard lock(mutex_);
  for (const auto s : states_) {
    if (s == state) return true;
  }
  return false;
}

TempDir::TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info != nullptr ? std::string(info->test_suite_name()) + "." + info->name() : "capture";
  for (auto& c : name) {
    if (c == '/') c = '_';
  }
  std::random_device rd;
  path_ = std::filesystem::temp_directory_path() /
          ("gyrod-" + name + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

CaptureTuning fast_tuning() {
  CaptureTuning t;
  t.stall_timeout_s = 0.15;
  t.stall_reopen_s = 1.0;
  t.reopen_initial_s = 0.02;
  t.reopen_max_s = 0.2;
  return t;
}

FakeCapture make_fake_capture(std::unique_ptr<FrameSource> source, FakeDeviceConfig config, CaptureSettings settings) {
  auto device = std::make_unique<FakeV4l2Device>(std::move(source), std::move(config), settings.log);
  FakeCapture out;
  out.device = device.get();
  if (settings.device_path.empty()) settings.device_path = device->config().path;
  if (settings.source.empty()) settings.source = "test";
  out.capture = std::make_unique<Capture>(std::move(device), std::move(settings));
  return out;
}

}  // namespace gyrod::capture::testing
