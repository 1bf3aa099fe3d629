#pragma once
// A fake device's frames rendered live by the simulator (sim::MeasurementSimulator), as
// GREY with the simulator's own times and sequence numbers (its lost frames are gaps).

#include <opencv2/core/mat.hpp>

#include "capture/frame_source.hpp"
#include "sim/measurement_simulator.hpp"

namespace gyrod::capture {

class SimulatorSource final : public FrameSource {
 public:
  /// Throws InputError naming the first bad simulation parameter.
  explicit SimulatorSource(const sim::SimulationParams& params);

  [[nodiscard]] FrameFormat format() const override { return format_; }
  [[nodiscard]] double nominal_fps() const override { return simulator_.params().timing.fps; }
  bool next(SourceFrame& frame) override;
  [[nodiscard]] std::string describe() const override;

 private:
  sim::MeasurementSimulator simulator_;
  FrameFormat format_;
  cv::Mat image_;
};

}  // namespace gyrod::capture
