// The automatic-tracking targets, printed: the closed loop in simulation.
//
//   physical gyro (sim/physical_gyro: the paper's (4)-(5), the alidade as input)
//     -> camera at 25 Hz (the true pointer at each frame's moment + readout noise,
//        delivered after one frame period and processing)
//     -> tracking controller (link/tracking_controller)
//     -> GeoCOM link model: one transaction at a time, round trip uniform in
//        [latency_min, latency_max] (default 50-150 ms, mean 100 ms, so ~10 Hz), the
//        instrument acting at 40-60 % of it; MOT_SetVelocity and TMC_GetAngle alternate
//     -> motorised alidade (link/DrivenAlidade, the simulated instrument's drive) -> gyro.
// The Hz(t) readings (0.15 mgon noise, a TS30's 0.5", stamped at the round trip's
// middle) after the first minute go through core/fit/readings_fit as a tracking run's
// readings do; w1K is compared with the simulator's truth (the damped slow eigenmode
// of (7)-(8) with the tape's torque removed, (21)). Each run ends with a stop condition
// (pointer lost, link failed, stop requested, gyrod stopping, in turn) and the time
// until the drive stands is measured.
//
//   bench_auto_tracking [--runs N] [--holdout] [--duration S] [--window S] [--gain G] [--ideal] [--render N]
//   [--verbose]
//
// --render N: the first N runs of each set render every frame (sim/, the clean scene) and
// read it with gyrod's readout (core/readout) instead of the noise model (~20 s a run).
// --window and --gain override the controller's defaults (for tuning on the development
// set); --ideal is a diagnosis: the alidade set to the gyro's direction every step, no loop.
//
// The development set (seeds 1..N, the default instrument) is what the controller's
// defaults were chosen on; --holdout runs seeds 100001.. on another instrument, latitude,
// scale sign, C, camera noise and latency that nothing was tuned on.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "bench/readout/sim_scene_truth.hpp"
#include "core/fit/readings_fit.hpp"
#include "core/north/angle_gon.hpp"
#include "core/readout/pointer_readout.hpp"
#include "link/alidade.hpp"
#include "link/tracking_controller.hpp"
#include "sim/display_renderer.hpp"
#include "sim/physical_gyro.hpp"

