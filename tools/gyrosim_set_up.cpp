#include "tools/gyrosim_set_up.hpp"

#include <cerrno>
#include <cstdio>
#include <fstream>

#include "capture/image_sequence_writer.hpp"
#include "core/error.hpp"
#include "sim/params_json.hpp"

namespace gyrod::tools {

namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw SystemError("cannot write " + file.string(), errno != 0 ? errno : EIO);
}

}  // namespace

nlohmann::json write_set_up(const sim::SetUpSpec& spec, const fs::path& directory,
                            capture::image_sequence::ImageFormat format, int jpeg_quality,
                            const std::function<void(const std::string&)>& progress) {
  const auto plan = sim::plan_set_up(spec);  // validates the instrument first
  for (const char* mine : {"setup.toml", "truth.json"}) {
    if (fs::exists(directory / mine)) {
      throw InputError((directory / mine).string() +
                       " already exists: choose an empty directory (an earlier set-up is never overwritten)");
    }
  }
  fs::create_directories(directory);
  cv::Mat image;
  for (const sim::SimulatedMeasurement& m : plan) {
    sim::MeasurementSimulator simulator(m.params);
    capture::image_sequence::Writer writer(directory / m.name, format, jpeg_quality);
    std::ofstream truth(directory / m.name / "truth.csv");
    truth << "file,t,u_incr,x_px\n";
    write_text(directory / m.name / "sim.json", sim::to_json(m.params).dump(2) + "\n");
    std::int64_t frames = 0;
    while (auto frame = simulator.next()) {
      simulator.render(*frame, image);
      const std::string name = writer.write(image, frame->sequence, frame->t_s);
      char row[128];
      std::snprintf(row, sizeof row, "%s,%.6f,%.9f,%.6f\n", name.c_str(), frame->true_t_s, frame->true_position_incr,
                    frame->true_pointer_x_px);
      truth << row;
      ++frames;
    }
    truth.close();
    if (!truth) throw SystemError("cannot write " + (directory / m.name / "truth.csv").string(), EIO);
    if (progress) {
      char line[200];
      std::snprintf(line, sizeof line, "%-10s %-9s %6lld frames, %.0f s at %.3g fps, mean %+.5f incr", m.name.c_str(),
                    m.kind.c_str(), static_cast<long long>(frames), m.params.timing.duration_s, m.params.timing.fps,
                    m.params.signal.mean_incr);
      progress(line);
    }
  }
  std::string csv = "t_s,hz_gon\n";
  for (const auto& r : sim::set_up_readings(spec)) {
    char row[64];
    std::snprintf(row, sizeof row, "%.3f,%.5f\n", r.t_s, r.hz_gon);  // as a surveyor types them: 0.01 mgon
    csv += row;
  }
  write_text(directory / "tracking-readings.csv", csv);
  write_text(directory / "setup.toml", sim::set_up_file_text(spec, "tracking-readings.csv"));
  nlohmann::json truth = sim::set_up_truth(spec);
  write_text(directory / "truth.json", truth.dump(2) + "\n");
  return truth;
}

}  // namespace gyrod::tools
