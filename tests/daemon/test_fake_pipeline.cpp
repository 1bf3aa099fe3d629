#include "tests/daemon/test_fake_pipeline.hpp"

#include <cmath>
#include <sstream>

#include "config/source_uri.hpp"
#include "core/error.hpp"

namespace gyrod::daemon::testing {

FakePipelineOptions FakePipelineOptions::parse(const std::string& text) {
  FakePipelineOptions o;
  std::istringstream items(text);
  for (std::string item; std::getline(items, item, ',');) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw InputError("fake pipeline option '" + item + "' must be key=value");
    const std::string key = item.substr(0, eq);
    const double value = std::stod(item.substr(eq + 1));
    if (key == "fps")
      o.fps = value;
    else if (key == "frames")
      o.frames = static_cast<std::int64_t>(value);
    else if (key == "unplug_at")
      o.unplug_at_s = value;
    else if (key == "unplug_for")
      o.unplug_for_s = value;
    else if (key == "stall_at")
      o.stall_at = static_cast<std::int64_t>(value);
    else if (key == "lose_every")
      o.lose_every = static_cast<std::int64_t>(value);
    else if (key == "no_pointer_every")
      o.no_pointer_every = static_cast<std::int64_t>(value);
    else if (key == "noise")
      o.noise_incr = value;
    else
      throw InputError("unknown fake pipeline option '" + key + "'");
  }
  return o;
}

TestFakePipeline::TestFakePipeline(const config::Config& config, FakePipelineOptions options)
    : config_(config), options_(options) {}

TestFakePipeline::~TestFakePipeline() {
  stop();
}

std::string TestFakePipeline::describe_source() const {
  return "TEST FAKE pipeline (" + config::to_uri(config_.source) + ")";
}

void TestFakePipeline::start(Heartbeat& heartbeat) {
  heartbeat_ = &heartbeat;
  started_ = plugged_in_ = std::chrono::steady_clock::now();
  state_ = SourceState::streaming;
  ticker_ = std::thread([this] {
    while (!stopping_.load()) {
      heartbeat_->capture.fetch_add(1, std::memory_order_relaxed);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
}

void TestFakePipeline::stop() {
  stopping_ = true;
  if (ticker_.joinable()) ticker_.join();
}

bool TestFakePipeline::unplugged(std::chrono::steady_clock::time_point now) const {
  if (options_.unplug_at_s < 0) return false;
  const double since = std::chrono::duration<double>(now - plugged_in_).count();
  return since >= options_.unplug_at_s && since < options_.unplug_at_s + options_.unplug_for_s;
}

StepResult TestFakePipeline::next(std::chrono::milliseconds timeout, PipelineFrame& out) {
  if (options_.frames >= 0 && produced_ >= options_.frames) {
    state_ = SourceState::ended;
    return StepResult::end_of_stream;
  }
  if (options_.stall_at >= 0 && produced_ >= options_.stall_at) {
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));  // wedged, as a deadlock would be
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (options_.fps > 0) {
    const auto due = started_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(static_cast<double>(produced_) / options_.fps));
    if (due > deadline) {
      std::this_thread::sleep_until(deadline);
      return StepResult::timeout;
    }
    std::this_thread::sleep_until(due);
  }
  if (unplugged(std::chrono::steady_clock::now())) {
    state_ = SourceState::waiting;
    std::this_thread::sleep_until(deadline);
    started_ += timeout;  // frames resume where they stopped, after the gap
    return StepResult::timeout;
  }
  state_ = SourceState::streaming;
  if (options_.lose_every > 0 && (seq_ + 1) % options_.lose_every == 0) {
    ++seq_;
    ++lost_;
  }
  const double t_source_s = static_cast<double>(seq_) / 25.0;
  FrameRecord& r = out.record;
  r = FrameRecord{};
  r.seq = seq_;
  out.source_frames_lost = lost_;
  const bool pointer = options_.no_pointer_every <= 0 || (produced_ + 1) % options_.no_pointer_every != 0;
  double position = 0.0;
  if (pointer) {
    position = model_.position_at(t_source_s) + options_.noise_incr * noise_(rng_);
    r.position_incr = position;
    r.position_px = config_.scale.zero_px + config_.scale.sign * config_.scale.px_per_incr * position;
  } else {
    r.reason = "no pointer (test fake)";
  }
  if (measuring_) {
    if (first_t_s_ < 0) first_t_s_ = t_source_s;
    r.t_s = t_source_s - first_t_s_;
    if (pointer) {
      ++n_;
      sum_ += position;
      sum_sq_ += position * position;
    }
    if (n_ >= 2) {
      const double mean = sum_ / static_cast<double>(n_);
      const double var = std::max(0.0, (sum_sq_ - sum_ * mean) / static_cast<double>(n_ - 1));
      fit_.mean_incr = mean;
      fit_.mean_sigma_incr = std::sqrt(var / static_cast<double>(n_));
      fit_.state = n_ < 50                                  ? FitState::acquiring
                   : *fit_.mean_sigma_incr <= target_sigma_ ? FitState::converged
                                                            : FitState::estimating;
    }
    r.fit = fit_;
  }
  ++seq_;
  ++produced_;
  return StepResult::frame;
}

void TestFakePipeline::begin_measurement(const MeasurementSetup& setup) {
  measuring_ = true;
  target_sigma_ = setup.target_sigma_incr;
  first_t_s_ = -1.0;
  n_ = 0;
  sum_ = sum_sq_ = 0.0;
  fit_ = FitFields{};
  fit_.state = FitState::acquiring;
}

FitFields TestFakePipeline::end_measurement() {
  measuring_ = false;
  return fit_;
}

}  // namespace gyrod::daemon::testing
