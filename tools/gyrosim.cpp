// gyrosim: writes a simulated gyro measurement to disk as an image-sequence directory
// (docs/image-sequence.md) plus its ground truth:
//   frames.csv (file,t)  000000.png ...  truth.csv (file,t,u_incr,x_px)  sim.json
// Every scene parameter (docs/simulator.md) is reachable with --set and --params.
// or, with --set-up DIR, a whole set-up from one instrument (tools/gyrosim_set_up.hpp).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "capture/image_sequence_writer.hpp"
#include "core/error.hpp"
#include "sim/measurement_simulator.hpp"
#include "sim/params_json.hpp"
#include "tools/gyrosim_set_up.hpp"

namespace {

namespace fs = std::filesystem;
using gyrod::InputError;
namespace image_sequence = gyrod::capture::image_sequence;

struct Options {
  fs::path out;
  std::string signal = "gyro";
  std::string scene = "clean";
  double duration_s = -1.0;
  double fps = -1.0;
  std::uint64_t seed = 1;
  bool seed_given = false;
  std::string size;
  std::string format = "png";
  int jpeg_quality = 90;
  std::vector<fs::path> params_files;
  std::vector<std::string> overrides;
  bool print_params = false;
  bool quiet = false;
  fs::path set_up;
  double tape_duration_s = -1.0;
  double tracking_duration_s = -1.0;
  double tracking_fps = -1.0;
  int readings = 16;
};

image_sequence::ImageFormat image_format(const std::string& name) {
  return name == "png"   ? image_sequence::ImageFormat::png
         : name == "jpg" ? image_sequence::ImageFormat::jpeg
                         : image_sequence::ImageFormat::pgm;
}

int run_set_up(const Options& o) {
  gyrod::sim::SetUpSpec spec;
  if (!o.size.empty()) {
    int w = 0;
    int h = 0;
    char tail = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 64 || h < 48) {
      throw InputError("--size '" + o.size + "' must look like 320x240 (at least 64x48)");
    }
    spec.width_px = w;
    spec.height_px = h;
  }
  if (o.fps > 0.0) spec.fps = spec.tracking_fps = o.fps;
  if (o.tracking_fps > 0.0) spec.tracking_fps = o.tracking_fps;
  if (o.duration_s > 0.0) spec.gyro_duration_s = o.duration_s;
  if (o.tape_duration_s > 0.0) spec.tape_duration_s = o.tape_duration_s;
  if (o.tracking_duration_s > 0.0) spec.tracking_duration_s = o.tracking_duration_s;
  spec.readings.count = o.readings;
  if (o.seed_given) spec.seed = o.seed;
  const auto progress = [&o](const std::string& line) {
    if (!o.quiet) std::fprintf(stderr, "gyrosim: %s\n", line.c_str());
  };
  const nlohmann::json truth =
      gyrod::tools::write_set_up(spec, o.set_up, image_format(o.format), o.jpeg_quality, progress);
  const auto& r = truth.at("results");
  std::printf("gyrosim: wrote a simulated set-up (tape zero, two settings, tracking, azimuth) to %s\n",
              o.set_up.c_str());
  std::printf(
      "  instrument: NOTES.md's consistent parameter set at latitude %.2f deg, C %.5f gon/incr, t_m %.5f incr\n",
      spec.instrument.latitude_deg, spec.instrument.c_gon_per_incr, spec.instrument.t_m_incr);
  std::printf("  truth: 1 + kT/kK %.7f, alpha_K %.5f gon, W %.5f gon (truth.json has every constant)\n",
              r.at("one_plus_kt_kk").get<double>(), r.at("alpha_k_gon").get<double>(), r.at("w_gon").get<double>());
  std::printf(
      "  files: setup.toml (the set file), tracking-readings.csv, truth.json and one directory per measurement\n");
  std::printf("next: gyroctl evaluate %s/setup.toml -o %s/set.json --state-dir %s/results\n", o.set_up.c_str(),
              o.set_up.c_str(), o.set_up.c_str());
  return 0;
}

