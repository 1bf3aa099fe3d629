#include "capture/buffer_lease.hpp"

#include <cerrno>
#include <cstring>
#include <string>

#include <sys/eventfd.h>
#include <unistd.h>

#include "core/error.hpp"

namespace gyrod::capture {

BufferLease::BufferLease(std::unique_ptr<DeviceIo> io, std::size_t returns, std::size_t slots)
    : io_(std::move(io)),
      returns_(returns),
      wake_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
      slots_(slots),
      slot_busy_(slots, false) {
  if (!wake_.valid()) throw SystemError(std::string("eventfd: ") + std::strerror(errno), errno);
}

void BufferLease::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto n = ::write(wake_.get(), &one, sizeof one);
}

void BufferLease::want_wake_on_return(bool want) {
  if (want) {
    return_signal_.fetch_or(1U, std::memory_order_acq_rel);
  } else {
    return_signal_.fetch_and(~1U, std::memory_order_acq_rel);
  }
}

int BufferLease::acquire_slot() {
  for (std::size_t i = 0; i < slot_busy_.size(); ++i) {
    if (!slot_busy_[i]) {
      slot_busy_[i] = true;
      return static_cast<int>(i);
    }
  }
  return -1;
}

void BufferLease::give_back(std::uint64_t generation, std::uint32_t index, int slot) {
  if (slot >= 0) slot_busy_[static_cast<std::size_t>(slot)] = false;
  if (!open_.load(std::memory_order_acquire)) return;  // nobody re-queues any more; the lease unmaps
  returns_.try_push({generation, index});              // sized for every buffer that can be out
  // The capture thread sets the flag before it looks at the queue, and this pushes
  // before it looks at the flag: both read-modify-write one word, so no return is missed.
  if ((return_signal_.fetch_add(2U, std::memory_order_acq_rel) & 1U) != 0) wake();
}

}  // namespace gyrod::capture
