// The trust targets on simulated field scenes: is the final mean right and its sigma
// honest when the camera moves, the optics distort, JPEG and flicker intrude, the
// graduation is irregular or the pointer is not a Gaussian line?
//
// For every scene and signal (Table 2 gyro set 900 s, tape-zero set 300 s) and every
// seed (which draws the scene's random parameters within the specified ranges), frames are
// rendered by the simulator and run through gyrod's chain exactly as the daemon runs it
// per frame (run_chain_frame below: PointerReadout::process, then the fitter's
// add_sample with the reading; final_summary at the end), configured as a surveyor
// would: [scale] from core::readout::calibrate_scale on the run's first frame (today's
// workflow: gyroctl calibrate-scale), [pointer] rows and polarity known, every other key
// at gyrod's defaults (daemon::readout_config, daemon::fit_config). A second chain reads
// the same frames with the scene's true [scale] ("true geometry").
//
// Printed per scene, signal and chain: share of runs with final |mean error| <= 2e-4
// incr and |z| <= 3 (target >= 95 %), SD(z) of the final mean (target 0.8-1.25), frames
// reported `converged` with |z| > 5 (target 0), median time to `converged`; for the
// clean scene also the readout RMS against the truth and the time until the running
// mean stays within +-1e-3 incr (targets: within 1.2x and 10 % of today's). --holdout
// runs the hold-out set instead: other seeds and another display geometry that nothing
// is tuned on; report it separately.
//
//   bench_trust_scenes [--seeds 50] [--scenes clean,step,...] [--signals gyro,tape-zero]
//                      [--duration-scale 1] [--threads 2] [--holdout] [--diag] [--list]
// --diag prints per run (stderr) the final mean's error split into the tick map's part
// (fitted against the true map at the pointer's read column) and the pointer's, σ's
// statistical and systematic parts, the map's model and misfit, and the worst
// `converged` frame.
#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core/utility.hpp>

#include "codec/png_codec.hpp"
#include "config/config.hpp"
#include "core/error.hpp"
#include "core/fit/incremental_fitter.hpp"
#include "core/readout/pointer_readout.hpp"
#include "core/readout/scale_calibration.hpp"
#include "core/readout/tick_geometry.hpp"
#include "daemon/fit_feed.hpp"
#include "daemon/pipeline_settings.hpp"
#include "sim/measurement_simulator.hpp"

namespace {

using gyrod::core::fit::FitEstimate;
using gyrod::core::fit::FitState;
using gyrod::core::fit::IncrementalFitter;
using gyrod::core::readout::PointerReading;
using gyrod::core::readout::PointerReadout;
using gyrod::sim::SimulationParams;
using Clock = std::chrono::steady_clock;

constexpr double kMeanTolIncr = 2e-4;   // target: final |mean error| <= 2e-4 incr ...
constexpr double kZTol = 3.0;           // ... and |z| <= 3
constexpr double kConvergedZ = 5.0;     // no frame `converged` with |z| > 5
constexpr double kBandIncr = 1e-3;      // time until the running mean stays within +-1e-3
constexpr int kRunsPerInstrument = 10;  // shadowed pointer: seeds sharing one instrument's shape
bool g_diag = false;                    // --diag: per-run error decomposition on stderr
std::string g_dump_dir;                 // --dump-first-frame DIR: each run's first frame as PNG

// ---- gyrod's chain ----------------------------------------------------------------------

// The chain's parts for one measurement, configured as gyrod configures them.
struct Chain {
  PointerReadout readout;
  PointerReading reading;
  IncrementalFitter fitter;
  gyrod::daemon::FitFeed feed;
};

// The surveyor's configuration: [scale] (proposed by calibrate_scale, or the truth), the
// pointer rows and polarity they set, everything else gyrod's defaults; mapped by the
// daemon's own functions so that new keys and defaults (e.g. scale.mode) arrive here
// unchanged (scale.mode "ticks" by default, scale.tick_rows found in the first frame).
Chain make_chain(const gyrod::core::readout::ScaleConfig& scale, const gyrod::sim::SceneParams& scene,
                 gyrod::config::MeasurementKind kind, double fps) {
  gyrod::config::Config config;
  config.source.kind = gyrod::config::SourceConfig::Kind::replay;  // a camera's config, not the sim's
  config.source.path = "bench";
  config.scale.zero_px = scale.zero_px;
  config.scale.px_per_incr = scale.px_per_incr;
  config.scale.sign = scale.sign;
  config.pointer.rows = {scene.pointer_top_px, scene.pointer_bottom_px};
  config.pointer.polarity = scene.polarity == gyrod::sim::Polarity::bright_on_dark
                                ? gyrod::config::PointerConfig::Polarity::bright
                                : gyrod::config::PointerConfig::Polarity::dark;
  gyrod::daemon::MeasurementSetup setup{{}, config.fit.of(kind), config.fit.target_sigma_incr, config.fit.robust};
  setup.info.kind = kind;
  return Chain{PointerReadout(gyrod::daemon::readout_config(config)), PointerReading{},
               IncrementalFitter(gyrod::daemon::fit_config(setup, fps)), gyrod::daemon::FitFeed{}};
}

// ONE frame through gyrod's chain, as daemon/measurement_pipeline.cpp runs it (fill_reading,
// then next()): the readout, then the fit through daemon::FitFeed, as gyrod feeds it.
// This is the function to update when the readout or the fit change what they take or
// give (as they did for the tick-referenced scale and the fit's self-checks). At the end of a
// measurement gyrod calls chain.fitter.final_summary().
void run_chain_frame(Chain& chain, const cv::Mat& frame, double t_s) {
  chain.readout.process(frame, chain.reading);
  chain.feed.add(chain.readout, chain.reading, t_s, chain.fitter);  // as MeasurementPipeline does
}

// ---- scenes -------------------------------------------------------------------------------

struct SceneSpec {
  const char* name;
  const char* description;
};

const std::vector<SceneSpec> kScenes = {
    {"clean", "Gaussian pointer sigma 1.2 px, still camera (issue 3's clean scene)"},
    {"step", "camera step 1-3 px (either sign) at a random time in 15-85 % of the run"},
    {"drift", "camera drift up to 5 px per 15 min: linear + thermal exp(-t/tau), tau 100-600 s"},
    {"step-drift", "both of the above"},
    {"distortion",
     "radial k1 in +-[0.02, 0.1] about a point up to 40 px off centre; eyepiece circle r 240-275 px "
     "(cuts the outer ticks), soft edge 1.5-4 px, rim vignetting 0.2-0.4"},
    {"jpeg", "JPEG q60-75, flicker 1-3 % at 0.5-1.5 Hz, ticks in the pointer rows, 3 DN noise, pointer sigma 1.5"},
    {"graduation", "each tick displaced by up to 0.005-0.02 incr (uniform, own seed)"},
    {"bar", "flat-bar pointer 3-4 px wide, edges 0.4-0.7 px"},
    {"shadowed",
     "asymmetric pointer (right flank 1.3-1.8x), shadow 10-25 % deep 2-3.5 px to one side; judged about each "
     "instrument's mean (10 runs share a shape)"},
};

enum class Signal { gyro, tape_zero };
const char* name(Signal s) {
  return s == Signal::gyro ? "gyro" : "tape-zero";
}

std::uint64_t mix(std::uint64_t z) {  // SplitMix64
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t scene_id(const std::string& scene) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const char c : scene) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ULL;
  return h;
}

