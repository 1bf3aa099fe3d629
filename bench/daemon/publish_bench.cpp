// bench_daemon_publish: what publishing a frame costs (against the daemon's targets).
//   1. Google Benchmark micro figures: FRAME serialisation, the processing thread's
//      handoff push, the --stdout stream, with heap allocations per frame.
//   2. A harness with real Unix-socket clients: per-frame fan-out cost of the socket
//      thread (its CPU time per frame) for N clients, publish-to-client latency
//      (p50/p99/max) at 25 fps and at 1000 fps, and heap allocations per frame in the
//      whole publish path (processing thread + socket thread) in steady state.
// The full capture-to-socket latency needs the integrated pipeline; this measures
// the daemon's part: from the processing thread's publish() to a client's recv().
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include "capture/unique_fd.hpp"
#include "daemon/handoff.hpp"
#include "daemon/log.hpp"
#include "daemon/publisher.hpp"
#include "daemon/record_serializer.hpp"
#include "daemon/socket_server.hpp"
#include "tests/support/counting_allocator.hpp"

namespace {

using namespace gyrod::daemon;
using Clock = std::chrono::steady_clock;

FrameRecord typical_frame(std::int64_t seq) {
  FrameRecord f;
  f.seq = seq;
  f.t_s = 0.04 * static_cast<double>(seq);
  f.position_incr = 6.2173 * std::cos(0.01387086 * *f.t_s + 5.6145) + 0.08114;
  f.position_px = 320.0 + 15.625 * *f.position_incr;
  f.measurement = MeasurementId("20250301-101502-gyro");
  f.frames_lost = 0;
  f.fit.mean_incr = 0.081143;
  f.fit.mean_sigma_incr = 0.000141;
  f.fit.omega_rad_s = 0.01387086;
  f.fit.omega_sigma_rad_s = 8.1e-8;
  f.fit.amplitude_incr = 6.2173;
  f.fit.damping_per_s = -4.46e-6;
  f.fit.time_to_target_s = 12.4;
  f.fit.state = FitState::estimating;
  return f;
}

void BM_SerializeFrame(benchmark::State& state) {
  JsonWriter w;
  std::int64_t seq = 0;
  const std::uint64_t before = gyrod::testing::allocation_count();
  for (auto _ : state) {
    w.clear();
    write_frame(w, typical_frame(seq++));
    benchmark::DoNotOptimize(w.view().data());
  }
  state.counters["allocs/frame"] =
      static_cast<double>(gyrod::testing::allocation_count() - before) / static_cast<double>(state.iterations());
  state.counters["bytes/frame"] = static_cast<double>(w.size());
}
BENCHMARK(BM_SerializeFrame);

// The processing thread's side of the socket path: one try_push (+ eventfd write).
void BM_HandoffPush(benchmark::State& state) {
  Handoff<PublishEvent> events(4096);
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    PublishEvent e;
    while (!done.load()) {
      while (events.try_pop(e)) {
      }
      std::this_thread::sleep_for(std::chrono::microseconds(50));
    }
  });
  SocketPublisher publisher(events);
  std::int64_t seq = 0;
  const FrameRecord frame = typical_frame(0);
  const std::uint64_t before = gyrod::testing::allocation_count();
  for (auto _ : state) {
    FrameRecord f = frame;
    f.seq = seq++;
    publisher.frame(f);
  }
  state.counters["allocs/frame"] =
      static_cast<double>(gyrod::testing::allocation_count() - before) / static_cast<double>(state.iterations());
  state.counters["refused"] = static_cast<double>(events.refused());
  done = true;
  consumer.join();
}
BENCHMARK(BM_HandoffPush);

// --stdout: serialise and write (buffered) to /dev/null.
void BM_StreamPublisher(benchmark::State& state) {
  gyrod::capture::UniqueFd null(::open("/dev/null", O_WRONLY | O_CLOEXEC));
  StreamPublisher publisher(null.get());
  std::int64_t seq = 0;
  const std::uint64_t before = gyrod::testing::allocation_count();
  for (auto _ : state) publisher.frame(typical_frame(seq++));
  state.counters["allocs/frame"] =
      static_cast<double>(gyrod::testing::allocation_count() - before) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_StreamPublisher);

// ---- the fan-out harness -------------------------------------------------------

