// Readout speed, one core, 640x480 8-bit: tracking and full-width acquisition per
// frame (median and tails over many frames), against a full-frame cv::matchTemplate of
// the paper's 21x90 template; and what the tick-referenced scale adds (the pointer
// alone with the ticks not watched, beside the same frames read through the ticks, and
// the tick scale's own update timed alone). Run pinned: taskset -c 1.
//   bench_readout_speed [--frames N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "bench/readout/sim_scene_truth.hpp"
#include "core/readout/pointer_readout.hpp"
#include "sim/measurement_simulator.hpp"

namespace {

using Clock = std::chrono::steady_clock;

struct Timing {
  double median_ms = 0.0;
  double p10_ms = 0.0;
  double p90_ms = 0.0;
  double p99_ms = 0.0;
};

Timing summarise(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[static_cast<std::size_t>(q * static_cast<double>(ms.size() - 1))]; };
  return {at(0.5), at(0.1), at(0.9), at(0.99)};
}

std::vector<cv::Mat> render_frames(const std::string& preset, int count) {
  gyrod::sim::SimulationParams params;
  gyrod::sim::apply_scene_preset(params.scene, preset);
  params.timing.duration_s = count / params.timing.fps + 1.0;
  gyrod::sim::MeasurementSimulator simulator(params);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < count; ++i) {
    cv::Mat image;
    simulator.render(*simulator.frame(i), image);
    frames.push_back(image);
  }
  return frames;
}

// Per-frame time of the readout over consecutive frames; `acquire` forces a full-width
// search on every frame.
enum class Scale { ticks, pointer_only };

Timing time_readout(const std::string& preset, const std::vector<cv::Mat>& frames, bool acquire, int& failures,
                    Scale scale = Scale::ticks) {
  gyrod::sim::SceneParams scene;
  gyrod::sim::apply_scene_preset(scene, preset);
  auto config = gyrod::bench::readout_config_for(scene);
  if (scale == Scale::pointer_only) {
    config.scale.mode = gyrod::core::readout::ScaleMode::linear;
    config.shift.enabled = false;  // the ticks not watched at all
  } else {
    config.scale.mode = gyrod::core::readout::ScaleMode::ticks;
  }
  gyrod::core::readout::PointerReadout readout(config);
  gyrod::core::readout::PointerReading reading;
  std::vector<double> ms;
  failures = 0;
  // Two passes: the first warms caches, the learned width and background.
  for (int pass = 0; pass < 2; ++pass) {
    for (const cv::Mat& frame : frames) {
      if (acquire) readout.drop_track();
      const auto start = Clock::now();
      readout.process(frame, reading);
      const auto stop = Clock::now();
      if (pass == 1) {
        ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
        failures += reading.ok() ? 0 : 1;
      }
    }
  }
  return summarise(ms);
}

// The tick scale's own work per frame (its reference built on the first frames).
Timing time_tick_scale(const std::string& preset, const std::vector<cv::Mat>& frames) {
  gyrod::sim::SceneParams scene;
  gyrod::sim::apply_scene_preset(scene, preset);
  const auto config = gyrod::bench::readout_config_for(scene);
  gyrod::core::readout::TickScaleSetup setup;
  setup.scale = config.scale;
  setup.tick_rows = {scene.short_tick_top_px, scene.tick_bottom_px};
  setup.pointer_rows = config.pointer_rows;
  setup.polarity = config.polarity;
  gyrod::core::readout::TickScale ticks;
  ticks.configure(setup, frames.front().cols, frames.front().rows);
  std::vector<double> ms;
  volatile double sink = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    for (const cv::Mat& frame : frames) {
      const auto start = Clock::now();
      ticks.update(frame, {});
      sink = sink + ticks.label_at(320.0);
      const auto stop = Clock::now();
      if (pass == 1) ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
    }
  }
  return summarise(ms);
}

Timing time_match_template(const cv::Mat& frame, const cv::Mat& templ, int repeats) {
  cv::Mat score;
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const auto start = Clock::now();
    cv::matchTemplate(frame, templ, score, cv::TM_CCOEFF_NORMED);
    const auto stop = Clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
  }
  return summarise(ms);
}

