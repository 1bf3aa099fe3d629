#pragma once
// The bounded single-producer/single-consumer hand-off between the capture thread and
// the processing thread: moodycamel's BlockingReaderWriterCircularBuffer (Debian's
// libreaderwriterqueue-dev), lock-free on the fast path, blocking on a semaphore when
// empty or full (after a spin of about a microsecond, never a busy wait). Only small
// values travel (buffer handles), never pixels. What to do when it is full is the
// producer's policy (try_push fails; Capture drops and counts).
//
// Caveat of the library: timed waits use CLOCK_REALTIME, so a clock step can lengthen
// or shorten one wait. Capture waits in slices and posts wake-up tickets while idle,
// so a step never blocks the processing thread for long.

#include <chrono>
#include <cstddef>

#include "capture/moodycamel_queues.hpp"

namespace gyrod::capture {

template <typename T>
class FrameQueue {
 public:
  explicit FrameQueue(std::size_t capacity) : queue_(capacity) {}

  // Producer side.
  bool try_push(const T& item) { return queue_.try_enqueue(item); }
  bool push(const T& item, std::chrono::microseconds timeout) {
    return queue_.wait_enqueue_timed(item, static_cast<std::int64_t>(timeout.count()));
  }

  // Consumer side.
  bool try_pop(T& item) { return queue_.try_dequeue(item); }
  bool pop(T& item, std::chrono::microseconds timeout) {
    return queue_.wait_dequeue_timed(item, static_cast<std::int64_t>(timeout.count()));
  }

  [[nodiscard]] std::size_t size_approx() const { return queue_.size_approx(); }
  [[nodiscard]] std::size_t capacity() const { return queue_.max_capacity(); }

 private:
  moodycamel::BlockingReaderWriterCircularBuffer<T> queue_;
};

}  // namespace gyrod::capture