namespace {

using namespace gyrod;

struct Options {
  int runs = 100;
  int render = 0;  // the first N runs of each set: frames rendered (sim/) and read by gyrod's readout
  bool holdout = false;
  double duration_s = 1000.0;
  bool verbose = false;
  double window_s = 0.0;  // > 0: the controller's estimator window instead of its default
  double gain_per_s = 0.0;
  bool ideal = false;  // diagnosis: the alidade set to the gyro's direction every step, no loop
};
bool g_ideal = false;

struct Scenario {
  sim::PhysicalGyroParams gyro;
  link::TrackingControllerConfig controller;
  double camera_noise_incr = 0.02;  // the paper's readout (~0.3 px at 15.6 px/incr)
  double camera_delay_s = 0.045;    // one frame period + processing
  double fps = 25.0;
  double latency_min_s = 0.050;
  double latency_max_s = 0.150;
  double reading_noise_gon = 0.15e-3;
  double drive_acceleration_rad_s2 = 2.0;
  std::uint64_t seed0 = 1;
};

Scenario development() {
  return Scenario{};
}

Scenario holdout() {
  Scenario s;
  s.gyro.instrument.latitude_deg = 62.5;
  s.gyro.instrument.c1c3_per_s2 = 80.0;
  s.gyro.instrument.c4_per_s2 = 0.0690;
  s.gyro.instrument.c4t_per_s2 = 0.0061;
  s.gyro.instrument.c_gon_per_incr = 0.2013;
  s.gyro.instrument.scale_sign = -1;
  s.gyro.instrument.t_m_incr = -0.41;
  s.gyro.instrument.north_gon = 12.3456;
  s.gyro.azimuth_damping_per_s = 9.0e-4;
  s.controller.c_gon_per_incr = s.gyro.instrument.c_gon_per_incr;
  s.controller.scale_sign = -1;
  s.camera_noise_incr = 0.03;
  s.camera_delay_s = 0.06;
  s.latency_min_s = 0.070;
  s.latency_max_s = 0.160;
  s.seed0 = 100001;
  return s;
}

link::Clock::time_point at(double t_s) {
  return link::Clock::time_point{} +
         std::chrono::duration_cast<link::Clock::duration>(std::chrono::duration<double>(t_s));
}

struct RunResult {
  double rms_incr = 0.0;                 // true pointer after the first minute, every frame
  double rms_slow_incr = 0.0;            // its 1 s block means (the 1.5 Hz overtone averaged out)
  double mean_incr = 0.0;                // the true pointer's mean after the first minute
  core::fit::ReadingsFit fit;            // Hz(t) alone
  core::fit::ReadingsFit fit_corrected;  // Hz(t) + s C u(t): the gyro's direction (12)
  double w1k_truth = 0.0;
  double mean_truth_gon = 0.0;
  double max_command_velocity = 0.0;
  double max_command_acceleration = 0.0;
  double max_drive_velocity = 0.0;
  link::StopReason reason = link::StopReason::none;
  double stop_latency_s = -1.0;  // condition -> drive at rest
  std::size_t readings = 0;
  long readout_failures = 0;  // rendered frames the readout gave no position for
};

RunResult run(const Scenario& sc, int index, double duration_s, bool render) {
  std::mt19937_64 rng(sc.seed0 + static_cast<std::uint64_t>(index));
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const sim::Instrument& in = sc.gyro.instrument;
  RunResult out;
  out.w1k_truth = sim::modes_of(sc.gyro, true)[0].omega_rad_s;
  const sim::InstrumentTruth truth = sim::truth_of(in);
  out.mean_truth_gon = core::north::normalize_direction_gon(in.north_gon + in.scale_sign * truth.kt_kk *
                                                                               in.c_gon_per_incr * in.t_m_incr);

  // The gyro swinging freely at a clamped alidade the surveyor set near the pointer.
  const sim::InitialSwing swing{4.0 + 3.0 * uni(rng), 2.0 * std::numbers::pi * uni(rng), 0.005 + 0.025 * uni(rng),
                                2.0 * std::numbers::pi * uni(rng)};
  const double alidade0 = core::north::normalize_direction_gon(in.north_gon + (uni(rng) - 0.5) * 1.0);
  sim::PhysicalGyro gyro(sc.gyro, swing, alidade0);
  sim::SceneParams scene;
  scene.scale.sign = in.scale_sign;
  std::optional<sim::DisplayRenderer> renderer;
  std::optional<core::readout::PointerReadout> readout;
  cv::Mat image;
  if (render) {
    renderer.emplace(scene);
    readout.emplace(bench::readout_config_for(scene));
  }
  link::DrivenAlidade alidade(alidade0, at(0.0), sc.drive_acceleration_rad_s2);
  link::TrackingController controller(sc.controller);
  controller.start(0.0);

  const double t_stop = duration_s - 60.0 * uni(rng);
  out.reason = static_cast<link::StopReason>(1 + index % 4);
  const double t_end = t_stop + 2.0;

  struct Frame {
    double deliver_s, t_s;
    std::optional<double> u;
  };
  std::deque<Frame> frames;
  long frame_index = 0;
  double next_expose = 0.0;
  // Link: the transaction in flight.
  bool send_velocity = true;
  double next_send = 0.05;
  std::optional<std::pair<double, double>> pending_apply;  // (time, velocity)
  std::optional<std::pair<double, double>> pending_read;   // (time at the instrument, stamp)
  std::vector<core::fit::CircleReading> readings;
  std::vector<std::pair<double, double>> seen;  // (t, measured pointer): what the host saw
  bool stop_signalled = false;
  double last_cmd_t = 0.0, last_cmd_v = 0.0;
  double sum1 = 0.0, sum2 = 0.0, block_sum = 0.0, slow_sum2 = 0.0;
  long n2 = 0, block_n = 0, slow_n = 0;
  double block_start = 60.0;
  const double h = sc.gyro.step_s;

  double t = 0.0;
  while (t < t_end) {
    double next = t + h;
    next = std::min(next, next_expose);
    next = std::min(next, next_send);
    if (!frames.empty()) next = std::min(next, frames.front().deliver_s);
    if (pending_apply) next = std::min(next, pending_apply->first);
    if (pending_read) next = std::min(next, pending_read->first);
    if (!stop_signalled) next = std::min(next, t_stop);
    next = std::max(next, t);
    if (g_ideal) {
      gyro.advance_to(next, gyro.azimuth_gon());
    } else {
      gyro.advance_to(next, alidade.hz_gon(at(next)));
    }
    t = next;
    out.max_drive_velocity = std::max(out.max_drive_velocity, std::abs(alidade.velocity_rad_s(at(t))));

    if (!stop_signalled && t >= t_stop) {
      stop_signalled = true;
      if (out.reason != link::StopReason::pointer_lost) controller.stop(out.reason, t);
    }
    if (t >= next_expose) {
      const double u = gyro.pointer_incr();
      const bool lost = stop_signalled && out.reason == link::StopReason::pointer_lost;
      std::optional<double> measured = u + sc.camera_noise_incr * normal(rng);
      if (render) {
        // The clean scene (docs/simulator.md) with the pointer where the gyro puts it,
        // read by gyrod's own readout (core/readout): what the daemon would see.
        sim::FrameExposure exposure;
        exposure.pointer_x_px[0] = scene.scale.zero_px + scene.scale.sign * scene.scale.px_per_incr * u;
        exposure.noise_seed = (static_cast<std::uint64_t>(index) << 32) + static_cast<std::uint64_t>(frame_index);
        renderer->render(exposure, image);
        const core::readout::PointerReading reading = readout->process(image);
        measured = reading.status == core::readout::ReadoutStatus::ok ? std::optional<double>(reading.position_incr)
                                                                      : std::nullopt;
        if (!measured) ++out.readout_failures;
      }
      if (lost) measured.reset();
      frames.push_back({t + sc.camera_delay_s, t, measured});
      if (measured) seen.emplace_back(t, *measured);
      if (t >= 60.0 && t < t_stop) {
        sum1 += u;
        sum2 += u * u;
        ++n2;
        if (t >= block_start + 1.0) {
          if (block_n > 0) {
            const double m = block_sum / block_n;
            slow_sum2 += m * m;
            ++slow_n;
          }
          block_start += 1.0;
          block_sum = 0.0;
          block_n = 0;
        }
        block_sum += u;
        ++block_n;
      }
      ++frame_index;
      next_expose = static_cast<double>(frame_index) / sc.fps + 0.002 * (uni(rng) - 0.5);
    }
    while (!frames.empty() && frames.front().deliver_s <= t) {
      controller.on_frame(frames.front().t_s, frames.front().u);
      frames.pop_front();
    }
    if (pending_apply && pending_apply->first <= t) {
      alidade.command_velocity(pending_apply->second, at(t));
      pending_apply.reset();
    }
    if (pending_read && pending_read->first <= t) {
      const double hz = (g_ideal ? gyro.alidade_gon() : alidade.hz_gon(at(t))) + sc.reading_noise_gon * normal(rng);
      if (pending_read->second >= 60.0 && pending_read->second < t_stop) {
        readings.push_back({pending_read->second, core::north::normalize_direction_gon(hz)});
      }
      pending_read.reset();
    }
    if (t >= next_send) {
      const double round_trip = sc.latency_min_s + (sc.latency_max_s - sc.latency_min_s) * uni(rng);
      const double outbound = round_trip * (0.4 + 0.2 * uni(rng));
      // A stop goes out in the next transaction, ahead of a reading.
      if (controller.stopping() && !controller.at_rest()) send_velocity = true;
      if (send_velocity) {
        const link::TrackingCommand c = controller.command(t);
        out.max_command_velocity = std::max(out.max_command_velocity, std::abs(c.velocity_rad_s));
        if (t > last_cmd_t) {
          out.max_command_acceleration =
              std::max(out.max_command_acceleration, std::abs(c.velocity_rad_s - last_cmd_v) / (t - last_cmd_t));
        }
        last_cmd_t = t;
        last_cmd_v = c.velocity_rad_s;
        pending_apply = {t + outbound, c.velocity_rad_s};
      } else {
        pending_read = {{t + outbound, t + round_trip / 2.0}};
      }
      send_velocity = !send_velocity;
      next_send = t + round_trip;
    }
    if (stop_signalled && out.stop_latency_s < 0.0 && controller.at_rest() && !pending_apply &&
        alidade.velocity_rad_s(at(t)) == 0.0) {
      out.stop_latency_s = t - t_stop;
    }
  }
  out.mean_incr = n2 > 0 ? sum1 / static_cast<double>(n2) : 0.0;
  out.rms_incr = n2 > 0 ? std::sqrt(sum2 / static_cast<double>(n2)) : 0.0;
  out.rms_slow_incr = slow_n > 0 ? std::sqrt(slow_sum2 / static_cast<double>(slow_n)) : 0.0;
  core::fit::ReadingsFitConfig fc;
  fc.reading_sigma_gon = sc.reading_noise_gon;
  fc.timing_sigma_s = 0.01;  // the stamp's error: the round trip's asymmetry
  out.readings = readings.size();
  out.fit = core::fit::fit_readings(readings, fc);
  // The same readings plus s C times the pointer the camera saw within +-0.1 s of each.
  std::vector<core::fit::CircleReading> corrected;
  for (const auto& r : readings) {
    auto it = std::lower_bound(seen.begin(), seen.end(), std::make_pair(r.t_s - 0.1, -1e300));
    double sum = 0.0;
    int n = 0;
    for (; it != seen.end() && it->first <= r.t_s + 0.1; ++it, ++n) sum += it->second;
    if (n == 0) continue;
    corrected.push_back(
        {r.t_s, core::north::normalize_direction_gon(r.hz_gon + in.scale_sign * in.c_gon_per_incr * sum / n)});
  }
  out.fit_corrected = core::fit::fit_readings(corrected, fc);
  return out;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), q * static_cast<double>(v.size())))];
}