void row(const char* what, const Timing& t, const char* target) {
  std::printf("%-52s %9.4f %9.4f %9.4f %9.4f   %s\n", what, t.median_ms, t.p10_ms, t.p90_ms, t.p99_ms, target);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 1000;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--benchmark", 11) == 0) {
      continue;  // scripts/run-bench passes its arguments to every bench
    }
    if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      frames = std::max(50, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: %s [--frames N]\n", argv[0]);
      return 2;
    }
  }
  cv::setNumThreads(1);  // one core, also for OpenCV's own loops
  std::printf("readout speed, 640x480 CV_8UC1, one thread (pin with taskset -c 1), %d frames per case\n", frames);
  std::printf("%-52s %9s %9s %9s %9s   %s\n", "per frame [ms]", "median", "p10", "p90", "p99", "target");

  const auto clean = render_frames("clean", frames);
  const auto hard = render_frames("hard", frames);
  int failures = 0;
  const Timing track_clean = time_readout("clean", clean, false, failures);
  row("tracking, clean scene", track_clean, "<= 0.1 ms median");
  const int track_clean_failures = failures;
  const Timing track_hard = time_readout("hard", hard, false, failures);
  row("tracking, hard scene", track_hard, "<= 0.1 ms median");
  const int track_hard_failures = failures;
  const Timing acquire_clean = time_readout("clean", clean, true, failures);
  row("full-width acquisition, clean scene", acquire_clean, "<= 25 ms");
  const Timing acquire_hard = time_readout("hard", hard, true, failures);
  row("full-width acquisition, hard scene", acquire_hard, "<= 25 ms");
  const Timing pointer_clean = time_readout("clean", clean, false, failures, Scale::pointer_only);
  row("tracking, clean, the pointer alone (ticks not watched)", pointer_clean, "reference");
  const Timing pointer_hard = time_readout("hard", hard, false, failures, Scale::pointer_only);
  row("tracking, hard, the pointer alone (ticks not watched)", pointer_hard, "reference");
  const Timing ticks_clean = time_tick_scale("clean", clean);
  row("tick scale alone: shift + map, clean", ticks_clean, "<= 0.05 ms median");
  const Timing ticks_hard = time_tick_scale("hard", hard);
  row("tick scale alone: shift + map, hard", ticks_hard, "<= 0.05 ms median");

  gyrod::sim::SceneParams scene;
  cv::Mat templ(scene.pointer_bottom_px - scene.pointer_top_px, 21, CV_8UC1, cv::Scalar(255));
  templ.col(10).setTo(cv::Scalar(0));
  const Timing full_frame = time_match_template(clean.front(), templ, 50);
  row("cv::matchTemplate 21x90, full frame (paper, step 1)", full_frame, "reference");
  const cv::Mat band = clean.front().rowRange(scene.pointer_top_px, scene.pointer_bottom_px);
  const Timing band_only = time_match_template(band, templ, 200);
  row("cv::matchTemplate 21x90, pointer rows only", band_only, "reference");

  std::printf(
      "\nratios to the full-frame matchTemplate (median): tracking clean %.4f, hard %.4f; "
      "acquisition clean %.4f, hard %.4f\n",
      track_clean.median_ms / full_frame.median_ms, track_hard.median_ms / full_frame.median_ms,
      acquire_clean.median_ms / full_frame.median_ms, acquire_hard.median_ms / full_frame.median_ms);
  std::printf("speed-ups: tracking %.0fx, acquisition %.0fx faster than the full-frame matchTemplate\n",
              full_frame.median_ms / track_clean.median_ms, full_frame.median_ms / acquire_clean.median_ms);
  std::printf("targets: tracking median %s (clean %.4f ms, hard %.4f ms), acquisition %s (%.4f / %.4f ms)\n",
              track_clean.median_ms <= 0.1 && track_hard.median_ms <= 0.1 ? "PASS" : "FAIL", track_clean.median_ms,
              track_hard.median_ms, acquire_clean.p99_ms <= 25.0 && acquire_hard.p99_ms <= 25.0 ? "PASS" : "FAIL",
              acquire_clean.median_ms, acquire_hard.median_ms);
  std::printf("frames without a reading while timing tracking: clean %d, hard %d\n", track_clean_failures,
              track_hard_failures);
  std::printf(
      "tick map: %.4f ms (clean) / %.4f ms (hard) median alone; through the ticks minus the pointer alone: "
      "%.4f / %.4f ms; target <= 0.05 ms: %s\n",
      ticks_clean.median_ms, ticks_hard.median_ms, track_clean.median_ms - pointer_clean.median_ms,
      track_hard.median_ms - pointer_hard.median_ms,
      ticks_clean.median_ms <= 0.05 && ticks_hard.median_ms <= 0.05 ? "PASS" : "FAIL");
  return 0;
}