struct Draw {
  std::mt19937_64 rng;
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  double sign() { return uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0; }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }
};

// The hold-out display: another geometry and sensor than the main set's (scale zero off
// a pixel centre, another pitch, other pointer rows, dimmer, noisier). Nothing is tuned on it.
void apply_holdout_display(gyrod::sim::SceneParams& s) {
  s.scale.zero_px = 331.37;
  s.scale.px_per_incr = 14.23;
  s.pointer_top_px = 246;
  s.pointer_bottom_px = 326;
  s.white_dn = 180.0;
  s.read_noise_dn = 2.5;
  s.pointer_sigma_px = 1.35;
  s.vignetting = 0.3;
}

// The scene of one run: `seed` draws its random parameters.
SimulationParams draw_scene(const std::string& scene, Signal signal, int seed_index, bool holdout,
                            double duration_scale) {
  SimulationParams p;
  gyrod::sim::apply_signal_preset(p, signal == Signal::gyro ? "gyro" : "tape-zero");
  const double duration = (signal == Signal::gyro ? 900.0 : 300.0) * duration_scale;
  p.timing.duration_s = duration;
  const std::uint64_t base = holdout ? 0x5EED0000ULL : 0;
  p.seed = mix(base + 1000003ULL * static_cast<std::uint64_t>(seed_index) + (signal == Signal::gyro ? 1 : 2));
  if (holdout) apply_holdout_display(p.scene);
  auto& s = p.scene;
  Draw draw{std::mt19937_64(mix(scene_id(scene) ^ p.seed))};
  auto step = [&] {
    s.camera_step_px = draw.sign() * draw.uniform(1.0, 3.0);
    s.camera_step_time_s = draw.uniform(0.15, 0.85) * duration;
  };
  auto drift = [&] {
    // Up to 5 px over 15 min, split between a linear and a thermal (exponential) part.
    const double total_px = draw.sign() * draw.uniform(0.5, 5.0);
    const double thermal_share = draw.uniform(0.0, 1.0);
    s.camera_thermal_tau_s = draw.uniform(100.0, 600.0);
    s.camera_drift_px_per_s = (1.0 - thermal_share) * total_px / 900.0;
    s.camera_thermal_drift_px = thermal_share * total_px / -std::expm1(-900.0 / s.camera_thermal_tau_s);
  };
  if (scene == "clean") {
  } else if (scene == "step") {
    step();
  } else if (scene == "drift") {
    drift();
  } else if (scene == "step-drift") {
    step();
    drift();
  } else if (scene == "distortion") {
    s.distortion.k1 = draw.sign() * draw.uniform(0.02, 0.1);
    s.distortion.centre_dx_px = draw.uniform(-40.0, 40.0);
    s.distortion.centre_dy_px = draw.uniform(-30.0, 30.0);
    s.eyepiece.radius_px = draw.uniform(240.0, 275.0);
    s.eyepiece.centre_dx_px = draw.uniform(-15.0, 15.0);
    s.eyepiece.centre_dy_px = draw.uniform(-15.0, 15.0);
    s.eyepiece.edge_sigma_px = draw.uniform(1.5, 4.0);
    s.eyepiece.rim_vignetting = draw.uniform(0.2, 0.4);
  } else if (scene == "jpeg") {
    const int rows = s.pointer_bottom_px - s.pointer_top_px;
    gyrod::sim::apply_scene_preset(s, "hard");  // ticks in the pointer rows, q75, 2 % flicker, sigma 1.5, 3 DN
    if (holdout) {
      apply_holdout_display(s);
      s.pointer_top_px = 150;
      s.pointer_bottom_px = 150 + rows;
    }
    s.jpeg_quality = draw.integer(60, 75);
    s.flicker_fraction = draw.uniform(0.01, 0.03);
    s.flicker_hz = draw.uniform(0.5, 1.5);
  } else if (scene == "graduation") {
    s.graduation.error_incr = draw.uniform(0.005, 0.02);
    s.graduation.seed = draw.rng();
  } else if (scene == "bar") {
    s.pointer_shape.kind = gyrod::sim::PointerKind::bar;
    s.pointer_shape.bar_width_px = draw.uniform(3.0, 4.0);
    s.pointer_shape.bar_edge_sigma_px = draw.uniform(0.4, 0.7);
  } else if (scene == "shadowed") {
    // One instrument's shape for kRunsPerInstrument seeds: its constant offset is allowed.
    Draw shape{
        std::mt19937_64(mix(scene_id(scene) ^ (base + static_cast<std::uint64_t>(seed_index / kRunsPerInstrument))))};
    s.pointer_shape.kind = gyrod::sim::PointerKind::shadowed;
    s.pointer_shape.right_sigma_px = s.pointer_sigma_px * shape.uniform(1.3, 1.8);
    s.pointer_shape.shadow_depth = shape.uniform(0.10, 0.25);
    s.pointer_shape.shadow_offset_px = shape.sign() * shape.uniform(2.0, 3.5);
    s.pointer_shape.shadow_sigma_px = shape.uniform(1.5, 2.5);
  } else {
    throw gyrod::InputError("unknown scene '" + scene + "' (--list shows them)");
  }
  return p;
}

