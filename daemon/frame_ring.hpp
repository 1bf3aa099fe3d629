#pragma once
// A bounded single-producer/single-consumer ring of frames, for the recorder: the
// processing thread copies a raw buffer and its header in (one memcpy, ~30 us for a
// 300 kB frame; no allocation, no lock, never a wait: a frame that does not fit is
// refused), the recorder's thread reads it in place and hands the payload straight to
// writev. Entries are contiguous: one that would cross the end of the buffer starts
// over at its beginning (a wrap marker says so), so a payload is never split.
//
// The memory is one anonymous mapping made once, by the consumer; discard() gives its
// pages back to the kernel (MADV_DONTNEED) while the producer is known to be idle, so
// an idle recorder costs no resident memory, and prefault() makes them resident again
// before the producer needs them: a copy into pages not yet resident pays the page
// faults and zero-fill on the producer's thread (measured on a loaded 2-core VM: ~0.5-2 ms
// instead of ~20-60 us per 300 kB frame; bench/daemon/record_bench.cpp).
//
// Why not moodycamel's queue of frame-sized slots: frames vary (MJPEG 30 kB, GREY
// 300 kB, YUYV 600 kB); a byte ring holds ten times more MJPEG frames in the same
// memory, which is what rides out an SD card's 100 ms write stalls.

#include <atomic>
#include <cstddef>
#include <cstdint>

#include "capture/raw_buffer.hpp"

namespace gyrod::daemon {

class FrameRing {
 public:
  /// What an entry carries besides the frame.
  struct Tag {
    std::uint32_t kind = 0;  ///< the caller's: recording frame, snapshot, ...
    std::uint64_t job = 0;   ///< the caller's: which recording or snapshot it belongs to
  };
  struct Entry {
    Tag tag;
    capture::RawBuffer raw;  ///< `bytes` points into the ring until pop()
  };

  /// Maps `capacity_bytes` (rounded up to pages). Throws SystemError.
  explicit FrameRing(std::size_t capacity_bytes);
  ~FrameRing();
  FrameRing(const FrameRing&) = delete;
  FrameRing& operator=(const FrameRing&) = delete;

  /// Producer. False if the frame does not fit now (the ring is full) or ever (larger
  /// than max_payload_bytes()); nothing was written then.
  bool try_push(const Tag& tag, const capture::RawBuffer& raw);

  /// Consumer. The oldest entry, if any; it stays valid until pop().
  bool peek(Entry& out);
  /// Consumer. Frees the entry peek() returned.
  void pop();

  /// Consumer, while the producer pushes nothing: returns the pages to the kernel.
  void discard();
  /// Consumer, while the producer pushes nothing until the consumer tells it to (after
  /// this returns): makes every page resident now, so the producer's copies take no page
  /// faults. MADV_POPULATE_WRITE maps the pages; if the ring is empty each page is also
  /// written once, because under a hypervisor that backs guest memory lazily (this
  /// machine) only a write makes the host fault it in. False if the ring was not empty
  /// (its entries are untouched; pages are only mapped, where the kernel can, >= 5.14).
  bool prefault();

  [[nodiscard]] bool empty() const;
  [[nodiscard]] std::size_t capacity_bytes() const { return capacity_; }
  /// The largest payload an entry can hold (half the ring, so two always fit).
  [[nodiscard]] std::size_t max_payload_bytes() const;

 private:
  std::byte* memory_ = nullptr;
  std::size_t capacity_ = 0;
  std::atomic<std::uint64_t> head_{0};  ///< bytes ever written (producer)
  std::atomic<std::uint64_t> tail_{0};  ///< bytes ever freed (consumer)
  std::uint64_t peeked_bytes_ = 0;      ///< consumer: size of the entry peek() returned, with any wrap before it
};

}  // namespace gyrod::daemon
