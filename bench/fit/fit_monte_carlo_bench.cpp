// Monte Carlo of the oscillation fitter on simulated series of the paper's gyro
// set (Table 2): bias, scatter against the Cramer-Rao bound, calibration of the reported
// sigma, honesty of the running sigma_b during the first periods, and the time until the
// running mean stays within +-1e-3 incr (with and without priors), and the false alarms
// of the fit's checks (docs/fitter.md, "Checks") on these clean runs and on tape-zero
// runs: every sample is given with the readout's sigma (the noise), as the daemon does.
// Prints every figure.
//
//   bench_fit_monte_carlo [--runs 400] [--time-runs 200] [--threads 2] [--seed 1]
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <numbers>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/fit/batch_fit.hpp"
#include "core/fit/cramer_rao.hpp"
#include "core/fit/incremental_fitter.hpp"
#include "core/fit/synthetic_series.hpp"

namespace {

using gyrod::core::OscillationModel;
using namespace gyrod::core::fit;

struct Options {
  int runs = 400;
  int time_runs = 200;
  int threads = 2;
  std::uint64_t seed = 1;
};

Options parse(int argc, char** argv) {
  // scripts/run-bench hands its arguments to every benchmark: unknown ones are ignored.
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const bool has_value = i + 1 < argc;
    auto value = [&] { return has_value ? std::strtol(argv[++i], nullptr, 10) : 0L; };
    if (k == "--runs" && has_value) {
      o.runs = static_cast<int>(std::max(10L, value()));
    } else if (k == "--time-runs" && has_value) {
      o.time_runs = static_cast<int>(std::max(10L, value()));
    } else if (k == "--threads" && has_value) {
      o.threads = static_cast<int>(std::max(1L, value()));
    } else if (k == "--seed" && has_value) {
      o.seed = static_cast<std::uint64_t>(value());
    } else {
      std::fprintf(stderr,
                   "bench_fit_monte_carlo: ignoring %s (options: --runs N --time-runs N --threads N --seed N)\n",
                   k.c_str());
    }
  }
  return o;
}

template <typename F>
void parallel_for(int n, int threads, F&& body) {
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int k = 0; k < std::max(1, threads); ++k) {
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) body(i);
    });
  }
  for (auto& t : pool) t.join();
}

struct Stats {
  double mean = 0.0;
  double sd = 0.0;
};
Stats stats(const std::vector<double>& v) {
  Stats s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / std::max<double>(1.0, static_cast<double>(v.size()) - 1.0));
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// ---- the checks on clean data: how often they cry wolf ---------------------------------

struct CheckTally {
  std::int64_t frames_with_mean = 0;
  std::int64_t suspect_frames = 0;
  std::int64_t events = 0;
  std::int64_t inflated_frames = 0;  // sigma inflated for correlated residuals
  double max_inflation = 1.0;
  bool summary_suspect = false;
  void take(const FitEstimate& e) {
    if (e.mean_incr) ++frames_with_mean;
    if (e.state == FitState::suspect) ++suspect_frames;
    if (e.event) ++events;
    if (e.checks.sigma_inflation > 1.0) ++inflated_frames;
    max_inflation = std::max(max_inflation, e.checks.sigma_inflation);
  }
  [[nodiscard]] bool alarmed() const { return suspect_frames > 0 || events > 0 || summary_suspect; }
};