// ---- one run --------------------------------------------------------------------------------

struct ChainResult {
  bool final_mean = false;
  double final_error_incr = NAN;
  double final_sigma_incr = NAN;
  std::vector<float> converged_error_incr;  // every `converged` frame: b - truth ...
  std::vector<float> converged_sigma_incr;  // ... and sigma_b
  double first_converged_s = NAN;
  double settled_s = INFINITY;  // running mean within +-1e-3 from here to the end
  double readout_sum_sq_px = 0.0;
  std::int64_t readout_ok = 0;
  std::int64_t frames = 0;
  std::vector<float> readout_us;  // per frame: PointerReadout::process
  bool calibrated = true;         // calibrate_scale found the scale (else the truth was used)
  std::string final_state;
  // --diag: where the final mean's error comes from (frames with a position, incr):
  // the fitted map against the true one at the pointer's read column, and the
  // pointer's read column against its true one, through the true map.
  double map_error_sum_incr = 0.0;
  double pointer_error_sum_incr = 0.0;
  std::int64_t diag_frames = 0;
  double final_sigma_stat_incr = NAN;
  double final_sigma_sys_incr = NAN;
  double map_error_at_mean_incr = NAN;  // fitted map minus true map at the true mean
  std::string diag_text;                // the tick map's own figures
  double worst_z = 0.0;                 // the converged frame with the largest |z| ...
  double worst_t_s = NAN;               // ... when, and its sigma's parts
  double worst_error_incr = NAN;
  double worst_stat_incr = NAN;
  double worst_sys_incr = NAN;
  double first_over_t_s = NAN;           // the first converged frame with |z| > 5
  std::array<double, 14> map_bin_sum{};  // map and pointer error by u - b in 1-incr bins from -7
  std::array<double, 14> ptr_bin_sum{};
  std::array<int, 14> bin_n{};
};

struct RunResult {
  ChainResult surveyor;  // [scale] from calibrate_scale on the first frame
  ChainResult truth;     // [scale] = the scene's true geometry
};

gyrod::config::MeasurementKind kind_of(Signal s) {
  return s == Signal::gyro ? gyrod::config::MeasurementKind::gyro : gyrod::config::MeasurementKind::tape_zero;
}