gyrod::sim::SimulationParams build_params(const Options& o) {
  gyrod::sim::SimulationParams p;
  gyrod::sim::apply_signal_preset(p, o.signal);
  gyrod::sim::apply_scene_preset(p.scene, o.scene);
  if (!o.size.empty()) {
    int w = 0;
    int h = 0;
    char tail = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d%c", &w, &h, &tail) != 2) {
      throw InputError("--size '" + o.size + "' must look like 1280x720");
    }
    p.scene.width_px = w;
    p.scene.height_px = h;
    p.scene.scale.zero_px = w / 2.0;  // keep the scale centred
  }
  if (o.duration_s >= 0.0) p.timing.duration_s = o.duration_s;
  if (o.fps > 0.0) p.timing.fps = o.fps;
  if (o.seed_given) p.seed = o.seed;
  for (const auto& file : o.params_files) {
    std::ifstream in(file);
    if (!in) {
      throw InputError("cannot read parameter file " + file.string());
    }
    nlohmann::json patch = nlohmann::json::parse(in, nullptr, false);
    if (patch.is_discarded()) {
      throw InputError(file.string() + " is not valid JSON");
    }
    gyrod::sim::apply_json(p, patch);
  }
  for (const auto& assignment : o.overrides) {
    gyrod::sim::apply_override(p, assignment);
  }
  return p;
}

// The scene's field effects in words, for the summary (empty for the clean and hard scenes).
std::string field_effects(const gyrod::sim::SceneParams& s) {
  std::string out;
  char item[160];
  auto add = [&](const char* format, auto... values) {
    if constexpr (sizeof...(values) == 0) {
      out += format;  // a text without arguments is not a format (-Wformat-security)
    } else {
      std::snprintf(item, sizeof item, format, values...);
      out += item;
    }
  };
  if (s.distortion.k1 != 0.0 || s.distortion.k2 != 0.0) {
    add(" distortion k1 %+.3f k2 %+.3f about centre %+.0f/%+.0f px;", s.distortion.k1, s.distortion.k2,
        s.distortion.centre_dx_px, s.distortion.centre_dy_px);
  }
  if (s.eyepiece.radius_px > 0.0) add(" eyepiece circle r %.0f px;", s.eyepiece.radius_px);
  if (s.camera_roll_rad != 0.0) add(" roll %.4f rad;", s.camera_roll_rad);
  if (s.graduation.error_incr > 0.0) add(" graduation error <= %.3f incr;", s.graduation.error_incr);
  if (s.pointer_shape.kind == gyrod::sim::PointerKind::bar) add(" bar pointer %.1f px;", s.pointer_shape.bar_width_px);
  if (s.pointer_shape.kind == gyrod::sim::PointerKind::shadowed) add(" shadowed pointer;");
  if (s.camera_step_px != 0.0) add(" camera step %+.2f px at %.0f s;", s.camera_step_px, s.camera_step_time_s);
  if (s.camera_drift_px_per_s != 0.0) add(" drift %+.2e px/s;", s.camera_drift_px_per_s);
  if (s.camera_thermal_drift_px != 0.0) {
    add(" thermal drift %+.2f px (tau %.0f s);", s.camera_thermal_drift_px, s.camera_thermal_tau_s);
  }
  if (!out.empty()) out.pop_back();
  return out;
}

