#include "daemon/frame_ring.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <type_traits>

#include <sys/mman.h>
#include <unistd.h>

#include "core/error.hpp"

namespace gyrod::daemon {

namespace {

// What precedes each payload in the ring. Copied with memcpy (no alignment assumed).
struct StoredHeader {
  std::uint32_t entry_bytes = 0;  ///< header + payload + padding; 0 marks a wrap to the ring's start
  std::uint32_t kind = 0;
  std::uint64_t job = 0;
  capture::FrameFormat format;
  std::uint32_t flags = 0;
  std::uint32_t device_sequence = 0;
  std::int64_t driver_timestamp_sec = 0;
  std::int64_t driver_timestamp_usec = 0;
  std::int64_t sequence = 0;
  std::int64_t timestamp_us = 0;
  std::uint64_t payload_bytes = 0;
  capture::TimestampSource timestamp_source = capture::TimestampSource::unknown;
};
static_assert(std::is_trivially_copyable_v<StoredHeader>);

constexpr std::size_t align8(std::size_t n) {
  return (n + 7) & ~std::size_t{7};
}
constexpr std::size_t kHeaderBytes = align8(sizeof(StoredHeader));

}  // namespace

FrameRing::FrameRing(std::size_t capacity_bytes) {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  capacity_ = (std::max(capacity_bytes, page) + page - 1) / page * page;
  void* p = ::mmap(nullptr, capacity_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED)
    throw SystemError("mmap of the recorder's frame ring (" + std::to_string(capacity_) + " bytes)", errno);
  memory_ = static_cast<std::byte*>(p);
}

FrameRing::~FrameRing() {
  ::munmap(memory_, capacity_);
}

std::size_t FrameRing::max_payload_bytes() const {
  return (capacity_ / 2 - kHeaderBytes) & ~std::size_t{7};
}

bool FrameRing::try_push(const Tag& tag, const capture::RawBuffer& raw) {
  const std::size_t payload = raw.bytes.size();
  if (payload > max_payload_bytes()) return false;
  const std::size_t need = align8(kHeaderBytes + payload);
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  const std::uint64_t tail = tail_.load(std::memory_order_acquire);
  const std::size_t pos = head % capacity_;
  const std::size_t to_end = capacity_ - pos;  // a positive multiple of 8
  const std::size_t skip = to_end < need ? to_end : 0;
  if (head - tail + skip + need > capacity_) return false;
  if (skip > 0) {
    const std::uint32_t wrap = 0;
    std::memcpy(memory_ + pos, &wrap, sizeof wrap);
  }
  StoredHeader h;
  h.entry_bytes = static_cast<std::uint32_t>(need);
  h.kind = tag.kind;
  h.job = tag.job;
  h.format = raw.format;
  h.flags = raw.flags;
  h.device_sequence = raw.device_sequence;
  h.driver_timestamp_sec = raw.driver_timestamp_sec;
  h.driver_timestamp_usec = raw.driver_timestamp_usec;
  h.sequence = raw.sequence;
  h.timestamp_us = raw.timestamp_us;
  h.payload_bytes = payload;
  h.timestamp_source = raw.timestamp_source;
  std::byte* at = memory_ + (head + skip) % capacity_;
  std::memcpy(at, &h, sizeof h);
  if (payload > 0) std::memcpy(at + kHeaderBytes, raw.bytes.data(), payload);
  head_.store(head + skip + need, std::memory_order_release);
  return true;
}

bool FrameRing::peek(Entry& out) {
  const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
  const std::uint64_t head = head_.load(std::memory_order_acquire);
  if (tail == head) return false;
  std::size_t pos = tail % capacity_;
  std::uint32_t entry_bytes = 0;
  std::memcpy(&entry_bytes, memory_ + pos, sizeof entry_bytes);
  std::size_t skip = 0;
  if (entry_bytes == 0) {  // the producer wrapped: the entry is at the start
    skip = capacity_ - pos;
    pos = 0;
  }
  StoredHeader h;
  std::memcpy(&h, memory_ + pos, sizeof h);
  out.tag = {h.kind, h.job};
  out.raw.format = h.format;
  out.raw.bytes = std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(memory_ + pos + kHeaderBytes),
                                                static_cast<std::size_t>(h.payload_bytes));
  out.raw.flags = h.flags;
  out.raw.device_sequence = h.device_sequence;
  out.raw.driver_timestamp_sec = h.driver_timestamp_sec;
  out.raw.driver_timestamp_usec = h.driver_timestamp_usec;
  out.raw.sequence = h.sequence;
  out.raw.timestamp_us = h.timestamp_us;
  out.raw.timestamp_source = h.timestamp_source;
  peeked_bytes_ = skip + h.entry_bytes;
  return true;
}

void FrameRing::pop() {
  tail_.store(tail_.load(std::memory_order_relaxed) + peeked_bytes_, std::memory_order_release);
  peeked_bytes_ = 0;
}

void FrameRing::discard() {
  ::madvise(memory_, capacity_, MADV_DONTNEED);
}

bool FrameRing::prefault() {
  (void)::madvise(memory_, capacity_, MADV_POPULATE_WRITE);  // EINVAL before Linux 5.14: the writes below do it
  if (!empty()) return false;
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  for (std::size_t at = 0; at < capacity_; at += page) memory_[at] = std::byte{0};
  return true;
}

bool FrameRing::empty() const {
  return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire);
}

}  // namespace gyrod::daemon