RunResult run_one(const SimulationParams& params, Signal signal, bool keep_converged, const std::string& run_name) {
  gyrod::sim::MeasurementSimulator simulator(params);
  const auto& scene = params.scene;
  const double truth_b = params.signal.mean_incr;
  cv::Mat image;
  auto first = simulator.next();
  simulator.render(*first, image);
  if (!g_dump_dir.empty()) {
    std::vector<std::uint8_t> png;
    gyrod::codec::encode_png_grey(image, png);
    const std::string path = g_dump_dir + "/" + run_name + ".png";
    std::ofstream file(path, std::ios::binary | std::ios::trunc);  // closes itself on every path
    file.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    file.close();
    if (!file) {
      std::fprintf(stderr, "bench_trust_scenes: cannot write %s: %s\n", path.c_str(), std::strerror(errno));
    } else {
      std::fprintf(stderr, "bench_trust_scenes: first frame of %s in %s\n", run_name.c_str(), path.c_str());
    }
  }

  RunResult r;
  const gyrod::core::readout::ScaleConfig true_scale{scene.scale.zero_px, scene.scale.px_per_incr, scene.scale.sign};
  gyrod::core::readout::ScaleConfig surveyed = true_scale;
  try {
    gyrod::core::readout::ScaleCalibrationOptions options;
    options.sign = scene.scale.sign;  // not observable: the surveyor reads it off the display
    surveyed = gyrod::core::readout::calibrate_scale(image, options).scale;
  } catch (const gyrod::InputError& e) {
    r.surveyor.calibrated = false;
    std::fprintf(stderr, "bench_trust_scenes: calibrate_scale failed (%s); using the true scale\n", e.what());
  }
  if (g_diag) {
    std::fprintf(stderr, "diag [scale] surveyed zero %.3f px, %.4f px/incr; true zero %.3f px, %.4f px/incr\n",
                 surveyed.zero_px, surveyed.px_per_incr, true_scale.zero_px, true_scale.px_per_incr);
  }
  Chain surveyor = make_chain(surveyed, scene, kind_of(signal), params.timing.fps);
  Chain truth = make_chain(true_scale, scene, kind_of(signal), params.timing.fps);

  // The scene's true display-to-image map in gyrod's parametrisation (j = sign * u).
  gyrod::core::readout::GeometryVector true_params = gyrod::core::readout::GeometryVector::Zero();
  true_params[0] = scene.scale.zero_px;
  true_params[1] = scene.scale.px_per_incr;
  true_params[3] = 0.5 * scene.width_px + scene.distortion.centre_dx_px;
  // The simulator's image row r has its centre at y = r + 0.5 (sim/display_renderer_warped.cpp),
  // gyrod's at y = r.
  true_params[4] = 0.5 * scene.height_px + scene.distortion.centre_dy_px - 0.5;
  true_params[5] = scene.distortion.k1;
  true_params[6] = scene.distortion.k2;
  const gyrod::core::readout::TickGeometry true_map(true_params, 0.0,
                                                    0.5 * std::hypot(scene.width_px, scene.height_px));
  const double sign = scene.scale.sign;
  double last_shift_px = 0.0;
  auto observe = [&](Chain& chain, ChainResult& out, const gyrod::sim::SimulatedFrame& frame, double readout_us) {
    ++out.frames;
    if (g_diag && chain.reading.ok() && std::isfinite(chain.reading.position_incr)) {
      const double x = chain.reading.position_px;
      const double u_true_map = sign * true_map.label_at(x, chain.readout.pointer_rows(), frame.display_shift_px);
      last_shift_px = frame.display_shift_px;
      out.map_error_sum_incr += chain.reading.position_incr - u_true_map;
      out.pointer_error_sum_incr += u_true_map - frame.true_position_incr;
      ++out.diag_frames;
      const int bin = static_cast<int>(std::floor(frame.true_position_incr - truth_b + 7.0));
      if (bin >= 0 && bin < 14) {
        out.map_bin_sum[static_cast<std::size_t>(bin)] += chain.reading.position_incr - u_true_map;
        out.ptr_bin_sum[static_cast<std::size_t>(bin)] += u_true_map - frame.true_position_incr;
        ++out.bin_n[static_cast<std::size_t>(bin)];
      }
    }
    out.readout_us.push_back(static_cast<float>(readout_us));
    if (chain.reading.ok()) {
      const double e = chain.reading.position_px - frame.true_pointer_x_px;
      out.readout_sum_sq_px += e * e;
      ++out.readout_ok;
    }
    const FitEstimate& est = chain.fitter.estimate();
    const auto& m = est.mean_incr;
    if (!m || std::abs(m->value - truth_b) >= kBandIncr)
      out.settled_s = INFINITY;
    else if (std::isinf(out.settled_s))
      out.settled_s = frame.t_s;
    if (est.state == FitState::converged && m) {
      if (std::isnan(out.first_converged_s)) out.first_converged_s = frame.t_s;
      const double z = (m->value - truth_b) / m->sigma;
      if (g_diag && std::abs(z) > std::abs(out.worst_z)) {
        out.worst_z = z;
        out.worst_t_s = frame.t_s;
        out.worst_error_incr = m->value - truth_b;
        out.worst_stat_incr = est.mean_sigma_stat_incr.value_or(NAN);
        out.worst_sys_incr = est.mean_sigma_sys_incr.value_or(NAN);
      }
      if (std::abs(z) > kConvergedZ && std::isnan(out.first_over_t_s)) out.first_over_t_s = frame.t_s;
      if (keep_converged) {
        out.converged_error_incr.push_back(static_cast<float>(m->value - truth_b));
        out.converged_sigma_incr.push_back(static_cast<float>(m->sigma));
      } else if (std::abs(m->value - truth_b) > kConvergedZ * m->sigma) {
        out.converged_error_incr.push_back(static_cast<float>(m->value - truth_b));
        out.converged_sigma_incr.push_back(static_cast<float>(m->sigma));
      }
    }
  };
  auto step = [&](const gyrod::sim::SimulatedFrame& frame) {
    const auto t0 = Clock::now();
    run_chain_frame(surveyor, image, frame.t_s);
    const auto t1 = Clock::now();
    run_chain_frame(truth, image, frame.t_s);
    const auto t2 = Clock::now();
    // The fit's share is small next to the readout; time both chain steps' readout parts
    // together with the fit (what the processing thread pays per frame).
    observe(surveyor, r.surveyor, frame, std::chrono::duration<double, std::micro>(t1 - t0).count());
    observe(truth, r.truth, frame, std::chrono::duration<double, std::micro>(t2 - t1).count());
  };
  const auto frames = static_cast<std::size_t>(simulator.nominal_frame_count());
  r.surveyor.readout_us.reserve(frames);
  r.truth.readout_us.reserve(frames);
  step(*first);
  while (auto frame = simulator.next()) {
    simulator.render(*frame, image);
    step(*frame);
  }
  for (auto* pair : {&surveyor, &truth}) {
    ChainResult& out = pair == &surveyor ? r.surveyor : r.truth;
    const FitEstimate summary = pair->fitter.final_summary();
    out.final_state = std::string(gyrod::core::fit::to_string(summary.state));
    if (summary.mean_incr) {
      out.final_mean = true;
      out.final_error_incr = summary.mean_incr->value - truth_b;
      out.final_sigma_incr = summary.mean_incr->sigma;
      out.final_sigma_stat_incr = summary.mean_sigma_stat_incr.value_or(NAN);
      out.final_sigma_sys_incr = summary.mean_sigma_sys_incr.value_or(NAN);
    }
    if (g_diag) {
      const auto& ts = pair->readout.tick_scale();
      const auto& gf = ts.geometry_fit();
      const auto pointer_rows = pair->readout.pointer_rows();  // as read: the rows that hold the pointer
      const double x = true_map.band_column(sign * truth_b, pointer_rows, last_shift_px);
      out.map_error_at_mean_incr = sign * ts.label_at(x) - truth_b;
      // The fitted map against the true one at the true mean, in the tick rows (where the
      // ticks are measured) and in the pointer rows (where the map is extrapolated to), px.
      const auto tick_rows = pair->readout.tick_rows();
      const double j_true = sign * truth_b;
      const double in_tick_rows_px =
          gf.geometry.band_column(j_true, tick_rows) - true_map.band_column(j_true, tick_rows);
      const double in_pointer_rows_px =
          gf.geometry.band_column(j_true, pointer_rows) - true_map.band_column(j_true, pointer_rows);
      char text[480];
      std::snprintf(text, sizeof text,
                    "scale %s%s%s tick rows %d-%d pointer rows %d-%d | "
                    "at mean: tick rows %+.4f px, pointer rows %+.4f px | map %s ticks %d used %d rej %d rms mean %.4f "
                    "tilt %.4f px scatter %.2f/%.2f extra %.4f/%.4f px",
                    std::string(gyrod::core::readout::name(ts.state())).c_str(), ts.reason().empty() ? "" : ": ",
                    std::string(ts.reason()).c_str(), tick_rows.begin, tick_rows.end, pointer_rows.begin,
                    pointer_rows.end, in_tick_rows_px, in_pointer_rows_px,
                    std::string(gyrod::core::readout::name(gf.model)).c_str(), ts.reference_ticks(),
                    gf.observations_used, gf.observations_rejected, gf.mean_residual_rms_px, gf.tilt_residual_rms_px,
                    gf.mean_scatter_ratio, gf.tilt_scatter_ratio, gf.mean_extra_sigma_px, gf.tilt_extra_sigma_px);
      out.diag_text = text;
    }
  }
  return r;
}

