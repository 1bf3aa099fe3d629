#pragma once
// The one-way handoff between two threads: a bounded lock-free single-producer /
// single-consumer queue (moodycamel::ReaderWriterQueue, Debian's
// libreaderwriterqueue-dev) plus an eventfd that wakes a consumer sleeping in
// epoll/poll. Why this and not a mutex and a condition variable: the producer (the
// processing thread) must never wait for the consumer (the socket thread), not even
// for a lock the consumer holds while it serialises for fifty clients. try_push() does
// not block and does not allocate: when the queue is full the item is refused and the
// caller counts it. push() is for rare control items that must not be lost: it may
// allocate a new block, but it never blocks either.

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <optional>

#include <sys/eventfd.h>
#include <unistd.h>

#include "capture/moodycamel_queues.hpp"
#include "capture/unique_fd.hpp"
#include "core/error.hpp"

namespace gyrod::daemon {

template <typename T>
class Handoff {
 public:
  explicit Handoff(std::size_t capacity) : queue_(capacity), wake_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
    if (!wake_) throw SystemError("eventfd for the handoff", errno);
  }

  /// Producer. False if the queue is full (nothing was queued).
  bool try_push(T&& item) {
    if (!queue_.try_enqueue(std::move(item))) {
      refused_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    wake();
    return true;
  }
  /// Producer, for items that must not be dropped; may allocate, never blocks.
  void push(T&& item) {
    queue_.enqueue(std::move(item));
    wake();
  }

  /// Consumer. The next item, if any; never blocks.
  bool try_pop(T& out) { return queue_.try_dequeue(out); }
  /// Consumer: the fd to poll for POLLIN; call drain_wakeups() when it fires.
  [[nodiscard]] int wake_fd() const { return wake_.get(); }
  void drain_wakeups() {
    std::uint64_t count = 0;
    [[maybe_unused]] const ssize_t n = ::read(wake_.get(), &count, sizeof count);
  }

  /// Items refused by try_push so far (any thread).
  [[nodiscard]] std::uint64_t refused() const { return refused_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::size_t size_approx() const { return queue_.size_approx(); }

 private:
  void wake() {
    const std::uint64_t one = 1;
    // Non-blocking: EAGAIN means the counter is saturated, i.e. a wakeup is pending anyway.
    [[maybe_unused]] const ssize_t n = ::write(wake_.get(), &one, sizeof one);
  }

  moodycamel::ReaderWriterQueue<T> queue_;
  capture::UniqueFd wake_;
  std::atomic<std::uint64_t> refused_{0};
};

}  // namespace gyrod::daemon
