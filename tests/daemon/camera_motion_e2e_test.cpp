// The shipped gyrod on a camera that moves: a knock and a drift, rendered by the
// simulator (truth known), replayed through --stdout and through the socket. The
// readings go through the ticks, so the display's shift shows in camera_shift_px and
// not in the positions; STATUS says what the scale sees.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/daemon/child_process.hpp"
#include "tests/daemon/output_text.hpp"
#include "tests/daemon/simulated_replay.hpp"
#include "tests/daemon/temp_dir.hpp"
#include "tests/daemon/test_client.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::ChildProcess;
using testing::parse_ndjson;
using testing::render_image_sequence;
using testing::scene_toml;
using testing::TempDir;
namespace fs = std::filesystem;

const std::string kShipped = GYROD_BIN;

sim::SimulationParams tape_zero(double duration_s, std::uint64_t seed) {
  sim::SimulationParams params;
  sim::apply_signal_preset(params, "tape-zero");
  params.timing.duration_s = duration_s;
  params.timing.fps = 12.5;
  params.seed = seed;
  return params;
}

struct Replayed {
  std::vector<json> frames;
  json summary;
};

Replayed replay(const fs::path& dir, const sim::SimulationParams& params, std::vector<sim::SimulatedFrame>& truth) {
  truth = render_image_sequence(dir / "seq", params);
  const fs::path config = dir / "gyrod.toml";
  std::ofstream(config) << scene_toml(params.scene) << "[measurement]\nkind = \"tape-zero\"\n";
  ChildProcess gyrod(kShipped, {"--config", config, "--replay", dir / "seq", "--speed", "max", "--stdout"}, {},
                     dir / "gyrod");
  const auto status = gyrod.wait(120s);
  EXPECT_TRUE(status && *status == 0) << gyrod.stderr_text();
  Replayed out;
  for (auto& r : parse_ndjson(gyrod.stdout_text())) {
    if (r.at("class") == "FRAME") out.frames.push_back(r);
    if (r.at("class") == "SUMMARY") out.summary = r;
  }
  return out;
}

// Every frame: the position at the truth whatever the camera does, the camera's
// shift in camera_shift_px.
void expect_positions_follow_the_gyro(const Replayed& r, const std::vector<sim::SimulatedFrame>& truth) {
  ASSERT_EQ(r.frames.size(), truth.size());
  int read = 0;
  double worst_incr = 0.0;
  double worst_shift_px = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const json& f = r.frames[i];
    ASSERT_EQ(f.value("scale", ""), "ticks") << f.dump();
    if (!f.contains("position")) continue;
    ++read;
    worst_incr = std::max(worst_incr, std::abs(f.at("position").get<double>() - truth[i].true_position_incr));
    ASSERT_TRUE(f.contains("camera_shift_px")) << f.dump();
    worst_shift_px =
        std::max(worst_shift_px, std::abs(f.at("camera_shift_px").get<double>() - truth[i].display_shift_px));
  }
  EXPECT_GE(read, static_cast<int>(truth.size()) - 2);
  // JPEG q92 frames: a few hundredths of a pixel per frame at most.
  EXPECT_LT(worst_incr, 0.006);
  EXPECT_LT(worst_shift_px, 0.05);
}

void expect_summary_at_the_truth(const Replayed& r, const sim::SimulationParams& params) {
  ASSERT_TRUE(r.summary.contains("mean")) << r.summary.dump();
  const double mean = r.summary.at("mean").get<double>();
  const double sigma = r.summary.at("mean_sigma").get<double>();
  EXPECT_LE(std::abs(mean - params.signal.mean_incr), 3.0 * sigma) << "mean " << mean << " +- " << sigma;
  EXPECT_LT(sigma, 0.005);
}

TEST(CameraMotion, AKnockedCameraLeavesTheReadingsAlone) {
  TempDir dir;
  auto params = tape_zero(100.0, 21);
  params.scene.camera_step_px = 2.5;
  params.scene.camera_step_time_s = 47.3;
  std::vector<sim::SimulatedFrame> truth;
  const Replayed r = replay(dir.path(), params, truth);
  expect_positions_follow_the_gyro(r, truth);
  expect_summary_at_the_truth(r, params);
}

TEST(CameraMotion, ADriftingCameraLeavesTheReadingsAlone) {
  TempDir dir;
  auto params = tape_zero(100.0, 22);
  params.scene.camera_drift_px_per_s = 4.0 / 100.0;  // 4 px in the run, past a quarter pitch
  std::vector<sim::SimulatedFrame> truth;
  const Replayed r = replay(dir.path(), params, truth);
  expect_positions_follow_the_gyro(r, truth);
  expect_summary_at_the_truth(r, params);
}

TEST(CameraMotion, StatusShowsTheShiftAndWhatTheScaleSees) {
  TempDir dir;
  auto params = tape_zero(40.0, 23);
  params.scene.camera_step_px = -1.8;
  params.scene.camera_step_time_s = 5.0;
  const auto truth = render_image_sequence(dir / "seq", params);
  const fs::path config = dir / "gyrod.toml";
  std::ofstream(config) << scene_toml(params.scene) << "[socket]\npath = \"" << (dir / "gyrod.sock")
                        << "\"\n[journal]\ndirectory = \"" << (dir / "state") << "\"\n";
  // At 4x real time: 10 s of replay; STATUS asked until the frames are well past the
  // knock (frame 62 at 12.5 fps), however slowly a loaded machine starts gyrod.
  ChildProcess gyrod(kShipped, {"--config", config, "--replay", dir / "seq", "--speed", "4x"}, {}, dir / "gyrod");
  testing::TestClient client(dir / "gyrod.sock", 60s);
  json status;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < deadline) {
    status = client.request(R"({"class":"STATUS"})", "STATUS");
    if (status.value("seq", std::int64_t{0}) >= 120) break;
    std::this_thread::sleep_for(100ms);
  }
  gyrod.signal(SIGTERM);
  gyrod.wait(60s);
  ASSERT_TRUE(status.contains("camera_shift_px")) << status.dump();
  EXPECT_NEAR(status.at("camera_shift_px").get<double>(), -1.8, 0.05) << status.dump();
  EXPECT_EQ(status.value("scale", ""), "ticks");
  EXPECT_EQ(status.value("scale_model", ""), "linear");
  EXPECT_GE(status.value("scale_ticks", 0), 30);
  EXPECT_NEAR(status.value("scale_zero_offset_px", 99.0), 0.0, 0.05);
  EXPECT_NEAR(status.value("scale_pitch_ratio", 0.0), 1.0, 0.002);
  EXPECT_FALSE(status.contains("scale_reason")) << status.dump();
}

}  // namespace
}  // namespace gyrod::daemon