// ---- statistics and the table ----------------------------------------------------------------

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

struct Row {
  std::string scene;
  std::string signal;
  std::string chain;
  int runs = 0;
  int with_mean = 0;
  int pass = 0;
  double z_mean = NAN;
  double z_sd = NAN;
  double error_median_abs = NAN;
  double error_mean = NAN;
  std::int64_t converged_over = 0;
  int runs_converged_over = 0;
  double t_converged_median_s = NAN;
  int never_converged = 0;
  double readout_rms_px = NAN;
  double settle_median_s = NAN;
  double settle_p95_s = NAN;
  double readout_median_us = NAN;
  int calibration_failures = 0;
  std::vector<double> offsets_incr;  // shadowed: per instrument
};

// Aggregates one chain of every run of a scene and signal. With `per_instrument`,
// errors are taken about each instrument's mean final error (a constant offset is allowed).
Row aggregate(const std::vector<ChainResult>& runs, bool per_instrument) {
  Row row;
  row.runs = static_cast<int>(runs.size());
  std::vector<double> offsets(runs.size(), 0.0);
  std::vector<double> inflate(runs.size(), 1.0);  // an estimated offset takes 1/n of each run's own error
  if (per_instrument) {
    for (std::size_t first = 0; first < runs.size(); first += kRunsPerInstrument) {
      const std::size_t last = std::min(runs.size(), first + kRunsPerInstrument);
      double sum = 0.0;
      int n = 0;
      for (std::size_t i = first; i < last; ++i) {
        if (runs[i].final_mean) sum += runs[i].final_error_incr, ++n;
      }
      const double offset = n > 0 ? sum / n : 0.0;
      row.offsets_incr.push_back(offset);
      for (std::size_t i = first; i < last; ++i) {
        offsets[i] = offset;
        inflate[i] = n > 1 ? std::sqrt(static_cast<double>(n) / (n - 1)) : 1.0;
      }
    }
  }
  std::vector<double> z;
  std::vector<double> abs_error;
  std::vector<double> errors;
  std::vector<double> t_converged;
  std::vector<double> settle;
  std::vector<double> readout_us;
  double readout_sq = 0.0;
  std::int64_t readout_n = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ChainResult& c = runs[i];
    row.calibration_failures += c.calibrated ? 0 : 1;
    if (c.final_mean) {
      ++row.with_mean;
      const double e = (c.final_error_incr - offsets[i]) * inflate[i];
      const double zi = e / c.final_sigma_incr;
      z.push_back(zi);
      abs_error.push_back(std::abs(e));
      errors.push_back(c.final_error_incr);
      row.pass += (std::abs(e) <= kMeanTolIncr && std::abs(zi) <= kZTol) ? 1 : 0;
    }
    int over = 0;
    for (std::size_t k = 0; k < c.converged_error_incr.size(); ++k) {
      over += std::abs(c.converged_error_incr[k] - offsets[i]) > kConvergedZ * c.converged_sigma_incr[k] ? 1 : 0;
    }
    row.converged_over += over;
    row.runs_converged_over += over > 0 ? 1 : 0;
    if (std::isnan(c.first_converged_s))
      ++row.never_converged;
    else
      t_converged.push_back(c.first_converged_s);
    settle.push_back(c.settled_s);
    readout_sq += c.readout_sum_sq_px;
    readout_n += c.readout_ok;
    std::vector<float> us = c.readout_us;
    if (!us.empty()) {
      std::nth_element(us.begin(), us.begin() + static_cast<std::ptrdiff_t>(us.size() / 2), us.end());
      readout_us.push_back(us[us.size() / 2]);
    }
  }
  if (!z.empty()) {
    double s = 0.0;
    for (double v : z) s += v;
    row.z_mean = s / static_cast<double>(z.size());
    double ss = 0.0;
    for (double v : z) ss += (v - row.z_mean) * (v - row.z_mean);
    row.z_sd = z.size() > 1 ? std::sqrt(ss / static_cast<double>(z.size() - 1)) : NAN;
    row.error_median_abs = quantile(abs_error, 0.5);
    double es = 0.0;
    for (double v : errors) es += v;
    row.error_mean = es / static_cast<double>(errors.size());
  }
  row.t_converged_median_s = quantile(t_converged, 0.5);
  row.readout_rms_px = readout_n > 0 ? std::sqrt(readout_sq / static_cast<double>(readout_n)) : NAN;
  row.settle_median_s = quantile(settle, 0.5);
  row.settle_p95_s = quantile(settle, 0.95);
  row.readout_median_us = quantile(readout_us, 0.5);
  return row;
}