void print_tally(const char* name, const std::vector<CheckTally>& runs) {
  std::int64_t alarmed = 0;
  std::int64_t suspect = 0;
  std::int64_t events = 0;
  std::int64_t frames = 0;
  std::int64_t inflated = 0;
  std::int64_t runs_inflated = 0;
  double worst = 1.0;
  for (const auto& r : runs) {
    alarmed += r.alarmed() ? 1 : 0;
    suspect += r.suspect_frames;
    events += r.events;
    frames += r.frames_with_mean;
    inflated += r.inflated_frames;
    runs_inflated += r.inflated_frames > 0 ? 1 : 0;
    worst = std::max(worst, r.max_inflation);
  }
  const double n = static_cast<double>(runs.size());
  // 95 % upper bound of the per-run rate: the rule of three when none, else normal approximation.
  const double rate = static_cast<double>(alarmed) / n;
  const double upper = alarmed == 0 ? 3.0 / n : rate + 1.96 * std::sqrt(rate * (1.0 - rate) / n);
  std::printf(
      "  checks, %-34s runs suspect or with an event: %lld of %zu (false-alarm rate <= %.2g per run, 95 %%); "
      "suspect frames %lld, events %lld; sigma inflated in %.3f %% of the frames with a mean (%lld runs), by at "
      "most x%.3f\n",
      name, static_cast<long long>(alarmed), runs.size(), upper, static_cast<long long>(suspect),
      static_cast<long long>(events), 100.0 * static_cast<double>(inflated) / std::max<double>(1.0, frames),
      static_cast<long long>(runs_inflated), worst);
}

// ---- 1. accuracy at the end of a 900 s run -------------------------------------------

struct EndResult {
  double b_sum, sb_sum, w_sum, sw_sum;  // final summary
  double b_run, sb_run, w_run, sw_run;  // running estimate at the last frame
  double b_bat, sb_bat, w_bat, sw_bat;  // batch fit
  double crb_b, crb_w;
  bool with_batch;
  double worst_z;       // largest |b - truth| / sigma_b over every frame that reported b
  double first_mean_s;  // first frame with a mean
  bool ok;
};

constexpr int kBatchRuns = 100;

const std::vector<double> kCheckpointsP = {0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.75, 1.0, 1.5};

struct Checkpoint {
  bool reported = false;
  double z = 0.0;
  double sigma = 0.0;
};

void print_row(const char* name, const std::vector<double>& est, const std::vector<double>& sig, double truth,
               double crb) {
  std::vector<double> err(est.size());
  std::vector<double> z(est.size());
  for (std::size_t i = 0; i < est.size(); ++i) {
    err[i] = est[i] - truth;
    z[i] = err[i] / sig[i];
  }
  const Stats e = stats(err);
  const Stats s = stats(sig);
  const Stats zs = stats(z);
  const double n = static_cast<double>(est.size());
  std::printf(
      "  %-22s bias %+.3f sigma (+-%.3f)  SD %.3e = %.3f CRB  mean reported sigma %.3e = %.3f CRB  "
      "SD(z) %.3f\n",
      name, e.mean / e.sd, 1.0 / std::sqrt(n), e.sd, e.sd / crb, s.mean, s.mean / crb, zs.sd);
}

