#include "capture/simulator_source.hpp"

#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>

#include "capture/timestamp_source.hpp"

namespace gyrod::capture {

SimulatorSource::SimulatorSource(const sim::SimulationParams& params) : simulator_(params) {
  format_ = packed_format(PixelFormat::grey, static_cast<std::uint32_t>(params.scene.width_px),
                          static_cast<std::uint32_t>(params.scene.height_px));
}

bool SimulatorSource::next(SourceFrame& frame) {
  const auto f = simulator_.next();
  if (!f) return false;
  frame.bytes.resize(static_cast<std::size_t>(format_.width_px) * format_.height_px);
  // Render straight into the frame's bytes: the renderer reuses a Mat of the right size.
  image_ =
      cv::Mat(static_cast<int>(format_.height_px), static_cast<int>(format_.width_px), CV_8UC1, frame.bytes.data());
  simulator_.render(*f, image_);
  if (image_.data != frame.bytes.data()) {  // the renderer chose its own buffer: copy
    image_.copyTo(cv::Mat(image_.size(), CV_8UC1, frame.bytes.data()));
  }
  frame.sequence = f->sequence;
  frame.timestamp_us = std::llround(f->t_s * 1e6);
  frame.timestamp_flags = timestamp_flags(TimestampSource::mid_exposure);  // the simulator's t_s
  return true;
}

std::string SimulatorSource::describe() const {
  const auto& p = simulator_.params();
  char text[128];
  std::snprintf(text, sizeof text, "simulator (%dx%d, %.3g fps, %.0f s, seed %llu)", p.scene.width_px,
                p.scene.height_px, p.timing.fps, p.timing.duration_s, static_cast<unsigned long long>(p.seed));
  return text;
}

}  // namespace gyrod::capture
