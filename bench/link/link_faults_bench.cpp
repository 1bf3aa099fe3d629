// The link's targets, printed: N requests (10,000 by default) to the simulated
// total station on a real pty with injected faults (timeouts, garbage, busy, errors,
// late replies, warnings, an unplug every 2,500 requests): no call hangs (each ends
// within its bound), every failed call names its fault, the client is back within 2 s
// of each unplug; the reading latency p50/p99. Then alpha_s from the link: R runs (200)
// of `setting_readings` readings at a random setting, averaged (link/setting_average),
// and how often the truth is within the stated sigma.
//
//   bench_link_faults [--requests N] [--runs R] [--seed S] [--latency-ms MIN MAX]
//
// The latency defaults to 2-6 ms so that 10,000 requests take about a minute; give
// --latency-ms 50 150 for the instrument's own (and the p50/p99 it gives).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <stdlib.h>

#include "link/alidade.hpp"
#include "link/geocom_client.hpp"
#include "link/kernel_serial_io.hpp"
#include "link/setting_average.hpp"
#include "link/simulated_station.hpp"
#include "link/total_station.hpp"

namespace {

using namespace gyrod::link;
using namespace std::chrono_literals;

struct Options {
  long requests = 10000;
  int runs = 200;
  std::uint64_t seed = 20261218;  // not tuned on
  double latency_min_ms = 2.0;
  double latency_max_ms = 6.0;
  int setting_readings = 5;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--requests" && i + 1 < argc) {
      o.requests = std::atol(argv[++i]);
    } else if (a == "--runs" && i + 1 < argc) {
      o.runs = std::atoi(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      o.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--latency-ms" && i + 2 < argc) {
      o.latency_min_ms = std::atof(argv[++i]);
      o.latency_max_ms = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: bench_link_faults [--requests N] [--runs R] [--seed S] [--latency-ms MIN MAX]\n");
      std::exit(2);
    }
  }
  return o;
}

class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "gyrod-link-bench.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::exit(1);
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), p * static_cast<double>(v.size())))];
}

StationSimSettings station_settings(const std::string& dir, const Options& o, std::uint64_t seed) {
  StationSimSettings s;
  s.directory = dir;
  s.latency_min_s = o.latency_min_ms / 1000.0;
  s.latency_max_s = o.latency_max_ms / 1000.0;
  s.late_delay_s = 0.3;
  s.seed = seed;
  return s;
}

LinkSettings link_settings(const std::string& device, const Options& o) {
  LinkSettings l;
  l.device = device;
  l.reply_timeout = std::chrono::milliseconds(std::max(50L, std::lround(o.latency_max_ms * 3.0)));
  l.retries = 2;
  l.busy_wait = 10ms;
  return l;
}