int run(const Options& o) {
  const auto params = build_params(o);
  if (o.print_params) {
    std::cout << gyrod::sim::to_json(params).dump(2) << '\n';
    return 0;
  }
  gyrod::sim::MeasurementSimulator simulator(params);  // validates everything first
  const auto format = image_format(o.format);
  for (const char* mine : {"truth.csv", "sim.json"}) {
    if (fs::exists(o.out / mine)) {
      throw InputError((o.out / mine).string() +
                       " already exists: choose an empty directory (an earlier simulation "
                       "is never overwritten)");
    }
  }
  image_sequence::Writer writer(o.out, format, o.jpeg_quality);

  std::ofstream truth(o.out / "truth.csv");
  truth << "file,t,u_incr,x_px\n";
  {
    std::ofstream json(o.out / "sim.json");
    json << gyrod::sim::to_json(params).dump(2) << '\n';
  }

  cv::Mat image;
  double u_min = 1e300;
  double u_max = -1e300;
  double t_last = 0.0;
  std::int64_t frames = 0;
  while (auto frame = simulator.next()) {
    simulator.render(*frame, image);
    const std::string name = writer.write(image, frame->sequence, frame->t_s);
    char row[128];
    std::snprintf(row, sizeof row, "%s,%.6f,%.9f,%.6f\n", name.c_str(), frame->true_t_s, frame->true_position_incr,
                  frame->true_pointer_x_px);
    truth << row;
    u_min = std::min(u_min, frame->true_position_incr);
    u_max = std::max(u_max, frame->true_position_incr);
    t_last = frame->t_s;
    ++frames;
    if (!o.quiet && frames % 250 == 0) {
      std::fprintf(stderr, "\rgyrosim: %lld frames, t = %.1f s", static_cast<long long>(frames), t_last);
    }
  }
  truth.flush();
  if (!truth) {
    throw gyrod::SystemError("cannot write " + (o.out / "truth.csv").string(), errno);
  }
  const auto& s = params.signal;
  if (!o.quiet) std::fprintf(stderr, "\n");
  std::printf("gyrosim: wrote %lld frames (%lld lost) of a simulated '%s' measurement to %s\n",
              static_cast<long long>(frames), static_cast<long long>(simulator.nominal_frame_count() - frames),
              o.signal.c_str(), o.out.c_str());
  std::printf("  scene '%s' %dx%d, %.3g fps, %.1f s, %s frames, seed %llu\n", o.scene.c_str(), params.scene.width_px,
              params.scene.height_px, params.timing.fps, t_last, o.format.c_str(),
              static_cast<unsigned long long>(params.seed));
  std::printf(
      "  truth: mean b = %.5f incr, A = %.4f incr, omega = %.8f rad/s (period %.1f s), "
      "damping = %.3g 1/s\n",
      s.mean_incr, s.main.amplitude_incr, s.main.omega_rad_s, 2.0 * 3.14159265358979 / s.main.omega_rad_s,
      s.main.damping_per_s);
  std::printf("  pointer travelled %.3f .. %.3f incr; scale zero at %.2f px, %.4f px/incr, sign %+d\n", u_min, u_max,
              params.scene.scale.zero_px, params.scene.scale.px_per_incr, params.scene.scale.sign);
  const std::string effects = field_effects(params.scene);
  if (!effects.empty()) {
    std::printf("  field effects:%s\n", effects.c_str());
  }
  std::printf("  files: frames.csv, truth.csv, sim.json and the frames, in %s\n", o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gyrosim: render a simulated gyro scale display, as a webcam sees it, into an image-sequence\n"
      "directory with its ground truth. Deterministic by seed. Examples:\n"
      "  gyrosim --out /tmp/gyro --duration 120\n"
      "  gyrosim --out /tmp/tape --signal tape-zero --scene hard --format jpg\n"
      "  gyrosim --out /tmp/x --set scene.polarity=bright --set timing.drop_probability=0.01\n"
      "  gyrosim --out /tmp/eye --set scene.distortion.k1=-0.06 --set scene.distortion.centre_dx_px=30 \\\n"
      "          --set scene.eyepiece.radius_px=260          (barrel distortion seen through an eyepiece)\n"
      "  gyrosim --out /tmp/knock --set scene.camera_step_px=2.5 --set scene.camera_step_time_s=450\n"
      "  gyrosim --out /tmp/warm --set scene.camera_thermal_drift_px=3 --set scene.camera_thermal_tau_s=300\n"
      "  gyrosim --out /tmp/bar --set scene.pointer_shape.kind=bar --set scene.graduation.error_incr=0.02\n"
      "  gyrosim --print-params     (every parameter, its value and unit in the name)\n"
      "The scene models (distortion, eyepiece, graduation error, pointer shapes, camera motion) and\n"
      "what truth.csv means under them: docs/simulator.md.\n"
      "  gyrosim --set-up /tmp/station          (a whole set-up from one instrument, with setup.toml and truth)\n"
      "  gyrosim --set-up /tmp/ci --size 320x120 --fps 5 --duration 300 --tape-duration 120 --tracking-duration 60"};
  Options o;
  app.add_option("-o,--out", o.out, "Output directory (created; must not hold a recording yet)");
  app.add_option("--signal", o.signal, "Signal preset: gyro (Table 2 gyro set) or tape-zero")
      ->check(CLI::IsMember({"gyro", "tape-zero"}))
      ->capture_default_str();
  app.add_option("--scene", o.scene, "Scene preset: clean, or hard (ticks in the pointer rows, JPEG q75, flicker)")
      ->check(CLI::IsMember({"clean", "hard"}))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "Measurement length in seconds (default 900)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--fps", o.fps, "Frame rate (default 25)")->check(CLI::PositiveNumber);
  auto* seed = app.add_option("--seed", o.seed, "Random seed, 0 .. 2^64-1 (default 1)");
  app.add_option("--size", o.size, "Frame size WxH, e.g. 1280x720 (default 640x480)");
  app.add_option("--format", o.format, "Frame files: png (lossless), jpg or pgm")
      ->check(CLI::IsMember({"png", "jpg", "pgm"}))
      ->capture_default_str();
  app.add_option("--jpeg-quality", o.jpeg_quality, "Quality of jpg frame files")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--params", o.params_files, "JSON file(s) of parameters laid over the presets (as in sim.json)");
  app.add_option("--set", o.overrides, "Override one parameter: path.key=value (repeatable)");
  app.add_flag("--print-params", o.print_params, "Print the resulting parameters as JSON and exit");
  app.add_flag("-q,--quiet", o.quiet, "No progress on stderr");
  app.add_option("--set-up", o.set_up,
                 "Render a whole set-up from one instrument (tape zero, two settings, tracking with its circle "
                 "readings, azimuth) into DIR, with the set file of gyroctl evaluate and the truth; --size, --fps, "
                 "--duration (of the gyro measurements), --seed and --format apply");
  app.add_option("--tape-duration", o.tape_duration_s, "--set-up: the tape-zero measurement's length, s (default 240)")
      ->check(CLI::PositiveNumber);
  app.add_option("--tracking-duration", o.tracking_duration_s,
                 "--set-up: the filmed part of the tracking run, s (default 520; the readings span one swing)")
      ->check(CLI::PositiveNumber);
  app.add_option("--tracking-fps", o.tracking_fps, "--set-up: the tracking film's frame rate (>= 4 for w2K)")
      ->check(CLI::PositiveNumber);
  app.add_option("--readings", o.readings, "--set-up: circle readings during tracking (default 16)")
      ->check(CLI::Range(2, 2000));
  CLI11_PARSE(app, argc, argv);
  o.seed_given = seed->count() > 0;
  if (!o.set_up.empty()) {
    try {
      return run_set_up(o);
    } catch (const InputError& e) {
      std::cerr << "gyrosim: " << e.what() << '\n';
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "gyrosim: " << e.what() << '\n';
      return 1;
    }
  }
  if (!o.print_params && o.out.empty()) {
    std::cerr << "gyrosim: --out DIR is required (where to write the frames); see --help\n";
    return 2;
  }
  try {
    return run(o);
  } catch (const InputError& e) {
    std::cerr << "gyrosim: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "gyrosim: " << e.what() << '\n';
    return 1;
  }
}
