#include "bench_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim/measurement_simulator.hpp"

namespace gyrod::capture::bench {

std::vector<cv::Mat> simulator_frames(int distinct, const char* scene) {
  sim::SimulationParams p;
  sim::apply_scene_preset(p.scene, scene);
  p.timing.duration_s = 60.0;
  sim::MeasurementSimulator simulator(p);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < distinct; ++i) {
    cv::Mat image;
    simulator.render(*simulator.frame(i * 7), image);
    frames.push_back(image.clone());
  }
  return frames;
}

CycledSource::CycledSource(std::vector<cv::Mat> frames, std::int64_t count, double fps)
    : frames_(std::move(frames)),
      count_(count),
      fps_(fps),
      format_(packed_format(PixelFormat::grey, static_cast<std::uint32_t>(frames_.front().cols),
                            static_cast<std::uint32_t>(frames_.front().rows))) {}

bool CycledSource::next(SourceFrame& frame) {
  if (next_ >= count_) return false;
  const cv::Mat& image = frames_[static_cast<std::size_t>(next_ % static_cast<std::int64_t>(frames_.size()))];
  frame.bytes.resize(image.total());
  std::memcpy(frame.bytes.data(), image.data, image.total());
  frame.sequence = next_;
  frame.timestamp_us = std::llround(static_cast<double>(next_) * 1e6 / fps_);
  ++next_;
  return true;
}

double quantile(std::vector<double>& samples, double q) {
  std::sort(samples.begin(), samples.end());
  const auto index = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(samples.size() - 1));
  return samples[index];
}

}  // namespace gyrod::capture::bench