void print_header() {
  std::printf(
      "| scene | signal | chain | runs | pass %% | SD(z) | mean z | median |err| incr | mean err incr | "
      "conv. frames |z|>5 (runs) | median t conv. s | never conv. | readout RMS px | t(+-1e-3) median / 95 %% s | "
      "chain us/frame |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
}

void print_row(const Row& r, bool clean) {
  char settle[64] = "";
  char rms[32] = "";
  if (clean) {
    std::snprintf(settle, sizeof settle, "%.0f / %.0f", r.settle_median_s, r.settle_p95_s);
    std::snprintf(rms, sizeof rms, "%.5f", r.readout_rms_px);
  }
  std::printf("| %s | %s | %s | %d | %.0f | %.2f | %+.2f | %.2e | %+.2e | %lld (%d) | %.0f | %d | %s | %s | %.1f |\n",
              r.scene.c_str(), r.signal.c_str(), r.chain.c_str(), r.runs, r.runs > 0 ? 100.0 * r.pass / r.runs : 0.0,
              r.z_sd, r.z_mean, r.error_median_abs, r.error_mean, static_cast<long long>(r.converged_over),
              r.runs_converged_over, r.t_converged_median_s, r.never_converged, rms, settle, r.readout_median_us);
}

// ---- options and main -------------------------------------------------------------------------

struct Options {
  int seeds = 50;
  int first_seed = 0;  // --first-seed: look at one run of a table again
  std::vector<std::string> scenes;
  std::vector<Signal> signals{Signal::gyro, Signal::tape_zero};
  double duration_scale = 1.0;
  int threads = 2;
  bool holdout = false;
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at <= list.size()) {
    const std::size_t comma = std::min(list.find(',', at), list.size());
    if (comma > at) out.push_back(list.substr(at, comma - at));
    at = comma + 1;
  }
  return out;
}

