#pragma once
// TEST FAKE. A stand-in for the measurement pipeline, used only by the daemon's tests
// and benchmarks, never by the shipped gyrod: it makes up pointer positions from the
// paper's tape-zero model plus noise, and its "fit" is a running average with its
// standard error (not the oscillation fit of core/fit). What it exercises is the daemon
// around the pipeline: threads, lifecycle, publishing, journal, LEDs, watchdog.
// Options ("key=value,key=value", e.g. from $GYROD_FAKE):
//   fps=200         pacing in frames per wall-clock second (0: as fast as possible)
//   frames=-1       end of stream after this many frames (-1: never)
//   unplug_at=-1    the camera goes away this many s after start ...
//   unplug_for=0    ... for this long (source_state "waiting", no frames)
//   stall_at=-1     next() hangs forever at this frame (a wedged processing thread)
//   lose_every=0    every Nth frame is lost (a sequence gap)
//   no_pointer_every=0  every Nth frame has no pointer (a reason instead)
//   noise=0.02      incr

#include <atomic>
#include <chrono>
#include <random>
#include <string>
#include <thread>

#include "core/oscillation_model.hpp"
#include "daemon/pipeline.hpp"

namespace gyrod::daemon::testing {

struct FakePipelineOptions {
  double fps = 200.0;
  std::int64_t frames = -1;
  double unplug_at_s = -1.0;
  double unplug_for_s = 0.0;
  std::int64_t stall_at = -1;
  std::int64_t lose_every = 0;
  std::int64_t no_pointer_every = 0;
  double noise_incr = 0.02;

  /// Parses "key=value,..."; throws InputError for an unknown key.
  static FakePipelineOptions parse(const std::string& text);
};

class TestFakePipeline final : public Pipeline {
 public:
  TestFakePipeline(const config::Config& config, FakePipelineOptions options);
  ~TestFakePipeline() override;

  void start(Heartbeat& heartbeat) override;
  StepResult next(std::chrono::milliseconds timeout, PipelineFrame& out) override;
  void begin_measurement(const MeasurementSetup& setup) override;
  FitFields end_measurement() override;
  [[nodiscard]] SourceState source_state() const override { return state_.load(); }
  [[nodiscard]] std::string describe_source() const override;
  void stop() override;

 private:
  [[nodiscard]] bool unplugged(std::chrono::steady_clock::time_point now) const;

  config::Config config_;
  FakePipelineOptions options_;
  core::OscillationModel model_ = core::OscillationModel::paper_tape_zero();
  std::mt19937_64 rng_{7};
  std::normal_distribution<double> noise_{0.0, 1.0};
  std::atomic<SourceState> state_{SourceState::starting};
  Heartbeat* heartbeat_ = nullptr;
  std::chrono::steady_clock::time_point started_;     ///< pacing origin (moves on by the time unplugged)
  std::chrono::steady_clock::time_point plugged_in_;  ///< origin of the unplug window
  std::int64_t produced_ = 0;                         ///< frames delivered
  std::int64_t seq_ = 0;                              ///< next sequence number (lost frames skip one)
  std::int64_t lost_ = 0;

  // The "capture thread": only bumps the heartbeat, as a real one does per loop.
  std::thread ticker_;
  std::atomic<bool> stopping_{false};

  // The fake fit of the running measurement.
  bool measuring_ = false;
  double target_sigma_ = 0.001;
  double first_t_s_ = -1.0;
  std::int64_t n_ = 0;
  double sum_ = 0.0;
  double sum_sq_ = 0.0;
  FitFields fit_;
};

}  // namespace gyrod::daemon::testing