double thread_cpu_s(std::thread& t) {
  clockid_t clock{};
  pthread_getcpuclockid(t.native_handle(), &clock);
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct FanOutResult {
  int clients = 0;
  double fps = 0;
  std::int64_t frames = 0;
  double socket_cpu_us_per_frame = 0;
  double p50_us = 0;
  double p99_us = 0;
  double max_us = 0;
  double allocs_per_frame = 0;
  std::uint64_t dropped = 0;
};

FanOutResult fan_out(int clients, double fps, std::int64_t frames) {
  char dir_template[] = "/tmp/gyrod-bench.XXXXXX";
  const std::string dir = ::mkdtemp(dir_template);
  gyrod::config::SocketConfig socket;
  socket.path = dir + "/gyrod.sock";
  Handoff<PublishEvent> events(4096);
  Handoff<Command> commands(64);
  DaemonStats stats;
  SocketServer server(SocketServerSettings{socket, SiteInfo{}, "bench"}, events, commands, stats, {});
  std::thread server_thread([&] { server.run(std::chrono::milliseconds(200)); });

  // Clients: raw sockets read by one thread without allocating; the receive time of
  // each frame is taken for client 0 (all get the same bytes from the same loop).
  std::vector<gyrod::capture::UniqueFd> fds;
  for (int i = 0; i < clients; ++i) {
    gyrod::capture::UniqueFd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, socket.path.c_str(), sizeof address.sun_path - 1);
    while (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const char watch[] = "{\"class\":\"WATCH\"}\n";
    (void)::send(fd.get(), watch, sizeof watch - 1, MSG_NOSIGNAL);
    fds.push_back(std::move(fd));
  }
  // Every client's WATCH answered before the measured window (parsing a request allocates).
  for (const auto& fd : fds) {
    char reply[4096];
    std::size_t got = 0;
    while (got < sizeof reply) {
      const ssize_t n = ::recv(fd.get(), reply + got, sizeof reply - got, 0);
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
      if (std::string_view(reply, got).find("\"class\":\"WATCH\"") != std::string_view::npos) break;
    }
  }

  std::vector<Clock::time_point> published(static_cast<std::size_t>(frames));
  std::vector<Clock::time_point> received(static_cast<std::size_t>(frames));
  std::atomic<bool> done{false};
  // The reader's memory is allocated here, before the measured window.
  std::vector<pollfd> polls;
  for (const auto& fd : fds) polls.push_back({fd.get(), POLLIN, 0});
  std::vector<char> line0;
  line0.reserve(4096);
  std::thread reader([&] {
    static char buffer[1 << 16];
    while (!done.load()) {
      if (::poll(polls.data(), polls.size(), 50) <= 0) continue;
      for (std::size_t i = 0; i < polls.size(); ++i) {
        if ((polls[i].revents & POLLIN) == 0) continue;
        const ssize_t n = ::recv(polls[i].fd, buffer, sizeof buffer, MSG_DONTWAIT);
        if (n <= 0 || i != 0) continue;
        const auto now = Clock::now();
        for (ssize_t k = 0; k < n; ++k) {
          if (buffer[k] != '\n') {
            if (line0.size() < line0.capacity()) line0.push_back(buffer[k]);
            continue;
          }
          const std::string_view line(line0.data(), line0.size());
          const auto at = line.find("\"seq\":");
          if (line.find("FRAME") != std::string_view::npos && at != std::string_view::npos) {
            const long long seq = std::strtoll(line.data() + at + 6, nullptr, 10);
            if (seq >= 0 && seq < frames) received[static_cast<std::size_t>(seq)] = now;
          }
          line0.clear();
        }
      }
    }
  });

  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the reader thread is up
  const double cpu_before = thread_cpu_s(server_thread);
  const std::uint64_t allocs_before = gyrod::testing::allocation_count();
  const auto t0 = Clock::now();
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
  for (std::int64_t i = 0; i < frames; ++i) {
    std::this_thread::sleep_until(t0 + i * period);
    published[static_cast<std::size_t>(i)] = Clock::now();
    (void)events.try_push(FrameEvent{typical_frame(i)});
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::uint64_t allocs_after = gyrod::testing::allocation_count();
  const double cpu_after = thread_cpu_s(server_thread);
  done = true;
  reader.join();
  server.request_stop();
  server_thread.join();
  fds.clear();
  ::rmdir(dir.c_str());

  std::vector<double> latency_us;
  for (std::size_t i = 0; i < published.size(); ++i) {
    if (received[i] != Clock::time_point{}) {
      latency_us.push_back(std::chrono::duration<double, std::micro>(received[i] - published[i]).count());
    }
  }
  std::sort(latency_us.begin(), latency_us.end());
  const auto pct = [&](double p) {
    if (latency_us.empty()) return 0.0;
    return latency_us[std::min(latency_us.size() - 1,
                               static_cast<std::size_t>(p * static_cast<double>(latency_us.size())))];
  };
  FanOutResult r;
  r.clients = clients;
  r.fps = fps;
  r.frames = static_cast<std::int64_t>(latency_us.size());
  r.socket_cpu_us_per_frame = 1e6 * (cpu_after - cpu_before) / static_cast<double>(frames);
  r.p50_us = pct(0.50);
  r.p99_us = pct(0.99);
  r.max_us = latency_us.empty() ? 0.0 : latency_us.back();
  r.allocs_per_frame = static_cast<double>(allocs_after - allocs_before) / static_cast<double>(frames);
  r.dropped = events.refused();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  gyrod::daemon::log::set_threshold(gyrod::daemon::log::Level::warning);  // no line per client
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();

  std::printf(
      "\nSocket fan-out (real Unix-socket clients; latency = processing thread's publish to client 0's recv)\n");
  std::printf("%8s %8s %8s %16s %10s %10s %10s %13s %8s\n", "clients", "fps", "frames", "socket us/frame", "p50 us",
              "p99 us", "max us", "allocs/frame", "dropped");
  struct Case {
    int clients;
    double fps;
    std::int64_t frames;
  };
  const Case cases[] = {{1, 25, 250},    {10, 25, 250},    {50, 25, 250},
                        {1, 1000, 5000}, {10, 1000, 5000}, {50, 1000, 5000}};
  for (const auto& c : cases) {
    const FanOutResult r = fan_out(c.clients, c.fps, c.frames);
    std::printf("%8d %8.0f %8lld %16.2f %10.1f %10.1f %10.1f %13.3f %8llu\n", r.clients, r.fps,
                static_cast<long long>(r.frames), r.socket_cpu_us_per_frame, r.p50_us, r.p99_us, r.max_us,
                r.allocs_per_frame, static_cast<unsigned long long>(r.dropped));
  }
  std::printf(
      "target (issue 7): capture-to-socket p99 <= 5 ms at 25 fps (the daemon's share is above); no "
      "allocation per frame after warm-up\n");
  return 0;
}
