// Readout accuracy on the simulator's ground truth: RMS error, Cramér–Rao
// bound, peak locking and failures, for the clean and the hard scene, the paper's
// method side by side.
//   bench_readout_accuracy [--frames N] [--stride S] [--seed K]
//   [--scenes clean,hard] [--set field=value]...   (override scene fields, e.g. jpeg_quality=0)
// Frames are taken every S-th frame of a simulated gyro measurement (Table 2 set), so
// that N frames cover the pointer's full swing (~ +-97 px) and every sub-pixel phase.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "bench/readout/paper_baseline.hpp"
#include "bench/readout/sim_scene_truth.hpp"
#include "core/readout/pointer_readout.hpp"
#include "sim/measurement_simulator.hpp"

namespace {

using gyrod::core::readout::PointerReading;
using gyrod::core::readout::PointerReadout;

constexpr int kPhaseBins = 10;

struct Options {
  int frames = 4000;
  int stride = 3;
  std::uint64_t seed = 1;
  std::vector<std::string> scenes{"clean", "hard"};
  std::vector<std::pair<std::string, double>> overrides;  // --set field=value, applied after the preset
};

// Scene fields a user may override to see how the readout copes (see docs/readout.md).
void apply_override(gyrod::sim::SceneParams& s, const std::string& field, double v) {
  if (field == "jpeg_quality") {
    s.jpeg_quality = static_cast<int>(v);
  } else if (field == "pointer_top_px") {
    s.pointer_top_px = static_cast<int>(v);
  } else if (field == "pointer_bottom_px") {
    s.pointer_bottom_px = static_cast<int>(v);
  } else if (field == "pointer_sigma_px") {
    s.pointer_sigma_px = v;
  } else if (field == "pointer_depth") {
    s.pointer_depth = v;
  } else if (field == "read_noise_dn") {
    s.read_noise_dn = v;
  } else if (field == "flicker_fraction") {
    s.flicker_fraction = v;
  } else if (field == "tick_depth") {
    s.tick_depth = v;
  } else if (field == "tick_sigma_px") {
    s.tick_sigma_px = v;
  } else if (field == "defocus_sigma_px") {
    s.defocus_sigma_px = v;
  } else {
    std::fprintf(stderr, "--set: unknown scene field '%s'\n", field.c_str());
    std::exit(2);
  }
}

// Error statistics of one method on one scene.
struct ErrorStats {
  std::vector<double> errors;
  std::vector<double> pulls;  // error / reported sigma (ours only)
  std::array<double, kPhaseBins> bin_sum{};
  std::array<double, kPhaseBins> bin_sum_sq{};
  std::array<int, kPhaseBins> bin_count{};
  int failures = 0;
  std::map<std::string, int> failure_reasons;

