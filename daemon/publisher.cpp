#include "daemon/publisher.hpp"

#include <cerrno>
#include <cstring>

#include <unistd.h>

#include "daemon/log.hpp"
#include "daemon/record_serializer.hpp"
#include "daemon/write_all.hpp"

namespace gyrod::daemon {

namespace {
constexpr std::size_t kFlushBytes = 32 * 1024;
constexpr auto kFlushInterval = std::chrono::milliseconds(50);  // a live reader sees frames promptly
}  // namespace

StreamPublisher::StreamPublisher(int fd)
    : fd_(fd), buffer_(2 * kFlushBytes), last_flush_(std::chrono::steady_clock::now()) {
  write_version(buffer_);
  flush();
}

StreamPublisher::~StreamPublisher() {
  flush();
}

void StreamPublisher::flush() {
  if (ok_ && buffer_.size() > 0 && !write_all(fd_, buffer_.view())) {
    log::error("writing the record stream: %s", std::strerror(errno));
    ok_ = false;
  }
  buffer_.clear();
  last_flush_ = std::chrono::steady_clock::now();
}

void StreamPublisher::maybe_flush() {
  if (buffer_.size() >= kFlushBytes || std::chrono::steady_clock::now() - last_flush_ >= kFlushInterval) flush();
}

void StreamPublisher::frame(const FrameRecord& frame) {
  write_frame(buffer_, frame);
  maybe_flush();
}

void StreamPublisher::started(MeasurementStarted event) {
  write_measurement_event(buffer_, "started", event.info);
  flush();
}

void StreamPublisher::ended(MeasurementEnded event) {
  write_summary(buffer_, event.summary);
  flush();
}

void StreamPublisher::fit_event(const FitEventRecord& event) {
  write_fit_event(buffer_, event);
  flush();
}

void StreamPublisher::annotated(MeasurementAnnotated event) {
  (void)event;  // no clients on a stream can annotate
}

}  // namespace gyrod::daemon
