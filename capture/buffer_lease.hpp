#pragma once
// What a Frame holds on to: the device (it does the munmap), every set of mmap'd
// buffers that still has frames out, the return path to the capture thread and the
// processing side's decode slots. The Capture and each Frame it hands out share it
// (a Frame copies one shared_ptr: a reference count, no allocation), so a Frame that
// outlives its Capture still reads mapped pixels, its late release is a no-op, and the
// last holder unmaps the buffers and closes the device.

#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "capture/device_io.hpp"
#include "capture/frame_queue.hpp"
#include "capture/mapped_buffers.hpp"
#include "capture/unique_fd.hpp"

namespace gyrod::capture {

class BufferLease {
 public:
  struct Return {
    std::uint64_t generation = 0;
    std::uint32_t index = 0;
  };

  /// `returns`: room for every buffer that can be out at once; `slots`: decode outputs.
  /// Throws SystemError if the eventfd cannot be created.
  BufferLease(std::unique_ptr<DeviceIo> io, std::size_t returns, std::size_t slots);
  BufferLease(const BufferLease&) = delete;
  BufferLease& operator=(const BufferLease&) = delete;
  ~BufferLease() = default;

  [[nodiscard]] DeviceIo& io() { return *io_; }
  /// Readable when a buffer came back (while the capture thread asked for it) or on stop.
  [[nodiscard]] int wake_fd() const { return wake_.get(); }
  void wake();

  // Capture thread.
  /// Asks releases to wake the capture thread (the driver is short of buffers) or not.
  /// The flag and the release count share one word, so no return is missed.
  void want_wake_on_return(bool want);
  bool take_return(Return& r) { return returns_.try_pop(r); }
  /// Buffer sets whose device session ended while frames were still out; unmapped
  /// when the last of those comes back or, at the latest, with the lease.
  std::vector<std::unique_ptr<MappedBuffers>>& retired() { return retired_; }
  /// The capture thread has ended: releases from now on only drop the reference.
  void close() { open_.store(false, std::memory_order_release); }

  // Processing thread (Frames).
  /// A free decode slot, marked busy; -1 if all are taken.
  int acquire_slot();
  [[nodiscard]] cv::Mat& slot(int index) { return slots_[static_cast<std::size_t>(index)]; }
  /// Buffer `index` of `generation` (and decode slot `slot`, if >= 0) is free again.
  void give_back(std::uint64_t generation, std::uint32_t index, int slot);

 private:
  std::unique_ptr<DeviceIo> io_;  // first: destroyed last, after every mapping is gone
  std::vector<std::unique_ptr<MappedBuffers>> retired_;
  FrameQueue<Return> returns_;
  UniqueFd wake_;
  // Bit 0: the capture thread wants a wake-up on return. Releases add 2.
  std::atomic<std::uint32_t> return_signal_{1};
  std::atomic<bool> open_{true};
  std::vector<cv::Mat> slots_;
  std::vector<bool> slot_busy_;
};

}  // namespace gyrod::capture