void usage() {
  std::printf(
      "usage: bench_trust_scenes [--seeds N] [--scenes a,b,...] [--signals gyro,tape-zero] [--duration-scale F]\n"
      "                          [--first-seed K] [--threads N] [--holdout] [--list]\n"
      "  --seeds N           runs per scene and signal (default 50: the issue's target)\n"
      "  --scenes LIST       scenes to run (default all; --list shows them)\n"
      "  --first-seed K      start at seed index K (with --seeds 1: one run of a table again)\n"
      "  --duration-scale F  shorten the runs for development (default 1: 900 s gyro, 300 s tape zero)\n"
      "  --holdout           the hold-out set (other seeds and display geometry): report it separately\n"
      "  --diag              per run on stderr: the final mean's error split into the map's and the pointer's\n"
      "  --dump-first-frame DIR  each run's first frame as DIR/<scene>-<signal>-seed<K>.png\n"
      "examples:\n"
      "  bench_trust_scenes                                     # the full table (hours on 2 cores)\n"
      "  bench_trust_scenes --seeds 4 --scenes step,drift --duration-scale 0.3\n"
      "  bench_trust_scenes --holdout --seeds 10\n");
}

Options parse(int argc, char** argv) {
  Options o;
  for (const auto& s : kScenes) o.scenes.emplace_back(s.name);
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_trust_scenes: %s needs a value\n", k.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (k == "--seeds") {
      o.seeds = std::max(1, std::atoi(value().c_str()));
    } else if (k == "--first-seed") {
      o.first_seed = std::max(0, std::atoi(value().c_str()));
    } else if (k == "--scenes") {
      o.scenes = split(value());
    } else if (k == "--signals") {
      o.signals.clear();
      for (const auto& s : split(value())) {
        if (s == "gyro")
          o.signals.push_back(Signal::gyro);
        else if (s == "tape-zero")
          o.signals.push_back(Signal::tape_zero);
        else {
          std::fprintf(stderr, "bench_trust_scenes: --signals takes gyro and/or tape-zero, not '%s'\n", s.c_str());
          std::exit(2);
        }
      }
    } else if (k == "--duration-scale") {
      o.duration_scale = std::atof(value().c_str());
      if (!(o.duration_scale > 0.01 && o.duration_scale <= 10.0)) {
        std::fprintf(stderr, "bench_trust_scenes: --duration-scale must be in (0.01, 10]\n");
        std::exit(2);
      }
    } else if (k == "--threads") {
      o.threads = std::max(1, std::atoi(value().c_str()));
    } else if (k == "--diag") {
      g_diag = true;
    } else if (k == "--dump-first-frame") {
      g_dump_dir = value();
    } else if (k == "--holdout") {
      o.holdout = true;
    } else if (k == "--list") {
      for (const auto& s : kScenes) std::printf("  %-11s %s\n", s.name, s.description);
      std::exit(0);
    } else if (k == "--help" || k == "-h") {
      usage();
      std::exit(0);
    } else {
      std::fprintf(stderr, "bench_trust_scenes: ignoring %s (--help lists the options)\n", k.c_str());
    }
  }
  for (const auto& s : o.scenes) {
    if (std::none_of(kScenes.begin(), kScenes.end(), [&](const SceneSpec& spec) { return s == spec.name; })) {
      std::fprintf(stderr, "bench_trust_scenes: unknown scene '%s' (--list shows them)\n", s.c_str());
      std::exit(2);
    }
  }
  return o;
}

