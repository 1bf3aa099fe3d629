// The simulated measurement: schedule, truth, lost frames, jitter, camera shift,
// determinism and random access.
#include "sim/measurement_simulator.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/error.hpp"

namespace gyrod::sim {
namespace {

SimulationParams short_run(double duration_s = 20.0) {
  SimulationParams p;
  p.timing.duration_s = duration_s;
  return p;
}

TEST(MeasurementSimulator, FramesFollowTheRateAndTheSignal) {
  MeasurementSimulator sim(short_run(10.0));
  EXPECT_EQ(sim.nominal_frame_count(), 251);
  std::int64_t count = 0;
  while (auto f = sim.next()) {
    EXPECT_EQ(f->sequence, count);
    EXPECT_DOUBLE_EQ(f->t_s, count / 25.0);
    EXPECT_DOUBLE_EQ(f->true_position_incr, sim.params().signal.position_at(f->t_s));
    EXPECT_DOUBLE_EQ(f->true_pointer_x_px, 320.0 + 15.625 * f->true_position_incr);
    ++count;
  }
  EXPECT_EQ(count, 251);
}

TEST(MeasurementSimulator, SignSwapsTheScaleDirection) {
  SimulationParams p = short_run();
  p.scene.scale.sign = -1;
  MeasurementSimulator sim(p);
  const auto f = sim.frame(3);
  ASSERT_TRUE(f);
  EXPECT_DOUBLE_EQ(f->true_pointer_x_px, 320.0 - 15.625 * f->true_position_incr);
}

TEST(MeasurementSimulator, LostFramesLeaveSequenceGaps) {
  SimulationParams p = short_run(200.0);
  p.timing.drop_probability = 0.05;
  MeasurementSimulator sim(p);
  std::int64_t previous = -1;
  std::int64_t delivered = 0;
  std::int64_t gaps = 0;
  while (auto f = sim.next()) {
    EXPECT_GT(f->sequence, previous);
    gaps += f->sequence - previous - 1;
    EXPECT_NEAR(f->t_s, f->sequence / 25.0, 1e-12);
    previous = f->sequence;
    ++delivered;
  }
  EXPECT_EQ(delivered + gaps, sim.nominal_frame_count());
  const double lost_fraction = static_cast<double>(gaps) / sim.nominal_frame_count();
  EXPECT_NEAR(lost_fraction, 0.05, 0.01);
}

TEST(MeasurementSimulator, JitterKeepsTimestampsIncreasing) {
  SimulationParams p = short_run(200.0);
  p.timing.jitter_s = 0.004;
  MeasurementSimulator sim(p);
  double previous = -1.0;
  double sum_sq = 0.0;
  std::int64_t n = 0;
  while (auto f = sim.next()) {
    EXPECT_GT(f->t_s, previous);
    if (f->sequence > 0) {
      const double dev = f->t_s - f->sequence / 25.0;
      sum_sq += dev * dev;
      ++n;
    }
    previous = f->t_s;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.004, 0.0004);
}

TEST(MeasurementSimulator, TimestampErrorChangesTheReportedTimeNotTheTruth) {
  SimulationParams p = short_run(200.0);
  p.timing.timestamp_error_s = 0.003;
  MeasurementSimulator sim(p);
  double sum_sq = 0.0;
  std::int64_t n = 0;
  double previous = -1.0;
  while (auto f = sim.next()) {
    EXPECT_DOUBLE_EQ(f->true_t_s, static_cast<double>(f->sequence) / 25.0);  // no jitter: a regular grid
    EXPECT_DOUBLE_EQ(f->true_position_incr, sim.params().signal.position_at(f->true_t_s));
    EXPECT_GT(f->t_s, previous);
    previous = f->t_s;
    sum_sq += (f->t_s - f->true_t_s) * (f->t_s - f->true_t_s);
    ++n;
  }
  EXPECT_NEAR(std::sqrt(sum_sq / static_cast<double>(n)), 0.003, 0.0003);
}

TEST(MeasurementSimulator, CameraStepAndDriftMoveTheImageNotTheReading) {
  SimulationParams p = short_run();
  p.scene.camera_step_px = 3.0;
  p.scene.camera_step_time_s = 10.0;
  p.scene.camera_drift_px_per_s = 0.01;
  MeasurementSimulator sim(p);
  const auto before = sim.frame(100);  // t = 4 s
  const auto after = sim.frame(400);   // t = 16 s
  ASSERT_TRUE(before && after);
  EXPECT_NEAR(before->display_shift_px, 0.04, 1e-12);
  EXPECT_NEAR(after->display_shift_px, 3.16, 1e-12);
  EXPECT_DOUBLE_EQ(after->true_pointer_x_px, 320.0 + 3.16 + 15.625 * after->true_position_incr);
}

TEST(MeasurementSimulator, RandomAccessAndOrderDoNotChangeFrames) {
  SimulationParams p = short_run();
  p.timing.jitter_s = 0.003;
  p.timing.drop_probability = 0.1;
  MeasurementSimulator a(p);
  MeasurementSimulator b(p);
  std::vector<SimulatedFrame> in_order;
  while (auto f = a.next()) in_order.push_back(*f);
  for (auto it = in_order.rbegin(); it != in_order.rend(); ++it) {
    const auto f = b.frame(it->sequence);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->t_s, it->t_s);
  }
  cv::Mat x;
  cv::Mat y;
  a.render(in_order[5], x);
  b.render(in_order[7], y);
  b.render(in_order[5], y);
  EXPECT_EQ(cv::norm(x, y, cv::NORM_INF), 0.0);
}

TEST(MeasurementSimulator, SeedChangesNoiseAndLosses) {
  SimulationParams p = short_run();
  p.timing.drop_probability = 0.2;
  MeasurementSimulator a(p);
  p.seed = 2;
  MeasurementSimulator b(p);
  int differences = 0;
  for (std::int64_t n = 1; n < 200; ++n) {
    differences += a.frame(n).has_value() != b.frame(n).has_value();
  }
  EXPECT_GT(differences, 10);
  cv::Mat x;
  cv::Mat y;
  a.render(*a.frame(0), x);
  b.render(*b.frame(0), y);
  EXPECT_GT(cv::norm(x, y, cv::NORM_L1), 1000.0);
}

TEST(MeasurementSimulator, RenderedPointerSitsAtTheTruth) {
  SimulationParams p = short_run();
  p.scene.read_noise_dn = 0.0;
  p.scene.vignetting = 0.0;
  p.scene.gradient = 0.0;
  MeasurementSimulator sim(p);
  cv::Mat image;
  for (std::int64_t n : {0, 123, 400}) {
    const auto f = sim.frame(n);
    sim.render(*f, image);
    // Darkest column in the middle of the pointer rows, to the pixel.
    const cv::Mat row = image.row((p.scene.pointer_top_px + p.scene.pointer_bottom_px) / 2);
    cv::Point darkest;
    cv::minMaxLoc(row, nullptr, nullptr, &darkest);
    EXPECT_NEAR(darkest.x, f->true_pointer_x_px, 0.51);
  }
}

TEST(MeasurementSimulator, RejectsBadTiming) {
  SimulationParams p = short_run();
  p.timing.fps = 0.0;
  EXPECT_THROW(MeasurementSimulator{p}, InputError);
  p = short_run();
  p.timing.exposure_s = 0.1;  // longer than the frame interval
  EXPECT_THROW(MeasurementSimulator{p}, InputError);
  p = short_run();
  p.timing.drop_probability = 1.0;
  EXPECT_THROW(MeasurementSimulator{p}, InputError);
}

}  // namespace
}  // namespace gyrod::sim