int faults_bench(const Options& o) {
  TempDir dir;
  FixedAlidade alidade(123.4567);
  StationSimSettings s = station_settings(dir.path(), o, o.seed);
  s.faults = parse_station_faults("timeout=0.02,garbage=0.02,busy=0.02,error=0.01,late=0.01,warning=0.01");
  for (long n = 2500; n < o.requests; n += 2500) s.faults.unplugs.push_back({static_cast<std::uint64_t>(n), 0.5});
  SimulatedStation station(s, alidade);
  KernelSerialIo kernel;
  const LinkSettings l = link_settings(station.path(), o);
  GeocomClient client(kernel, l);
  TotalStation tps(client);
  // A call that reconnects first spends one more timeout on COM_NullProc; 0.5 s for the
  // scheduler of a loaded 2-core machine.
  const double bound_s = (l.retries + 2) * std::chrono::duration<double>(l.reply_timeout + l.busy_wait).count() + 0.5;

  std::map<std::string, long> outcomes;
  long unnamed = 0;
  long hangs = 0;
  double longest_s = 0.0;
  std::vector<double> latency_s;
  std::vector<double> reconnect_s;
  bool lost = false;  // since a call found the port gone, until one reads again
  std::chrono::steady_clock::time_point lost_at{};
  const auto start = std::chrono::steady_clock::now();
  long calls = 0;
  while (static_cast<long>(station.stats().requests) < o.requests) {
    const auto t0 = std::chrono::steady_clock::now();
    const AngleResult r = tps.read_angles();
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++calls;
    longest_s = std::max(longest_s, took_s);
    if (took_s > bound_s) ++hangs;
    outcomes[to_string(r.call.status)]++;
    if (!r.call.ok() && r.call.fault.empty()) ++unnamed;
    if (r.reading) {
      latency_s.push_back(r.reading->latency_s);
      if (lost) {
        reconnect_s.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - lost_at).count());
        lost = false;
      }
    } else if ((r.call.status == CallStatus::port_lost || r.call.status == CallStatus::not_connected) && !lost) {
      lost = true;
      lost_at = t0;
    }
    if (r.call.status == CallStatus::not_connected) std::this_thread::sleep_for(5ms);  // as gyrod's thread waits
  }
  const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const StationSimStats st = station.stats();
  const LinkCounters& c = client.counters();
  std::printf("link: %ld calls, %llu requests in %.1f s (station latency %.0f-%.0f ms, seed %llu)\n", calls,
              static_cast<unsigned long long>(st.requests), total_s, o.latency_min_ms, o.latency_max_ms,
              static_cast<unsigned long long>(o.seed));
  std::printf(
      "  injected: %llu timeouts, %llu garbage, %llu busy, %llu errors, %llu late, %llu warnings, %llu unplugs\n",
      static_cast<unsigned long long>(st.timeouts), static_cast<unsigned long long>(st.garbage),
      static_cast<unsigned long long>(st.busy), static_cast<unsigned long long>(st.errors),
      static_cast<unsigned long long>(st.late), static_cast<unsigned long long>(st.warnings),
      static_cast<unsigned long long>(st.unplugs));
  std::printf(
      "  client:   %llu timeouts, %llu garbage, %llu stale, %llu busy, %llu warnings, %llu errors, %llu losses, "
      "%llu connects\n",
      static_cast<unsigned long long>(c.timeouts), static_cast<unsigned long long>(c.garbage),
      static_cast<unsigned long long>(c.stale), static_cast<unsigned long long>(c.busy),
      static_cast<unsigned long long>(c.warnings), static_cast<unsigned long long>(c.instrument_errors),
      static_cast<unsigned long long>(c.port_losses), static_cast<unsigned long long>(c.connects));
  std::printf("  calls by outcome:");
  for (const auto& [name, count] : outcomes) std::printf(" %s %ld", name.c_str(), count);
  std::printf("\n");
  std::printf("  failed calls without a named fault: %ld (target 0)\n", unnamed);
  std::printf("  longest call %.3f s, bound %.3f s, calls over the bound (hangs): %ld (target 0)\n", longest_s, bound_s,
              hangs);
  std::printf("  reconnect after unplug: %zu, max %.2f s (target <= 2 s; the port is away 0.5 s)\n", reconnect_s.size(),
              reconnect_s.empty() ? 0.0 : *std::max_element(reconnect_s.begin(), reconnect_s.end()));
  std::printf("  reading latency: p50 %.1f ms, p99 %.1f ms (%zu readings)\n", percentile(latency_s, 0.5) * 1000.0,
              percentile(latency_s, 0.99) * 1000.0, latency_s.size());
  const bool ok = unnamed == 0 && hangs == 0 &&
                  (reconnect_s.empty() || *std::max_element(reconnect_s.begin(), reconnect_s.end()) <= 2.0);
  return ok ? 0 : 1;
}

int readings_bench(const Options& o) {
  std::mt19937_64 random(o.seed ^ 0x5eedULL);
  std::uniform_real_distribution<double> setting(0.0, 400.0);
  int within_1 = 0;
  int within_2 = 0;
  int failed = 0;
  double worst_ratio = 0.0;
  for (int run = 0; run < o.runs; ++run) {
    TempDir dir;
    const double truth = setting(random);
    FixedAlidade alidade(truth);
    SimulatedStation station(station_settings(dir.path(), o, o.seed + static_cast<std::uint64_t>(run)), alidade);
    KernelSerialIo kernel;
    LinkSettings l = link_settings(station.path(), o);
    l.reply_timeout = 1000ms;  // gyrod's default: no faults are injected here
    GeocomClient client(kernel, l);
    TotalStation tps(client);
    const InstrumentInfo info = tps.identify();
    const double spec = info.accuracy_arcsec.value_or(1.0) * kGonPerArcsec;
    std::vector<double> hz;
    // As gyrod's thread reads a setting: up to twice as many attempts as readings.
    for (int i = 0; i < 2 * o.setting_readings && static_cast<int>(hz.size()) < o.setting_readings; ++i) {
      if (const AngleResult r = tps.read_angles(); r.reading) hz.push_back(r.reading->hz_gon);
    }
    const auto a = average_setting(hz, spec);
    if (!a || a->count < o.setting_readings) {
      ++failed;
      continue;
    }
    double error = a->mean_gon - truth;
    error -= 400.0 * std::round(error / 400.0);
    const double ratio = std::abs(error) / a->sigma_gon;
    worst_ratio = std::max(worst_ratio, ratio);
    within_1 += ratio <= 1.0 ? 1 : 0;
    within_2 += ratio <= 2.0 ? 1 : 0;
  }
  const double share = 100.0 * within_1 / std::max(1, o.runs);
  std::printf("alpha_s from the link: %d runs of %d readings (noise 0.15 mgon, TS30 spec 0.5\" = 0.154 mgon)\n", o.runs,
              o.setting_readings);
  std::printf(
      "  within 1 sigma: %.1f %% (target >= 95 %%), within 2 sigma: %.1f %%, worst |error|/sigma %.2f, %d runs "
      "without all readings\n",
      share, 100.0 * within_2 / std::max(1, o.runs), worst_ratio, failed);
  std::printf("  (the simulated circle has no systematic error, so the spec's part of sigma makes it conservative)\n");
  return share >= 95.0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const int faults = faults_bench(o);
  const int readings = readings_bench(o);
  return faults != 0 || readings != 0 ? 1 : 0;
}
