// Monte Carlo of the tracking readings fit (core/fit/readings_fit.hpp): w1K
// and the tracking mean N from a few irregular total-station readings, against the
// simulated truth. For each set-up of readings (how many, over how much of a swing) it
// prints how often the fit determines the swing, and for w1K and N the bias in sigma
// (with its standard error), SD(z) (z = error / reported sigma) and the mean reported
// sigma. Targets: |bias| <= 0.1 sigma, SD(z) in 0.9-1.1, over >= 100 runs.
//
//   bench_readings_fit [--runs 1000] [--seed 1]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/fit/readings_fit.hpp"
#include "core/fit/synthetic_readings.hpp"

namespace {

using namespace gyrod::core::fit;

struct Options {
  int runs = 1000;
  std::uint64_t seed = 1;
};

Options parse(int argc, char** argv) {
  // scripts/run-bench hands its arguments to every benchmark: unknown ones are ignored.
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--runs" && i + 1 < argc) {
      o.runs = std::max(10, std::atoi(argv[++i]));
    } else if (k == "--seed" && i + 1 < argc) {
      o.seed = std::strtoull(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr, "bench_readings_fit: ignoring %s (options: --runs N --seed N)\n", k.c_str());
    }
  }
  return o;
}

struct Case {
  const char* name;
  int count;
  double span_periods;
  double noise_gon;
  double lag_sigma_s;
  double blunder_gon;             ///< one reading mistyped by this much (0: none)
  double assumed_timing_s = 0.3;  ///< the fit's timing scatter
};

struct Moments {
  double sum = 0.0;
  double sum2 = 0.0;
  double sigma_sum = 0.0;
  int n = 0;
  void add(double z, double sigma) {
    sum += z;
    sum2 += z * z;
    sigma_sum += sigma;
    ++n;
  }
  [[nodiscard]] double mean() const { return n > 0 ? sum / n : NAN; }
  [[nodiscard]] double sd() const { return n > 1 ? std::sqrt((sum2 - sum * sum / n) / (n - 1)) : NAN; }
  [[nodiscard]] double mean_sigma() const { return n > 0 ? sigma_sum / n : NAN; }
};