  void add(double error, double truth_px) {
    errors.push_back(error);
    const double fraction = truth_px - std::floor(truth_px);
    const int bin = std::min(kPhaseBins - 1, static_cast<int>(fraction * kPhaseBins));
    bin_sum[bin] += error;
    bin_sum_sq[bin] += error * error;
    ++bin_count[bin];
  }
  [[nodiscard]] double rms() const {
    double s = 0.0;
    for (double e : errors) s += e * e;
    return errors.empty() ? NAN : std::sqrt(s / errors.size());
  }
  [[nodiscard]] double mean() const {
    double s = 0.0;
    for (double e : errors) s += e;
    return errors.empty() ? NAN : s / errors.size();
  }
  [[nodiscard]] double max_abs() const {
    double m = 0.0;
    for (double e : errors) m = std::max(m, std::abs(e));
    return m;
  }
  // Peak-to-peak of the bin means by fractional true position, and the largest
  // standard error of a bin mean (how much of the peak-to-peak noise alone explains).
  [[nodiscard]] std::pair<double, double> peak_locking() const {
    double lo = HUGE_VAL;
    double hi = -HUGE_VAL;
    double worst_se = 0.0;
    for (int b = 0; b < kPhaseBins; ++b) {
      if (bin_count[b] < 2) return {NAN, NAN};
      const double m = bin_sum[b] / bin_count[b];
      const double var = std::max(0.0, bin_sum_sq[b] / bin_count[b] - m * m);
      worst_se = std::max(worst_se, std::sqrt(var / bin_count[b]));
      lo = std::min(lo, m);
      hi = std::max(hi, m);
    }
    return {hi - lo, worst_se};
  }
  [[nodiscard]] double pull_sd() const {
    if (pulls.size() < 2) return NAN;
    double s = 0.0;
    for (double p : pulls) s += p * p;
    return std::sqrt(s / pulls.size());
  }
};

struct SceneResult {
  std::string name;
  ErrorStats ours;
  ErrorStats paper;
  double crb_rms_px = 0.0;         // bound with the fit's window and nuisance parameters, no tick mask
  double crb_masked_rms_px = 0.0;  // same with the tick columns masked
  double crb_approx_rms_px = 0.0;  // NOTES.md's approximation
  double sigma_rms_px = 0.0;       // RMS of our reported sigma
  int tracked = 0;
  int acquired = 0;
  ErrorStats modelled;  // frames whose fit divided out the learned background
  ErrorStats masked;    // frames whose fit masked the tick columns
  bool ticks_in_rows = false;
  bool masking_active = false;
  double learned_sigma_px = 0.0;
};

SceneResult run_scene(const std::string& preset, const Options& options) {
  gyrod::sim::SimulationParams params;
  gyrod::sim::apply_scene_preset(params.scene, preset);
  for (const auto& [field, value] : options.overrides) apply_override(params.scene, field, value);
  params.seed = options.seed;
  params.timing.duration_s = (static_cast<double>(options.frames) * options.stride + 1.0) / params.timing.fps;
  gyrod::sim::MeasurementSimulator simulator(params);

  const auto config = gyrod::bench::readout_config_for(params.scene);
  PointerReadout readout(config);
  const bool ticks = gyrod::bench::ticks_in_pointer_rows(params.scene);
  gyrod::bench::PaperBaseline paper(config, ticks ? gyrod::bench::tick_columns(params.scene, 2.0) : std::vector<int>{});
  const gyrod::bench::SceneBound bound(params.scene);

  SceneResult r;
  r.name = preset;
  r.ticks_in_rows = ticks;
  double crb_sq = 0.0;
  double crb_masked_sq = 0.0;
  double approx_sq = 0.0;
  double sigma_sq = 0.0;
  int bound_count = 0;
  cv::Mat image;
  PointerReading reading;
  for (int i = 0; i < options.frames; ++i) {
    const auto frame = simulator.frame(static_cast<std::int64_t>(i) * options.stride);
    if (!frame) continue;
    simulator.render(*frame, image);
    const double truth = frame->true_pointer_x_px;
    readout.process(image, reading);
    if (reading.ok()) {
      r.ours.add(reading.position_px - truth, truth);
      r.ours.pulls.push_back((reading.position_px - truth) / reading.sigma_px);
      sigma_sq += reading.sigma_px * reading.sigma_px;
      auto& by_ground = reading.ground == gyrod::core::readout::FitGround::learned ? r.modelled : r.masked;
      by_ground.add(reading.position_px - truth, truth);
      by_ground.pulls.push_back((reading.position_px - truth) / reading.sigma_px);
      r.tracked += reading.mode == gyrod::core::readout::ReadoutMode::tracked ? 1 : 0;
      r.acquired += reading.mode != gyrod::core::readout::ReadoutMode::tracked ? 1 : 0;
    } else {
      ++r.ours.failures;
      ++r.ours.failure_reasons[std::string(gyrod::core::readout::name(reading.status))];
    }
    const auto base = paper.read(image);
    if (base.ok) {
      r.paper.add(base.position_px - truth, truth);
    } else {
      ++r.paper.failures;
    }
    const double gain = 1.0 + params.scene.flicker_fraction *
                                  std::sin(2.0 * 3.14159265358979323846 * params.scene.flicker_hz * frame->t_s);
    const int half = std::clamp(static_cast<int>(std::ceil(4.0 * params.scene.pointer_sigma_px)) + 2, 6, 127);
    using Ticks = gyrod::bench::SceneBound::Ticks;
    const auto b = bound.at(truth, gain, half, ticks ? Ticks::known : Ticks::absent);
    const auto bm = bound.at(truth, gain, half, Ticks::masked);
    crb_sq += b.full_px * b.full_px;
    crb_masked_sq += bm.full_px * bm.full_px;
    approx_sq += b.approximation_px * b.approximation_px;
    ++bound_count;
  }
  r.crb_rms_px = std::sqrt(crb_sq / bound_count);
  r.crb_masked_rms_px = std::sqrt(crb_masked_sq / bound_count);
  r.crb_approx_rms_px = std::sqrt(approx_sq / bound_count);
  r.sigma_rms_px = r.ours.errors.empty() ? NAN : std::sqrt(sigma_sq / r.ours.errors.size());
  r.masking_active = readout.tick_masking_active();
  r.learned_sigma_px = readout.learned_sigma_px();
  return r;
}

const char* verdict(bool pass) {
  return pass ? "PASS" : "FAIL";
}

void print(const SceneResult& r, double rms_target, double locking_target, bool crb_target, double px_per_incr) {
  const auto [lock_ours, se_ours] = r.ours.peak_locking();
  const auto [lock_paper, se_paper] = r.paper.peak_locking();
  std::printf("\n== scene '%s' (%zu frames read; ticks in pointer rows: %s; tick masking: %s; learned sigma %.3f px)\n",
              r.name.c_str(), r.ours.errors.size() + r.ours.failures, r.ticks_in_rows ? "yes" : "no",
              r.masking_active ? "on" : "off", r.learned_sigma_px);
  std::printf("%-44s %12s %12s   %s\n", "figure", "gyrod", "paper", "target");
  std::printf("%-44s %12.5f %12.5f   <= %.3f px  %s\n", "RMS error [px]", r.ours.rms(), r.paper.rms(), rms_target,
              verdict(r.ours.rms() <= rms_target));
  std::printf("%-44s %12.6f %12.6f\n", "RMS error [incr]", r.ours.rms() / px_per_incr, r.paper.rms() / px_per_incr);
  std::printf("%-44s %+12.5f %+12.5f\n", "mean error (bias) [px]", r.ours.mean(), r.paper.mean());
  std::printf("%-44s %12.5f %12.5f\n", "max |error| [px]", r.ours.max_abs(), r.paper.max_abs());
  std::printf("%-44s %12.5f %12.5f   <= %.3f px  %s\n", "peak locking p2p (10 phase bins) [px]", lock_ours, lock_paper,
              locking_target, verdict(lock_ours <= locking_target));
  std::printf("%-44s %12.5f %12.5f\n", "  (largest standard error of a bin mean)", se_ours, se_paper);
  std::printf("%-44s %12d %12d\n", "frames without a reading", r.ours.failures, r.paper.failures);
  for (const auto& [reason, count] : r.ours.failure_reasons) {
    std::printf("    %-40s %12d\n", reason.c_str(), count);
  }
  std::printf(
      "%-44s %12.5f\n",
      r.ticks_in_rows ? "Cramer-Rao bound, 5 params, ticks known [px]" : "Cramer-Rao bound, fit window, 5 params [px]",
      r.crb_rms_px);
  if (r.ticks_in_rows) {
    std::printf("%-44s %12.5f\n", "Cramer-Rao bound, tick columns masked [px]", r.crb_masked_rms_px);
  }
  std::printf("%-44s %12.5f\n", "NOTES.md approximation 1.06 sqrt(s) sn/D [px]", r.crb_approx_rms_px);
  const double ratio = r.ours.rms() / r.crb_rms_px;
  if (crb_target) {
    std::printf("%-44s %12.2f %12.2f   <= 2        %s\n", "RMS / Cramer-Rao bound", ratio, r.paper.rms() / r.crb_rms_px,
                verdict(ratio <= 2.0));
  } else {
    std::printf("%-44s %12.2f %12.2f\n", "RMS / Cramer-Rao bound", ratio, r.paper.rms() / r.crb_rms_px);
  }
  std::printf("%-44s %12.5f\n", "reported sigma, RMS [px]", r.sigma_rms_px);
  std::printf("%-44s %12.3f   (1 = honest sigma)\n", "SD of error / reported sigma", r.ours.pull_sd());
  std::printf("%-44s %12d / %d\n", "tracked / (re)acquired frames", r.tracked, r.acquired);
  std::printf("%-44s %12zu   RMS %.5f px, error/sigma SD %.3f\n", "frames fitted on the learned background",
              r.modelled.errors.size(), r.modelled.rms(), r.modelled.pull_sd());
  std::printf("%-44s %12zu   RMS %.5f px, error/sigma SD %.3f\n", "frames fitted otherwise (flat, masked, rows)",
              r.masked.errors.size(), r.masked.rms(), r.masked.pull_sd());
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; i += 2) {
    if (std::strncmp(argv[i], "--benchmark", 11) == 0) {  // scripts/run-bench passes its arguments to all
      --i;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s: %s needs a value\n", argv[0], argv[i]);
      return 2;
    }
    if (std::strcmp(argv[i], "--frames") == 0) {
      options.frames = std::atoi(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--stride") == 0) {
      options.stride = std::atoi(argv[i + 1]);
    } else if (std::strcmp(argv[i], "--seed") == 0) {
      options.seed = std::strtoull(argv[i + 1], nullptr, 10);
    } else if (std::strcmp(argv[i], "--scenes") == 0) {
      options.scenes.clear();
      std::string list = argv[i + 1];
      for (std::size_t at = 0; at <= list.size();) {
        const std::size_t comma = std::min(list.find(',', at), list.size());
        options.scenes.push_back(list.substr(at, comma - at));
        at = comma + 1;
      }
    } else if (std::strcmp(argv[i], "--set") == 0) {
      const std::string item = argv[i + 1];
      const std::size_t eq = item.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "--set needs field=value\n");
        return 2;
      }
      options.overrides.emplace_back(item.substr(0, eq), std::atof(item.c_str() + eq + 1));
    } else {
      std::fprintf(stderr,
                   "usage: %s [--frames N] [--stride S] [--seed K] [--scenes clean,hard] [--set field=value]...\n",
                   argv[0]);
      return 2;
    }
  }
  if (options.frames < 100 || options.stride < 1) {
    std::fprintf(stderr, "need --frames >= 100 and --stride >= 1\n");
    return 2;
  }
  cv::setNumThreads(1);
  std::printf("readout accuracy on simulated frames (issue 3): %d frames per scene, every %d-th frame at 25 fps\n",
              options.frames, options.stride);
  std::printf(
      "gyrod: template of the pointer's width + pixel-integrated Gaussian LSQ fit on the learned background\n"
      "       (tick-free rows or masked tick columns until it is learned)\n");
  std::printf("paper: 21x90 1-px line template (integer) + Gaussian fit in that 21-px window (NOTES.md 3.2)\n");
  const double ppi = gyrod::sim::SceneParams{}.scale.px_per_incr;
  for (const auto& scene : options.scenes) {
    if (scene == "clean") {
      print(run_scene(scene, options), 0.005, 0.003, true, ppi);
    } else if (scene == "hard") {
      print(run_scene(scene, options), 0.02, 0.01, false, ppi);
    } else {
      std::fprintf(stderr, "--scenes: use clean and/or hard\n");
      return 2;
    }
  }
  if (!options.overrides.empty()) {
    std::printf("\n(scene fields overridden with --set: the targets are those of the unmodified presets)\n");
  }
  return 0;
}