void report(const char* name, const Scenario& sc, const Options& o) {
  std::vector<double> rms, rms_slow, z, z_mean, zc;
  int within_c = 0;
  double max_v = 0.0, max_a = 0.0, max_drive = 0.0;
  std::map<link::StopReason, std::vector<double>> stops;
  int determined = 0, within = 0, stop_missing = 0;
  for (int i = 0; i < o.runs; ++i) {
    const RunResult r = run(sc, i, o.duration_s, i < o.render);
    if (i < o.render) {
      std::printf("  rendered run %d: rms %.4f incr (1 s means %.4f), readout failures %ld, w1K z %+.2f\n", i,
                  r.rms_incr, r.rms_slow_incr, r.readout_failures,
                  r.fit.w1k_rad_s ? (r.fit.w1k_rad_s->value - r.w1k_truth) / r.fit.w1k_rad_s->sigma : NAN);
    }
    rms.push_back(r.rms_incr);
    rms_slow.push_back(r.rms_slow_incr);
    max_v = std::max(max_v, r.max_command_velocity);
    max_a = std::max(max_a, r.max_command_acceleration);
    max_drive = std::max(max_drive, r.max_drive_velocity);
    if (r.stop_latency_s < 0.0) ++stop_missing;
    stops[r.reason].push_back(r.stop_latency_s);
    double zi = NAN;
    if (r.fit.determined && r.fit.w1k_rad_s) {
      ++determined;
      zi = (r.fit.w1k_rad_s->value - r.w1k_truth) / r.fit.w1k_rad_s->sigma;
      z.push_back(zi);
      if (std::abs(zi) <= 3.0) ++within;
      if (r.fit.mean_gon) {
        z_mean.push_back(core::north::normalize_difference_gon(r.fit.mean_gon->value - r.mean_truth_gon) /
                         r.fit.mean_gon->sigma);
      }
    }
    if (r.fit_corrected.determined && r.fit_corrected.w1k_rad_s) {
      const double v = (r.fit_corrected.w1k_rad_s->value - r.w1k_truth) / r.fit_corrected.w1k_rad_s->sigma;
      zc.push_back(v);
      if (std::abs(v) <= 3.0) ++within_c;
    }
    if (o.verbose) {
      std::printf(
          "  run %3d: mean %+.5f rms %.4f incr (1 s means %.4f), readings %zu, w1K %s z %+.2f, sigma %.2e, stop %s "
          "%.3f s\n",
          i, r.mean_incr, r.rms_incr, r.rms_slow_incr, r.readings, r.fit.determined ? "fit" : r.fit.reason.c_str(), zi,
          r.fit.w1k_rad_s ? r.fit.w1k_rad_s->sigma : 0.0, std::string(link::to_string(r.reason)).c_str(),
          r.stop_latency_s);
    }
  }
  double z_sum = 0.0, z_sum2 = 0.0;
  for (double v : z) {
    z_sum += v;
    z_sum2 += v * v;
  }
  const double n = std::max<double>(1.0, static_cast<double>(z.size()));
  std::printf(
      "\n== %s: %d runs of %.0f s (seeds %llu..), latitude %.2f deg, C %.4f gon/incr, sign %+d, camera noise %.3f "
      "incr, GeoCOM round trip %.0f-%.0f ms\n",
      name, o.runs, o.duration_s, static_cast<unsigned long long>(sc.seed0), sc.gyro.instrument.latitude_deg,
      sc.gyro.instrument.c_gon_per_incr, sc.gyro.instrument.scale_sign, sc.camera_noise_incr, sc.latency_min_s * 1e3,
      sc.latency_max_s * 1e3);
  std::printf(
      "tracking error RMS after the first minute (true pointer, every frame): median %.4f, max %.4f incr (target <= "
      "0.05)\n",
      quantile(rms, 0.5), quantile(rms, 1.0));
  std::printf("  of its 1 s means (without the 1.5 Hz overtone): median %.4f, max %.4f incr\n", quantile(rms_slow, 0.5),
              quantile(rms_slow, 1.0));
  std::printf(
      "w1K from Hz(t) through the readings fit: determined %d/%d, |z| <= 3 in %d/%d = %.1f %% (target >= 95 %%); z "
      "mean %+.2f, rms %.2f\n",
      determined, o.runs, within, o.runs, 100.0 * within / o.runs, z_sum / n, std::sqrt(z_sum2 / n));
  {
    double a = 0.0, b = 0.0;
    for (double v : zc) {
      a += v;
      b += v * v;
    }
    const double m = std::max<double>(1.0, static_cast<double>(zc.size()));
    std::printf(
        "  with each reading corrected by the camera's pointer (Hz + s C u): |z| <= 3 in %d/%d = %.1f %%; z mean "
        "%+.2f, rms %.2f\n",
        within_c, o.runs, 100.0 * within_c / o.runs, a / m, std::sqrt(b / m));
  }
  if (!z_mean.empty()) {
    double s = 0.0;
    for (double v : z_mean) s += v * v;
    std::printf("  tracking mean N vs truth: z rms %.2f\n", std::sqrt(s / static_cast<double>(z_mean.size())));
  }
  std::printf(
      "limits: commanded |v| max %.3e rad/s (limit %.3e), commanded |dv/dt| max %.3e rad/s^2 (limit %.3e); drive |v| "
      "max %.3e rad/s\n",
      max_v, sc.controller.limits.max_velocity_rad_s, max_a, sc.controller.limits.max_acceleration_rad_s2, max_drive);
  std::printf("stop (condition -> drive at rest, target <= 0.5 s):");
  for (const auto& [reason, v] : stops) {
    std::printf("  %s max %.3f s (%zu)", std::string(link::to_string(reason)).c_str(), quantile(v, 1.0), v.size());
  }
  std::printf("%s\n", stop_missing > 0 ? "  SOME DRIVES NEVER STOPPED" : "");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      o.runs = std::atoi(argv[++i]);
    } else if (a == "--duration" && i + 1 < argc) {
      o.duration_s = std::atof(argv[++i]);
    } else if (a == "--holdout") {
      o.holdout = true;
    } else if (a == "--window" && i + 1 < argc) {
      o.window_s = std::atof(argv[++i]);
    } else if (a == "--gain" && i + 1 < argc) {
      o.gain_per_s = std::atof(argv[++i]);
    } else if (a == "--ideal") {
      g_ideal = true;
    } else if (a == "--render" && i + 1 < argc) {
      o.render = std::atoi(argv[++i]);
    } else if (a == "--verbose") {
      o.verbose = true;
    } else {
      std::fprintf(stderr,
                   "usage: bench_auto_tracking [--runs N] [--holdout] [--duration S] [--window S] [--gain G] [--ideal] "
                   "[--verbose]\n");
      return 2;
    }
  }
  if (o.runs < 1 || !(o.duration_s >= 300.0)) {
    std::fprintf(stderr, "bench_auto_tracking: --runs must be >= 1 and --duration >= 300 s\n");
    return 2;
  }
  const auto tuned = [&](Scenario sc) {
    if (o.window_s > 0.0) sc.controller.estimator_window_s = o.window_s;
    if (o.gain_per_s > 0.0) sc.controller.gain_per_s = o.gain_per_s;
    return sc;
  };
  report("development set", tuned(development()), o);
  if (o.holdout) report("holdout (nothing tuned on it)", tuned(holdout()), o);
  return 0;
}
