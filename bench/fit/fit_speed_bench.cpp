// Speed and memory of the incremental fitter: per-frame update time around
// 180,000 samples (2 h at 25 fps), memory per sample, heap allocations per frame after
// warm-up, and the cost of the end-of-measurement summary. Run pinned to one core:
//   taskset -c 1 build/release/bench/fit/bench_fit_speed [--hours 2] [--kind gyro]
// Targets: median <= 20 us, p99 <= 0.5 ms at 180,000 samples; <= 32 bytes per sample.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <time.h>

#include "core/fit/incremental_fitter.hpp"
#include "core/fit/synthetic_series.hpp"
#include "tests/support/counting_allocator.hpp"

namespace {

using namespace gyrod::core::fit;
using Clock = std::chrono::steady_clock;

// CPU time of this thread: what a frame costs, without the preemptions a shared machine
// adds to wall-clock times.
double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

void run(MeasurementKind kind, double hours) {
  SeriesSpec spec;
  spec.signal = kind == MeasurementKind::tape_zero  ? gyrod::core::OscillationModel::paper_tape_zero()
                : kind == MeasurementKind::tracking ? tracking_signal_example()
                                                    : gyrod::core::OscillationModel::paper_gyro();
  spec.duration_s = hours * 3600.0;
  spec.noise_incr = 0.02;
  spec.drop_probability = 0.0;  // exactly 25 fps: 180,000 samples in 2 h
  const Series s = make_series(spec);
  const FitConfig cfg = FitConfig::defaults_for(kind);
  IncrementalFitter f(cfg);
  std::vector<double> us(s.t_s.size());
  std::vector<double> cpu(s.t_s.size());
  std::vector<long> allocs(s.t_s.size());
  for (std::size_t i = 0; i < s.t_s.size(); ++i) {
    const std::uint64_t a0 = gyrod::testing::allocation_count();
    const double c0 = thread_cpu_us();
    const auto t0 = Clock::now();
    f.add_sample(s.t_s[i], s.u_incr[i]);
    us[i] = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    cpu[i] = thread_cpu_us() - c0;
    allocs[i] = static_cast<long>(gyrod::testing::allocation_count() - a0);
  }
  const std::size_t n = us.size();
  const std::size_t tail = std::min<std::size_t>(n, 10000);
  const std::vector<double> last(us.end() - static_cast<std::ptrdiff_t>(tail), us.end());
  const std::vector<double> last_cpu(cpu.end() - static_cast<std::ptrdiff_t>(tail), cpu.end());
  std::printf("\n== %s, %.1f h at 25 Hz (%zu samples), readout noise 0.02 incr; state at the end: %s ==\n",
              std::string(to_string(kind)).c_str(), hours, n, f.estimate().criterion_text().data());
  auto line = [](const char* what, const std::vector<double>& v) {
    std::printf("  %-48s median %6.2f us  p99 %7.2f us  p99.9 %7.2f us  max %7.1f us\n", what, percentile(v, 0.5),
                percentile(v, 0.99), percentile(v, 0.999), *std::max_element(v.begin(), v.end()));
  };
  std::printf("  per-frame update (thread CPU time, and wall clock incl. preemption by other processes):\n");
  line("last 10,000 frames, CPU time", last_cpu);
  line("last 10,000 frames, wall clock", last);
  line("all frames, CPU time", cpu);
  line("all frames, wall clock", us);
  long after_warmup = 0;
  long frames_allocating = 0;
  const std::size_t warmup = std::min<std::size_t>(n, 2500);  // 100 s
  for (std::size_t i = warmup; i < n; ++i) {
    after_warmup += allocs[i];
    frames_allocating += allocs[i] > 0 ? 1 : 0;
  }
  std::printf("  heap allocations after warm-up (frames %zu..%zu): %ld in %ld frames\n", warmup, n, after_warmup,
              frames_allocating);
  const double bytes = static_cast<double>(f.heap_bytes()) + static_cast<double>(sizeof(IncrementalFitter));
  std::printf("  memory: %.1f MiB = %.2f bytes per sample (heap %lld B + object %zu B; target <= 32)\n",
              bytes / 1048576.0, bytes / static_cast<double>(n), static_cast<long long>(f.heap_bytes()),
              sizeof(IncrementalFitter));
  const auto t0 = Clock::now();
  const FitEstimate summary = f.final_summary();
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  std::printf("  final summary: %.1f ms (%s)\n", ms, summary.criterion_text().data());
}

}  // namespace

int main(int argc, char** argv) {
  double hours = 2.0;
  std::string kind;  // all three kinds unless one is asked for
  // scripts/run-bench hands its arguments to every benchmark: unknown ones are ignored.
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--hours" && i + 1 < argc) {
      hours = std::clamp(std::strtod(argv[++i], nullptr), 0.01, 48.0);
    } else if (k == "--kind" && i + 1 < argc) {
      kind = argv[++i];
    } else {
      std::fprintf(stderr, "bench_fit_speed: ignoring %s (options: --hours H --kind gyro|tape-zero|tracking)\n",
                   k.c_str());
    }
  }
  std::printf("bench_fit_speed: one thread; pin it with taskset -c 1 for per-core figures\n");
  if (kind.empty()) {
    for (const auto k : {MeasurementKind::gyro, MeasurementKind::tape_zero, MeasurementKind::tracking}) run(k, hours);
  } else {
    run(parse_measurement_kind(kind), hours);
  }
  return 0;
}