void accuracy(const Options& o) {
  const OscillationModel truth = OscillationModel::paper_gyro();
  std::vector<EndResult> res(static_cast<std::size_t>(o.runs));
  std::vector<std::vector<Checkpoint>> cps(static_cast<std::size_t>(o.runs));
  std::vector<CheckTally> tallies(static_cast<std::size_t>(o.runs));
  const double period = 2.0 * std::numbers::pi / truth.main.omega_rad_s;
  parallel_for(o.runs, o.threads, [&](int i) {
    SeriesSpec spec;
    spec.seed = o.seed * 1000003 + static_cast<std::uint64_t>(i);
    spec.noise_incr = 0.02;
    const Series s = make_series(spec);
    const FitConfig cfg = FitConfig::defaults_for(MeasurementKind::gyro);
    IncrementalFitter f(cfg);
    std::vector<Checkpoint> cp(kCheckpointsP.size());
    std::size_t next_cp = 0;
    double worst_z = 0.0;
    double first_mean_s = -1.0;
    CheckTally tally;
    for (std::size_t k = 0; k < s.t_s.size(); ++k) {
      f.add_sample(s.t_s[k], s.u_incr[k], spec.noise_incr);
      tally.take(f.estimate());
      if (const auto& m = f.estimate().mean_incr) {
        worst_z = std::max(worst_z, std::abs(m->value - truth.mean_incr) / m->sigma);
        if (first_mean_s < 0) first_mean_s = s.t_s[k];
      }
      while (next_cp < kCheckpointsP.size() && s.t_s[k] >= kCheckpointsP[next_cp] * period) {
        const auto& e = f.estimate();
        if (e.mean_incr)
          cp[next_cp] = {true, (e.mean_incr->value - truth.mean_incr) / e.mean_incr->sigma, e.mean_incr->sigma};
        ++next_cp;
      }
    }
    EndResult r{};
    r.worst_z = worst_z;
    r.first_mean_s = first_mean_s;
    const FitEstimate run = f.estimate();
    const FitEstimate sum = f.final_summary();
    tally.summary_suspect = sum.state == FitState::suspect;
    tallies[static_cast<std::size_t>(i)] = tally;
    // The batch fit (an independent solver of the same objective) on the first
    // kBatchRuns runs: it agrees with the summary to ~1e-3 sigma, and costs as much again.
    const bool with_batch = i < kBatchRuns;
    const BatchFitResult bat = with_batch ? fit_batch(s.t_s, s.u_incr, cfg) : BatchFitResult{};
    r.with_batch = with_batch && bat.estimate.mean_incr && bat.estimate.omega_rad_s;
    r.ok = run.mean_incr && sum.mean_incr && run.omega_rad_s && sum.omega_rad_s;
    if (r.ok) {
      r.b_run = run.mean_incr->value, r.sb_run = run.mean_incr->sigma;
      r.w_run = run.omega_rad_s->value, r.sw_run = run.omega_rad_s->sigma;
      r.b_sum = sum.mean_incr->value, r.sb_sum = sum.mean_incr->sigma;
      r.w_sum = sum.omega_rad_s->value, r.sw_sum = sum.omega_rad_s->sigma;
      if (r.with_batch) {
        r.b_bat = bat.estimate.mean_incr->value, r.sb_bat = bat.estimate.mean_incr->sigma;
        r.w_bat = bat.estimate.omega_rad_s->value, r.sw_bat = bat.estimate.omega_rad_s->sigma;
      }
      const auto crb = cramer_rao_bound(truth, s.t_s, spec.noise_incr, cfg);
      r.ok = crb.has_value();
      if (crb) {
        r.crb_b = crb->sigma_mean_incr;
        r.crb_w = crb->sigma_omega_rad_s;
      }
    }
    res[static_cast<std::size_t>(i)] = r;
    cps[static_cast<std::size_t>(i)] = cp;
  });
  std::vector<double> b_sum, sb_sum, w_sum, sw_sum, b_run, sb_run, w_run, sw_run, b_bat, sb_bat, w_bat, sw_bat;
  double crb_b2 = 0.0;
  double crb_w2 = 0.0;
  double max_run_vs_batch = 0.0;
  double max_sum_vs_batch = 0.0;
  int failed = 0;
  for (const auto& r : res) {
    if (!r.ok) {
      ++failed;
      continue;
    }
    b_sum.push_back(r.b_sum), sb_sum.push_back(r.sb_sum), w_sum.push_back(r.w_sum), sw_sum.push_back(r.sw_sum);
    b_run.push_back(r.b_run), sb_run.push_back(r.sb_run), w_run.push_back(r.w_run), sw_run.push_back(r.sw_run);
    crb_b2 += r.crb_b * r.crb_b;
    crb_w2 += r.crb_w * r.crb_w;
    if (!r.with_batch) continue;
    b_bat.push_back(r.b_bat), sb_bat.push_back(r.sb_bat), w_bat.push_back(r.w_bat), sw_bat.push_back(r.sw_bat);
    max_run_vs_batch =
        std::max({max_run_vs_batch, std::abs(r.b_run - r.b_bat) / r.sb_bat, std::abs(r.w_run - r.w_bat) / r.sw_bat});
    max_sum_vs_batch =
        std::max({max_sum_vs_batch, std::abs(r.b_sum - r.b_bat) / r.sb_bat, std::abs(r.w_sum - r.w_bat) / r.sw_bat});
  }
  const double n_ok = static_cast<double>(b_sum.size());
  const double crb_b = std::sqrt(crb_b2 / n_ok);
  const double crb_w = std::sqrt(crb_w2 / n_ok);
  std::printf(
      "\n== 1. paper gyro set (Table 2), 900 s at 25 Hz, jitter 2 ms, 1 %% lost frames, readout noise "
      "0.02 incr: %d runs (%d without a determined fit) ==\n",
      o.runs, failed);
  std::printf(
      "  Cramer-Rao bounds (model as fitted, at the true parameters, each run's timestamps; RMS over runs):\n"
      "    sigma_b >= %.4e incr    sigma_w >= %.4e rad/s\n",
      crb_b, crb_w);
  std::printf(
      "  targets: |bias| <= 0.1 sigma; SD <= 1.1 CRB; SD(z) in [0.9, 1.1], z = (estimate - truth) / reported "
      "sigma\n");
  print_row("b  final summary", b_sum, sb_sum, truth.mean_incr, crb_b);
  print_row("w  final summary", w_sum, sw_sum, truth.main.omega_rad_s, crb_w);
  print_row("b  running, last frame", b_run, sb_run, truth.mean_incr, crb_b);
  print_row("w  running, last frame", w_run, sw_run, truth.main.omega_rad_s, crb_w);
  char label[48];
  std::snprintf(label, sizeof label, "b  batch fit (%zu runs)", b_bat.size());
  print_row(label, b_bat, sb_bat, truth.mean_incr, crb_b);
  std::snprintf(label, sizeof label, "w  batch fit (%zu runs)", w_bat.size());
  print_row(label, w_bat, sw_bat, truth.main.omega_rad_s, crb_w);
  std::printf(
      "  on those runs: running (last frame) vs batch: max |diff| %.4f sigma; final summary vs batch: max |diff| "
      "%.2e sigma\n",
      max_run_vs_batch, max_sum_vs_batch);

  print_tally("gyro 900 s, noise 0.02 incr:", tallies);

  std::vector<double> worst;
  std::vector<double> first;
  for (const auto& r : res) {
    worst.push_back(r.worst_z);
    first.push_back(r.first_mean_s / period);
  }
  std::printf("\n== 2. honesty of the running mean during the first periods (same runs) ==\n");
  std::printf(
      "  largest |b - truth| / sigma_b over every frame of a run that reported b: median %.2f, 99 %% %.2f, "
      "max %.2f; runs with any |z| > 5: %d\n",
      quantile(worst, 0.5), quantile(worst, 0.99), *std::max_element(worst.begin(), worst.end()),
      static_cast<int>(std::count_if(worst.begin(), worst.end(), [](double w) { return w > 5.0; })));
  std::printf("  first frame with a mean: median %.3f period, earliest %.3f period\n", quantile(first, 0.5),
              *std::min_element(first.begin(), first.end()));
  std::printf(
      "  t/P    reported   SD(z)   |z|>3    |z|>5    median sigma_b   (z = (b - truth) / sigma_b, when "
      "reported)\n");
  for (std::size_t c = 0; c < kCheckpointsP.size(); ++c) {
    std::vector<double> z;
    std::vector<double> sig;
    int over3 = 0;
    int over5 = 0;
    for (const auto& cp : cps) {
      if (!cp[c].reported) continue;
      z.push_back(cp[c].z);
      sig.push_back(cp[c].sigma);
      over3 += std::abs(cp[c].z) > 3 ? 1 : 0;
      over5 += std::abs(cp[c].z) > 5 ? 1 : 0;
    }
    const double n = std::max<double>(1.0, static_cast<double>(z.size()));
    std::printf("  %.2f   %5.1f %%   %6.3f  %5.1f %%  %5.1f %%   %.3e\n", kCheckpointsP[c],
                100.0 * static_cast<double>(z.size()) / o.runs, stats(z).sd, 100.0 * over3 / n, 100.0 * over5 / n,
                quantile(sig, 0.5));
  }
}