double wrap_difference(double d) {
  d -= 400.0 * std::floor(d / 400.0);
  return d > 200.0 ? d - 400.0 : d;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const double period_s = 2.0 * std::numbers::pi / 0.01330603;
  const std::vector<Case> cases = {
      {"8 readings, 1 swing", 8, 1.0, 0.001, 0.3, 0.0},
      {"12 readings, 0.6 swing", 12, 0.6, 0.001, 0.3, 0.0},
      {"12 readings, 0.75 swing", 12, 0.75, 0.001, 0.3, 0.0},
      {"12 readings, 1 swing", 12, 1.0, 0.001, 0.3, 0.0},
      {"16 readings, 1 swing", 16, 1.0, 0.001, 0.3, 0.0},
      {"24 readings, 1 swing", 24, 1.0, 0.001, 0.3, 0.0},
      {"40 readings, 1.5 swings", 40, 1.5, 0.001, 0.3, 0.0},
      {"16, no timing scatter", 16, 1.0, 0.001, 0.0, 0.0},
      {"16, none, and the fit told", 16, 1.0, 0.001, 0.0, 0.0, 0.0},
      {"16, timing scatter 1 s", 16, 1.0, 0.001, 1.0, 0.0},
      {"16, 1 mistyped by 0.09 gon", 16, 1.0, 0.001, 0.3, 0.09},
      {"16, 1 mistyped by 0.02 gon", 16, 1.0, 0.001, 0.3, 0.02},
  };
  std::printf("Tracking readings fit: %d runs per case, seed %llu; truth w1K = 0.01330603 rad/s (period %.1f s),\n",
              o.runs, static_cast<unsigned long long>(o.seed), period_s);
  std::printf("swing amplitude 1-3 gon, reading error 1 mgon, Enter 1.5 s after the reading with a scatter of 0.3 s\n");
  std::printf(
      "unless said, readings at irregular moments (+-40%% of the step). z = (estimate - truth) / reported sigma.\n\n");
  std::printf("%-28s %6s %5s | %-28s | %-28s\n", "", "", "", "w1K", "N (tracking mean)");
  std::printf("%-28s %6s %5s | %8s %8s %10s | %8s %8s %10s\n", "case", "det.", "rej.", "bias/sd", "SD(z)", "sigma",
              "bias/sd", "SD(z)", "sigma gon");
  bool all_ok = true;
  std::string missed;
  for (const Case& c : cases) {
    Moments w;
    Moments n;
    int determined = 0;
    int rejected = 0;
    std::mt19937_64 random(
        o.seed * 7919u + static_cast<std::uint64_t>(c.count) * 31u + static_cast<std::uint64_t>(c.span_periods * 100) +
        static_cast<std::uint64_t>(c.blunder_gon * 1000) + static_cast<std::uint64_t>(c.lag_sigma_s * 10));
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (int run = 0; run < o.runs; ++run) {
      ReadingsSpec spec;
      spec.mean_gon = 300.0 + 10.0 * uniform(random);
      spec.amplitude_gon = 1.0 + 2.0 * uniform(random);
      spec.phase_rad = 2.0 * std::numbers::pi * uniform(random);
      spec.count = c.count;
      spec.span_s = c.span_periods * period_s;
      spec.noise_gon = c.noise_gon;
      spec.lag_sigma_s = c.lag_sigma_s;
      spec.seed = random();
      auto readings = make_readings(spec);
      if (c.blunder_gon > 0.0) readings[readings.size() / 3].hz_gon += c.blunder_gon;
      ReadingsFitConfig config;
      config.timing_sigma_s = c.assumed_timing_s;
      const ReadingsFit fit = fit_readings(readings, config);
      if (!fit.determined) continue;
      ++determined;
      rejected += fit.rejected > 0 ? 1 : 0;
      w.add((fit.w1k_rad_s->value - spec.omega_rad_s) / fit.w1k_rad_s->sigma, fit.w1k_rad_s->sigma);
      n.add(wrap_difference(fit.mean_gon->value - spec.mean_gon) / fit.mean_gon->sigma, fit.mean_gon->sigma);
    }
    std::printf("%-28s %5.1f%% %4.0f%% | %+8.3f %8.3f %10.2e | %+8.3f %8.3f %10.2e\n", c.name,
                100.0 * determined / o.runs, 100.0 * rejected / o.runs, w.mean(), w.sd(), w.mean_sigma(), n.mean(),
                n.sd(), n.mean_sigma());
    const bool counted = c.count >= 12 && c.span_periods >= 1.0 && c.blunder_gon != 0.02 &&
                         (c.lag_sigma_s == 0.0) == (c.assumed_timing_s == 0.0);
    if (counted) {
      const bool ok = determined == o.runs && std::abs(w.mean()) <= 0.1 && std::abs(n.mean()) <= 0.1 && w.sd() >= 0.9 &&
                      w.sd() <= 1.1 && n.sd() >= 0.9 && n.sd() <= 1.1;
      if (!ok) missed += (missed.empty() ? "" : ", ") + std::string(c.name);
      all_ok = all_ok && ok;
    }
  }
  std::printf(
      "\nStandard error of a bias at %d runs: %.3f sigma. Targets (cases with >= 12 readings over >= 1 swing;\n",
      o.runs, 1.0 / std::sqrt(o.runs));
  std::printf("not counted: a 0.02 gon blunder, hidden in the timing scatter, and readings without timing scatter\n");
  std::printf("fitted as if typed by hand (a link's readings: set timing_sigma_s 0)): all determined,\n");
  std::printf(
      "|bias| <= 0.1 sigma, SD(z) in 0.9-1.1: %s%s.\nrej.: runs in which a reading was rejected as a blunder.\n",
      all_ok ? "met" : "MISSED by ", missed.c_str());
  return 0;
}
