#pragma once
// Shared by the capture benchmarks: realistic frames (the simulator's display,
// 640x480) cycled by a fake-device source, so the fake's own work stays small.

#include <cstdint>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "capture/frame_source.hpp"

namespace gyrod::capture::bench {

/// `distinct` simulator frames of `scene` (640x480; "hard": noise, flicker, JPEG texture).
std::vector<cv::Mat> simulator_frames(int distinct, const char* scene = "hard");

/// Cycles pre-rendered GREY frames at `fps`, `count` frames in all.
class CycledSource final : public FrameSource {
 public:
  CycledSource(std::vector<cv::Mat> frames, std::int64_t count, double fps);
  [[nodiscard]] FrameFormat format() const override { return format_; }
  [[nodiscard]] double nominal_fps() const override { return fps_; }
  bool next(SourceFrame& frame) override;
  [[nodiscard]] std::string describe() const override { return "cycled simulator frames"; }

 private:
  std::vector<cv::Mat> frames_;
  std::int64_t count_;
  double fps_;
  FrameFormat format_;
  std::int64_t next_ = 0;
};

/// Median and a high quantile of samples (sorted in place).
double quantile(std::vector<double>& samples, double q);

}  // namespace gyrod::capture::bench