// ---- 2. time to +-1e-3 incr ------------------------------------------------------------

struct BandResult {
  double settled_at_s = 0.0;
  double worst_z = 0.0;
  CheckTally tally;
};

BandResult time_to_band(const Series& s, double noise_incr, const FitConfig& cfg, double truth_b, double band) {
  IncrementalFitter f(cfg);
  BandResult r;
  for (std::size_t k = 0; k < s.t_s.size(); ++k) {
    f.add_sample(s.t_s[k], s.u_incr[k], noise_incr);
    r.tally.take(f.estimate());
    const auto& m = f.estimate().mean_incr;
    if (!m || std::abs(m->value - truth_b) >= band) {
      r.settled_at_s = k + 1 < s.t_s.size() ? s.t_s[k + 1] : INFINITY;
    }
    if (m) r.worst_z = std::max(r.worst_z, std::abs(m->value - truth_b) / m->sigma);
  }
  return r;
}

enum class PriorCentre { none, scattered, truth };

void time_to(const Options& o, PriorCentre centre, double prior_sigma, int runs) {
  const bool priors = centre != PriorCentre::none;
  const OscillationModel truth = OscillationModel::paper_gyro();
  const double period = 2.0 * std::numbers::pi / truth.main.omega_rad_s;
  std::vector<double> times(static_cast<std::size_t>(runs));
  std::vector<double> worst(static_cast<std::size_t>(runs));
  std::vector<CheckTally> tallies(static_cast<std::size_t>(runs));
  parallel_for(runs, o.threads, [&](int i) {
    SeriesSpec spec;
    spec.seed = o.seed * 7919 + 500000 + static_cast<std::uint64_t>(i);
    spec.noise_incr = 0.002;
    const Series s = make_series(spec);
    FitConfig cfg = FitConfig::defaults_for(MeasurementKind::gyro);
    if (priors) {
      // An earlier measurement's values scatter about the truth by their sigma (or, the
      // optimistic case, sit on it).
      std::mt19937_64 rng(spec.seed ^ 0x9e3779b97f4a7c15ULL);
      std::normal_distribution<double> g(0.0, 1.0);
      const double k = centre == PriorCentre::scattered ? prior_sigma : 0.0;
      cfg.omega_prior_rad_s = Prior{truth.main.omega_rad_s + k * g(rng), prior_sigma};
      cfg.damping_prior_per_s = Prior{truth.main.damping_per_s + k * g(rng), prior_sigma};
    }
    const BandResult r = time_to_band(s, spec.noise_incr, cfg, truth.mean_incr, 1e-3);
    times[static_cast<std::size_t>(i)] = r.settled_at_s;
    worst[static_cast<std::size_t>(i)] = r.worst_z;
    tallies[static_cast<std::size_t>(i)] = r.tally;
  });
  const double t95 = quantile(times, 0.95);
  const double t50 = quantile(times, 0.5);
  const double latest = *std::max_element(times.begin(), times.end());
  char label[96];
  if (priors) {
    std::snprintf(label, sizeof label, "priors sigma %.0e (rad/s, 1/s), %s", prior_sigma,
                  centre == PriorCentre::scattered ? "centres scattered" : "centres on truth");
  } else {
    std::snprintf(label, sizeof label, "no priors");
  }
  std::printf(
      "  %-50s 95 %% of runs: %.0f s = %.3f period  (median %.3f, latest %.3f period); largest |z| of "
      "any frame %.2f\n",
      label, t95, t95 / period, t50 / period, latest / period, *std::max_element(worst.begin(), worst.end()));
  print_tally("same runs:", tallies);
}

