#pragma once
// Where the processing thread's records go: the socket server (through the lock-free
// handoff; never blocks, a full handoff drops the frame and counts it) or a stream
// (--stdout: written in order, nothing dropped; the reader sets the pace).

#include <chrono>
#include <string>

#include "capture/unique_fd.hpp"
#include "daemon/events.hpp"
#include "daemon/handoff.hpp"
#include "daemon/json_writer.hpp"

namespace gyrod::daemon {

class Publisher {
 public:
  virtual ~Publisher() = default;
  virtual void frame(const FrameRecord& frame) = 0;
  virtual void started(MeasurementStarted event) = 0;
  virtual void ended(MeasurementEnded event) = 0;
  virtual void annotated(MeasurementAnnotated event) = 0;
  /// An EVENT record of the fit (never dropped, like the measurement events).
  virtual void fit_event(const FitEventRecord& event) = 0;
  virtual void reply(DirectReply reply) = 0;
  /// Called when the pipeline had nothing within its timeout, and at the end.
  virtual void idle() = 0;
  /// False if records can no longer be delivered (the --stdout reader went away).
  [[nodiscard]] virtual bool healthy() const { return true; }
};

class SocketPublisher final : public Publisher {
 public:
  explicit SocketPublisher(Handoff<PublishEvent>& events) : events_(events) {}
  void frame(const FrameRecord& frame) override { (void)events_.try_push(FrameEvent{frame}); }
  void started(MeasurementStarted event) override { events_.push(std::move(event)); }
  void ended(MeasurementEnded event) override { events_.push(std::move(event)); }
  void annotated(MeasurementAnnotated event) override { events_.push(std::move(event)); }
  void fit_event(const FitEventRecord& event) override { events_.push(FitEventPublished{event}); }
  void reply(DirectReply reply) override { events_.push(std::move(reply)); }
  void idle() override {}

 private:
  Handoff<PublishEvent>& events_;
};

class StreamPublisher final : public Publisher {
 public:
  /// Writes to `fd` (not owned); a VERSION record first.
  explicit StreamPublisher(int fd);
  ~StreamPublisher() override;
  void frame(const FrameRecord& frame) override;
  void started(MeasurementStarted event) override;
  void ended(MeasurementEnded event) override;
  void annotated(MeasurementAnnotated event) override;
  void fit_event(const FitEventRecord& event) override;
  void reply(DirectReply) override {}
  void idle() override { flush(); }
  /// False once a write failed (e.g. the reader went away: EPIPE).
  [[nodiscard]] bool healthy() const override { return ok_; }

 private:
  void maybe_flush();
  void flush();

  int fd_;
  JsonWriter buffer_;
  std::chrono::steady_clock::time_point last_flush_;
  bool ok_ = true;
};

}  // namespace gyrod::daemon
