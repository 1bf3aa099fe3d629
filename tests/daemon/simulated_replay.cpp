#include "tests/daemon/simulated_replay.hpp"

#include <sstream>

#include "capture/image_sequence_writer.hpp"

namespace gyrod::daemon::testing {

std::vector<sim::SimulatedFrame> render_image_sequence(const std::string& dir, const sim::SimulationParams& params) {
  sim::MeasurementSimulator simulator(params);
  capture::image_sequence::Writer writer(dir, capture::image_sequence::ImageFormat::jpeg, 92);
  std::vector<sim::SimulatedFrame> frames;
  cv::Mat image;
  while (const auto frame = simulator.next()) {
    simulator.render(*frame, image);
    writer.write(image, frame->sequence, frame->t_s);
    frames.push_back(*frame);
  }
  return frames;
}

std::string scene_toml(const sim::SceneParams& scene) {
  std::ostringstream out;
  out << "[scale]\nzero_px = " << scene.scale.zero_px << "\npx_per_incr = " << scene.scale.px_per_incr
      << "\nsign = " << scene.scale.sign << "\n[pointer]\nrows = [" << scene.pointer_top_px << ", "
      << scene.pointer_bottom_px << "]\n";
  return out.str();
}

}  // namespace gyrod::daemon::testing