// ---- 4. the checks on clean tape-zero runs --------------------------------------------

void tape_zero_checks(const Options& o, double noise_incr, int runs) {
  const OscillationModel truth = OscillationModel::paper_tape_zero();
  std::vector<CheckTally> tallies(static_cast<std::size_t>(runs));
  std::vector<double> z(static_cast<std::size_t>(runs), NAN);
  parallel_for(runs, o.threads, [&](int i) {
    SeriesSpec spec;
    spec.signal = truth;
    spec.duration_s = 300.0;
    spec.seed = o.seed * 104729 + 900000 + static_cast<std::uint64_t>(i);
    spec.noise_incr = noise_incr;
    const Series s = make_series(spec);
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::tape_zero));
    CheckTally tally;
    for (std::size_t k = 0; k < s.t_s.size(); ++k) {
      f.add_sample(s.t_s[k], s.u_incr[k], noise_incr);
      tally.take(f.estimate());
    }
    const FitEstimate sum = f.final_summary();
    tally.summary_suspect = sum.state == FitState::suspect;
    if (sum.mean_incr) z[static_cast<std::size_t>(i)] = (sum.mean_incr->value - truth.mean_incr) / sum.mean_incr->sigma;
    tallies[static_cast<std::size_t>(i)] = tally;
  });
  std::vector<double> finite;
  for (double v : z) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  char label[64];
  std::snprintf(label, sizeof label, "tape zero 300 s, noise %g incr:", noise_incr);
  print_tally(label, tallies);
  std::printf("  %-43s final summary SD(z) %.3f over %zu runs\n", "", stats(finite).sd, finite.size());
}