template <typename F>
void parallel_for(int n, int threads, F&& body) {
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, std::min(threads, n)); ++k) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) body(i);
    });
  }
  for (auto& t : pool) t.join();
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  cv::setNumThreads(1);
  const auto start = Clock::now();
  std::printf("bench_trust_scenes (issue 11): %s set, %d seeds per scene and signal, duration x%.2f, %d threads\n",
              o.holdout ? "HOLD-OUT" : "main", o.seeds, o.duration_scale, o.threads);
  std::printf(
      "chain per frame as gyrod runs it: PointerReadout::process, IncrementalFitter::add_sample; final_summary at "
      "the end.\n"
      "chain 'surveyor': [scale] from calibrate_scale on the run's first frame (today's workflow), [pointer] rows "
      "and polarity\n"
      "  of the display, all else gyrod's defaults; chain 'truth': the scene's true [scale].\n"
      "pass: final |mean - truth| <= %.0e incr and |z| <= %.0f (target >= 95 %%); SD(z) target 0.8-1.25; "
      "conv. frames: frames in\n"
      "  state converged with |z| > %.0f (target 0); clean only: readout RMS vs truth and time until the running "
      "mean stays\n"
      "  within +-1e-3 incr (targets: within 1.2x and 10 %% of today's). chain us/frame: median readout + fit per "
      "frame.\n",
      kMeanTolIncr, kZTol, kConvergedZ);
  for (const auto& scene : o.scenes) {
    for (const auto& spec : kScenes) {
      if (scene == spec.name) std::printf("  %-11s %s\n", spec.name, spec.description);
    }
  }
  std::printf("\n");
  print_header();
  std::fflush(stdout);
  std::vector<Row> shadow_rows;
  for (const auto& scene : o.scenes) {
    for (const Signal signal : o.signals) {
      const auto group_start = Clock::now();
      const bool per_instrument = scene == "shadowed";
      std::vector<RunResult> results(static_cast<std::size_t>(o.seeds));
      std::atomic<int> failures{0};
      parallel_for(o.seeds, o.threads, [&](int i) {
        try {
          const SimulationParams params = draw_scene(scene, signal, o.first_seed + i, o.holdout, o.duration_scale);
          results[static_cast<std::size_t>(i)] = run_one(
              params, signal, per_instrument, scene + "-" + name(signal) + "-seed" + std::to_string(o.first_seed + i));
          if (g_diag) {
            for (const ChainResult* c :
                 {&results[static_cast<std::size_t>(i)].surveyor, &results[static_cast<std::size_t>(i)].truth}) {
              const double n = std::max<double>(1.0, static_cast<double>(c->diag_frames));
              std::fprintf(
                  stderr,
                  "diag %s %s seed %d %s: err %+.2e sigma %.2e (stat %.2e sys %.2e) z %+.1f | "
                  "map err avg %+.2e at mean %+.2e (z_sys %+.1f) pointer err avg %+.2e | %s | k1 %+.3f "
                  "c (%+.0f,%+.0f) | %s conv>5 %zu first at %.0f s; worst z %+.1f at %.0f s: err %+.2e stat %.2e "
                  "sys %.2e\n",
                  scene.c_str(), name(signal), o.first_seed + i,
                  c == &results[static_cast<std::size_t>(i)].surveyor ? "surveyor" : "truth", c->final_error_incr,
                  c->final_sigma_incr, c->final_sigma_stat_incr, c->final_sigma_sys_incr,
                  c->final_error_incr / c->final_sigma_incr, c->map_error_sum_incr / n, c->map_error_at_mean_incr,
                  c->map_error_at_mean_incr / c->final_sigma_sys_incr, c->pointer_error_sum_incr / n,
                  c->diag_text.c_str(), params.scene.distortion.k1, params.scene.distortion.centre_dx_px,
                  params.scene.distortion.centre_dy_px, c->final_state.c_str(), c->converged_error_incr.size(),
                  c->first_over_t_s, c->worst_z, c->worst_t_s, c->worst_error_incr, c->worst_stat_incr,
                  c->worst_sys_incr);
              const ChainResult& tc = results[static_cast<std::size_t>(i)].truth;
              std::fprintf(stderr, "diag  bins u-b from -7: map err 1e-4 incr:");
              for (std::size_t b = 0; b < 14; ++b)
                std::fprintf(stderr, " %+.1f", tc.bin_n[b] > 0 ? 1e4 * tc.map_bin_sum[b] / tc.bin_n[b] : NAN);
              std::fprintf(stderr, "\ndiag  pointer err 1e-4 incr:");
              for (std::size_t b = 0; b < 14; ++b)
                std::fprintf(stderr, " %+.1f", tc.bin_n[b] > 0 ? 1e4 * tc.ptr_bin_sum[b] / tc.bin_n[b] : NAN);
              std::fprintf(stderr, "\n");
            }
          }
        } catch (const std::exception& e) {
          ++failures;
          std::fprintf(stderr, "bench_trust_scenes: %s %s seed %d: %s\n", scene.c_str(), name(signal), o.first_seed + i,
                       e.what());
        }
      });
      std::vector<ChainResult> surveyor;
      std::vector<ChainResult> truth;
      for (auto& r : results) {
        surveyor.push_back(std::move(r.surveyor));
        truth.push_back(std::move(r.truth));
      }
      for (int which = 0; which < 2; ++which) {
        Row row = aggregate(which == 0 ? surveyor : truth, per_instrument);
        row.scene = scene;
        row.signal = name(signal);
        row.chain = which == 0 ? "surveyor" : "truth";
        print_row(row, scene == "clean");
        if (which == 0 && row.calibration_failures > 0) {
          std::printf("|  | | (calibrate_scale failed on %d runs: the true scale was used) | | | | | | | | | | | | |\n",
                      row.calibration_failures);
        }
        if (per_instrument) shadow_rows.push_back(row);
      }
      if (failures > 0) std::printf("|  | | (%d runs failed: see stderr) | | | | | | | | | | | | |\n", failures.load());
      std::fprintf(stderr, "bench_trust_scenes: %s %s done in %.0f s\n", scene.c_str(), name(signal),
                   std::chrono::duration<double>(Clock::now() - group_start).count());
      std::fflush(stdout);
    }
  }
  for (const Row& r : shadow_rows) {
    std::printf("\nshadowed %s %s: per-instrument offsets (mean final error, incr):", r.signal.c_str(),
                r.chain.c_str());
    for (double v : r.offsets_incr) std::printf(" %+.2e", v);
  }
  if (!shadow_rows.empty()) std::printf("\n");
  std::printf("\nwall time %.0f s\n", std::chrono::duration<double>(Clock::now() - start).count());
  return 0;
}
