#pragma once
// A frame on the processing thread: an 8-bit grey view, the pipeline's sequence number
// and timestamp, the frames lost so far, and the raw buffer (for recordings). Move-only;
// it holds a driver buffer, which goes back to the driver when the frame is released
// or destroyed. Release frames on the thread that pops them. A frame may outlive its
// Capture: it shares the buffers' lease, so its pixels stay mapped until it is gone
// (the buffer then no longer goes back to any driver).

#include <cstdint>
#include <memory>

#include <opencv2/core/mat.hpp>

#include "capture/raw_buffer.hpp"
#include "codec/row_bands.hpp"

namespace gyrod::capture {

class Capture;
class BufferLease;

class Frame {
 public:
  Frame() = default;
  Frame(Frame&& other) noexcept { *this = std::move(other); }
  Frame& operator=(Frame&& other) noexcept;
  Frame(const Frame&) = delete;
  Frame& operator=(const Frame&) = delete;
  ~Frame() { release(); }

  [[nodiscard]] bool valid() const { return lease_ != nullptr; }
  /// CV_8UC1; rows may be padded (step >= cols). Valid until release().
  [[nodiscard]] const cv::Mat& grey() const { return grey_; }
  /// The rows of grey() that hold the image (Capture::set_decode_rows): empty, all of
  /// them; else the others are kOutsideBandDn (capture/grey_decoder.hpp).
  [[nodiscard]] const codec::RowBands& decoded_rows() const { return decoded_rows_; }
  /// Rebased: 0 for the first frame of the capture; gaps are lost frames.
  [[nodiscard]] std::int64_t sequence() const { return raw_.sequence; }
  /// Seconds on the driver's monotonic clock (start of exposure for uvcvideo); for a
  /// replay, the recording's own timestamps.
  [[nodiscard]] double timestamp_s() const { return static_cast<double>(raw_.timestamp_us) * 1e-6; }
  /// Frames lost since the capture started, up to this one.
  [[nodiscard]] std::int64_t frames_lost() const { return lost_; }
  [[nodiscard]] const RawBuffer& raw() const { return raw_; }

  /// Hands the buffer back to the driver now (also done by the destructor).
  void release();

 private:
  friend class Capture;
  std::shared_ptr<BufferLease> lease_;
  std::uint64_t generation_ = 0;
  std::uint32_t index_ = 0;
  int slot_ = -1;
  cv::Mat grey_;
  codec::RowBands decoded_rows_;
  RawBuffer raw_;
  std::int64_t lost_ = 0;
};

}  // namespace gyrod::capture