void crb_limit(bool priors, double prior_sigma) {
  // The earliest time at which even an efficient estimator has P(|b - truth| < 1e-3) >= 95 %
  // at that single instant: 1.96 CRB_b(t) = 1e-3.
  const OscillationModel truth = OscillationModel::paper_gyro();
  const double period = 2.0 * std::numbers::pi / truth.main.omega_rad_s;
  FitConfig cfg = FitConfig::defaults_for(MeasurementKind::gyro);
  if (priors) {
    cfg.omega_prior_rad_s = Prior{truth.main.omega_rad_s, prior_sigma};
    cfg.damping_prior_per_s = Prior{truth.main.damping_per_s, prior_sigma};
  }
  for (double f = 0.05; f < 1.0; f += 0.005) {
    std::vector<double> t;
    for (double x = 0.0; x <= f * period; x += 0.04) t.push_back(x);
    const auto crb = cramer_rao_bound(truth, t, 0.002, cfg);
    if (crb && 1.96 * crb->sigma_mean_incr <= 1e-3) {
      std::printf("  %-50s Cramer-Rao limit: 1.96 CRB_b(t) = 1e-3 at %.3f period (%.0f s)\n", "", f, f * period);
      return;
    }
  }
}

// ---- 5. correlated readout errors: is sigma_b honest? ------------------------------------

enum class ReadoutError { grid, ar1 };

// The gyro set with the clean readout's white noise (2e-4 incr) plus a correlated error:
// `grid`, periodic in the position (JPEG's 8-px block grid at 15.625 px/incr: 0.512 incr)
// with 1e-3 incr amplitude; `ar1`, a first-order autoregressive error of 1e-3 incr with a
// correlation time of 2 s (a camera wobbling). The readout's sigma given to the fit is
// the error's whole RMS (an honest readout sigma: only the correlation is left to find).
void correlated_error(const Options& o, ReadoutError kind, int runs) {
  const OscillationModel truth = OscillationModel::paper_gyro();
  const double white = 2e-4;
  const double error_rms = kind == ReadoutError::grid ? 1e-3 / std::sqrt(2.0) : 1e-3;
  const double sigma_given = std::hypot(white, error_rms);
  std::vector<double> z_total(static_cast<std::size_t>(runs), NAN);
  std::vector<double> z_white(static_cast<std::size_t>(runs), NAN);
  std::vector<double> inflation(static_cast<std::size_t>(runs), NAN);
  std::vector<int> suspect(static_cast<std::size_t>(runs), 0);
  std::vector<double> worst_converged(static_cast<std::size_t>(runs), 0.0);
  parallel_for(runs, o.threads, [&](int i) {
    SeriesSpec spec;
    spec.seed = o.seed * 15485863 + 700000 + static_cast<std::uint64_t>(i);
    spec.noise_incr = white;
    Series s = make_series(spec);
    std::mt19937_64 rng(spec.seed ^ 0x5bd1e995ULL);
    std::normal_distribution<double> g(0.0, 1.0);
    const double rho = std::exp(-1.0 / (25.0 * 2.0));  // per frame, tau = 2 s
    double e = error_rms * g(rng);
    for (std::size_t k = 0; k < s.t_s.size(); ++k) {
      if (kind == ReadoutError::grid) {
        s.u_incr[k] += 1e-3 * std::sin(2.0 * std::numbers::pi * s.truth_incr[k] / 0.512);
      } else {
        e = rho * e + error_rms * std::sqrt(1.0 - rho * rho) * g(rng);
        s.u_incr[k] += e;
      }
    }
    IncrementalFitter f(FitConfig::defaults_for(MeasurementKind::gyro));
    double worst = 0.0;
    for (std::size_t k = 0; k < s.t_s.size(); ++k) {
      f.add_sample(s.t_s[k], s.u_incr[k], sigma_given);
      const FitEstimate& r = f.estimate();
      if (r.state == FitState::converged) {
        worst = std::max(worst, std::abs(r.mean_incr->value - truth.mean_incr) / r.mean_incr->sigma);
      }
    }
    const FitEstimate sum = f.final_summary();
    const auto u = static_cast<std::size_t>(i);
    worst_converged[u] = worst;
    suspect[u] = sum.state == FitState::suspect ? 1 : 0;
    if (!sum.mean_incr) return;
    const double err = sum.mean_incr->value - truth.mean_incr;
    z_total[u] = err / sum.mean_incr->sigma;
    inflation[u] = sum.checks.sigma_inflation;
    z_white[u] = err / (*sum.mean_sigma_stat_incr / sum.checks.sigma_inflation);
  });
  std::vector<double> zt;
  std::vector<double> zw;
  std::vector<double> k;
  for (std::size_t i = 0; i < z_total.size(); ++i) {
    if (!std::isfinite(z_total[i])) continue;
    zt.push_back(z_total[i]);
    zw.push_back(z_white[i]);
    k.push_back(inflation[i]);
  }
  const int suspects = std::accumulate(suspect.begin(), suspect.end(), 0);
  std::printf(
      "  %-46s SD(z) %.3f reported (%.3f had sigma_b been the white one); inflation median x%.2f; final state "
      "suspect in %d of %d runs; largest |z| of a converged frame %.2f\n",
      kind == ReadoutError::grid ? "grid error 1e-3 incr, period 0.512 incr:" : "AR(1) error 1e-3 incr, tau 2 s:",
      stats(zt).sd, stats(zw).sd, quantile(k, 0.5), suspects, runs,
      *std::max_element(worst_converged.begin(), worst_converged.end()));
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  std::printf("bench_fit_monte_carlo: %d accuracy runs, %d time-to-band runs per case, %d threads, seed %llu\n", o.runs,
              o.time_runs, o.threads, static_cast<unsigned long long>(o.seed));
  accuracy(o);
  std::printf(
      "\n== 3. time until the running mean stays within +-1e-3 incr to the end (900 s runs, readout noise "
      "0.002 incr) ==\n");
  std::printf("  targets: <= 0.7 period without priors, <= 0.5 period with priors (sigma 1e-6 rad/s, 1e-6 1/s)\n");
  std::printf(
      "  (the Cramer-Rao limit is the earliest time at which even an efficient estimator is within 1e-3 "
      "with 95 %% probability at that instant)\n");
  time_to(o, PriorCentre::none, 0.0, o.time_runs);
  crb_limit(false, 0.0);
  time_to(o, PriorCentre::scattered, 1e-6, o.time_runs);
  time_to(o, PriorCentre::truth, 1e-6, o.time_runs / 2);
  crb_limit(true, 1e-6);
  time_to(o, PriorCentre::scattered, 1e-7, o.time_runs / 2);
  crb_limit(true, 1e-7);
  std::printf("\n== 4. the checks on clean tape-zero runs (Table 2 tape-zero set with its drift, 25 Hz) ==\n");
  tape_zero_checks(o, 0.002, o.runs / 2);
  tape_zero_checks(o, 0.02, o.runs / 2);
  std::printf(
      "\n== 5. correlated readout errors on the gyro set (900 s, white noise 2e-4 incr; the readout's sigma given "
      "is the whole error RMS) ==\n");
  correlated_error(o, ReadoutError::grid, o.time_runs / 2);
  correlated_error(o, ReadoutError::ar1, o.time_runs / 2);
  return 0;
}
