// The shipped gyrod end to end, as the acceptance checks call it:
//   gyrod --config FILE --replay DIR --speed max --stdout
// on image-sequence directories rendered by the simulator (whose truth is known),
// through the fake V4L2 device, the readout and the fitter. Also the built-in sim
// source, SIGTERM, bad replays, and the names of gyrod's threads.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <system_error>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>

#include "tests/daemon/child_process.hpp"
#include "tests/daemon/output_text.hpp"
#include "tests/daemon/simulated_replay.hpp"
#include "tests/daemon/temp_dir.hpp"
#include "tests/daemon/test_client.hpp"
#include "tests/support/thread_sanitizer.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::parse_ndjson;
using testing::render_image_sequence;
using testing::scene_toml;
using testing::TempDir;
using testing::TestClient;
namespace fs = std::filesystem;

const std::string kShipped = GYROD_BIN;

std::string write_config(const fs::path& dir, const sim::SceneParams& scene, const std::string& extra = "") {
  const fs::path path = dir / "gyrod.toml";
  std::ofstream(path) << scene_toml(scene) << extra;
  return path;
}

class ShippedGyrod : public ::testing::Test {
 protected:
  TempDir dir_;
};

// A tape-zero measurement (period ~84 s) long enough for the fit to determine the mean.
TEST_F(ShippedGyrod, ReplaysAnImageSequenceToFramesAndASummaryAtTheTruth) {
  sim::SimulationParams params;
  sim::apply_signal_preset(params, "tape-zero");
  params.timing.duration_s = 100.0;
  params.timing.fps = 12.5;
  params.timing.jitter_s = 0.002;
  params.timing.drop_probability = 0.01;
  params.seed = 11;
  const std::vector<sim::SimulatedFrame> truth = render_image_sequence(dir_ / "seq", params);
  const std::string config = write_config(dir_.path(), params.scene, "[measurement]\nkind = \"tape-zero\"\n");

  ChildProcess gyrod(kShipped, {"--config", config, "--replay", dir_ / "seq", "--speed", "max", "--stdout"}, {},
                     dir_ / "gyrod");
  const auto status = gyrod.wait(120s);
  ASSERT_TRUE(status) << "gyrod did not finish";
  ASSERT_EQ(*status, 0) << gyrod.stderr_text();
  const auto records = parse_ndjson(gyrod.stdout_text());
  ASSERT_GE(records.size(), truth.size() + 2);
  EXPECT_EQ(records.front().at("class"), "VERSION");
  EXPECT_EQ(records.back().at("class"), "SUMMARY");

  // One FRAME per frame, in order, at the truth's times and positions.
  std::size_t i = 0;
  double sum_sq_px = 0.0;
  for (const auto& r : records) {
    if (r.at("class") != "FRAME") continue;
    ASSERT_LT(i, truth.size());
    const auto& f = truth[i++];
    EXPECT_EQ(r.at("seq").get<std::int64_t>(), f.sequence);
    EXPECT_NEAR(r.at("t").get<double>(), f.t_s, 1e-6);
    ASSERT_TRUE(r.contains("position")) << r.dump();
    const double error_px = r.at("position_px").get<double>() - f.true_pointer_x_px;
    sum_sq_px += error_px * error_px;
    EXPECT_NEAR(r.at("position").get<double>(), f.true_position_incr, 0.01);
  }
  EXPECT_EQ(i, truth.size());
  EXPECT_LT(std::sqrt(sum_sq_px / static_cast<double>(i)), 0.05) << "RMS readout error, px";

  const json& summary = records.back();
  EXPECT_EQ(summary.at("frames").get<std::int64_t>(), static_cast<std::int64_t>(truth.size()));
  EXPECT_EQ(summary.at("frames_lost").get<std::int64_t>(),
            truth.back().sequence + 1 - static_cast<std::int64_t>(truth.size()));
  ASSERT_TRUE(summary.contains("mean") && summary.contains("mean_sigma")) << summary.dump();
  const double mean = summary.at("mean").get<double>();
  const double sigma = summary.at("mean_sigma").get<double>();
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(sigma, 0.01);
  EXPECT_LE(std::abs(mean - params.signal.mean_incr), 3.0 * sigma) << "mean " << mean << " +- " << sigma;
  EXPECT_NEAR(summary.at("omega").get<double>(), params.signal.main.omega_rad_s,
              3.0 * summary.at("omega_sigma").get<double>());
  // mean_sigma is the total of its statistical and systematic parts (the
  // latter the tick map's uncertainty at the mean: present, and on a clean display well
  // below the noise's part); the state says why; a clean scene passes the fit's checks
  // (the readout's sigma given to the fit).
  ASSERT_TRUE(summary.contains("mean_sigma_stat") && summary.contains("mean_sigma_sys")) << summary.dump();
  const double sys = summary.at("mean_sigma_sys").get<double>();
  EXPECT_GT(sys, 0.0) << "the tick scale's sigma did not reach the fit";
  EXPECT_LT(sys, 0.5 * summary.at("mean_sigma_stat").get<double>());
  EXPECT_NEAR(std::hypot(summary.at("mean_sigma_stat").get<double>(), sys), sigma, 1e-12);
  EXPECT_EQ(summary.at("state"), "converged");
  EXPECT_THAT(summary.value("state_reason", ""), ::testing::StartsWith("converged: sigma_b"));
  ASSERT_TRUE(summary.contains("residual_chi2")) << summary.dump();
  EXPECT_LT(summary.at("residual_chi2").get<double>(), 4.0);
  int with_parts = 0;
  for (const auto& r : records) {
    if (r.at("class") == "EVENT") ADD_FAILURE() << "an event on a clean scene: " << r.dump();
    if (r.at("class") != "FRAME") continue;
    EXPECT_NE(r.at("state"), "suspect") << r.dump();
    EXPECT_TRUE(r.contains("state_reason")) << r.dump();
    if (!r.contains("mean")) continue;
    ++with_parts;
    EXPECT_DOUBLE_EQ(r.at("mean_sigma").get<double>(),
                     std::hypot(r.at("mean_sigma_stat").get<double>(), r.at("mean_sigma_sys").get<double>()));
  }
  EXPECT_GT(with_parts, 100);
}

// The camera knocked by 2.5 px on the display after the tape-zero fit has
// converged. Before, the robust loss rejected every later frame while mean and sigma
// froze and the state stayed "converged". The fit must be honest about it: with a
// readout that does not correct the step, an EVENT (on the stream and in the journal)
// and "suspect" with the reason instead of a frozen "converged"; with one that does
// (the tick-referenced scale), a converged mean that is right. Never a converged frame
// whose mean is off by more than 5 sigma. Read here through the linear scale, so that the
// step reaches the fit (the ticks' correction: camera_motion_e2e_test.cpp).
TEST_F(ShippedGyrod, ACameraKnockIsAnEventAndTheFitTurnsSuspect) {
  GYROD_SKIP_UNDER_TSAN("1875 frames for the fit's verdict on a knock (80 s); the replay above runs gyrod's threads");
  constexpr double kKnockS = 110.0;
  sim::SimulationParams params;
  sim::apply_signal_preset(params, "tape-zero");
  params.timing.duration_s = 150.0;
  params.timing.fps = 12.5;
  params.seed = 12;
  params.scene.camera_step_px = 2.5;
  params.scene.camera_step_time_s = kKnockS;
  const std::vector<sim::SimulatedFrame> truth = render_image_sequence(dir_ / "seq", params);
  const std::string config =
      write_config(dir_.path(), params.scene,
                   "[measurement]\nkind = \"tape-zero\"\n[journal]\ndirectory = \"" + (dir_ / "state") + "\"\n");
  {
    std::string text = testing::read_file(config);
    const std::size_t at = text.find("[scale]\n");
    ASSERT_NE(at, std::string::npos) << text;
    text.insert(at + 8, "mode = \"linear\"\n");
    std::ofstream(config) << text;
  }
  ChildProcess gyrod(kShipped,
                     {"--config", config, "--replay", dir_ / "seq", "--speed", "max", "--stdout", "--journal"}, {},
                     dir_ / "gyrod");
  const auto status = gyrod.wait(180s);
  ASSERT_TRUE(status) << "gyrod did not finish";
  ASSERT_EQ(*status, 0) << gyrod.stderr_text();
  const auto records = parse_ndjson(gyrod.stdout_text());

  const double truth_mean = params.signal.mean_incr;
  bool converged_before = false;
  double worst_converged_z = 0.0;
  double offset_after_sum = 0.0;  // position - truth after the knock: did the readout correct it?
  int after = 0;
  std::vector<json> late;  // frames from 5 s after the knock on
  std::vector<json> events;
  std::size_t i = 0;
  for (const auto& r : records) {
    if (r.at("class") == "EVENT") events.push_back(r);
    if (r.at("class") != "FRAME") continue;
    const auto& f = truth.at(i++);
    const std::string state = r.at("state");
    if (state == "converged") {
      ASSERT_TRUE(r.contains("mean_sigma_stat") && r.contains("mean_sigma_sys")) << r.dump();
      const double sigma = r.at("mean_sigma").get<double>();
      EXPECT_DOUBLE_EQ(sigma, std::hypot(r.at("mean_sigma_stat").get<double>(), r.at("mean_sigma_sys").get<double>()));
      worst_converged_z = std::max(worst_converged_z, std::abs(r.at("mean").get<double>() - truth_mean) / sigma);
      if (f.t_s < kKnockS) converged_before = true;
    }
    if (f.t_s >= kKnockS && r.contains("position")) {
      offset_after_sum += r.at("position").get<double>() - f.true_position_incr;
      ++after;
    }
    if (f.t_s >= kKnockS + 5.0) late.push_back(r);
  }
  ASSERT_TRUE(converged_before) << "the scene must converge before the knock";
  ASSERT_GT(after, 100);
  ASSERT_FALSE(late.empty());
  EXPECT_LT(worst_converged_z, 5.0) << "a converged mean more than 5 sigma off";
  const double step_incr = params.scene.camera_step_px / params.scene.scale.px_per_incr;
  ASSERT_GT(std::abs(offset_after_sum / after), 0.5 * step_incr) << "the linear scale moved with the display";

  // The readout moved with the display: the frames after the knock do not fit.
  ASSERT_FALSE(events.empty()) << "no EVENT: the knock passed in silence";
  const json& run = events.front();
  EXPECT_EQ(run.at("event"), "rejected_run");
  EXPECT_EQ(run.at("measurement"), records.at(1).at("id"));
  EXPECT_NEAR(run.at("since").get<double>(), kKnockS, 1.0);
  EXPECT_GT(run.at("t").get<double>(), kKnockS);
  EXPECT_LT(run.at("t").get<double>(), kKnockS + 5.0);
  EXPECT_GE(run.at("frames").get<std::int64_t>(), 10);
  EXPECT_THAT(run.at("message").get<std::string>(), HasSubstr("camera knocked"));
  for (const auto& r : late) {
    EXPECT_EQ(r.at("state"), "suspect") << r.dump();
    EXPECT_THAT(r.value("state_reason", ""), HasSubstr("robust loss rejects the frames since t = 11")) << r.dump();
    EXPECT_TRUE(r.contains("mean") && r.contains("rejected_recent")) << r.dump();
  }
  EXPECT_GT(late.back().at("rejected_recent").get<double>(), 0.9);
  const json& summary = records.back();
  ASSERT_EQ(summary.at("class"), "SUMMARY");
  EXPECT_EQ(summary.at("state"), "suspect") << summary.dump();
  EXPECT_THAT(summary.value("state_reason", ""), HasSubstr("robust loss rejects"));
  // The mean is the fit of the frames before the knock, with its honest sigma.
  ASSERT_TRUE(summary.contains("mean")) << summary.dump();
  EXPECT_LT(std::abs(summary.at("mean").get<double>() - truth_mean), 5.0 * summary.at("mean_sigma").get<double>());

  // The event is journaled too.
  std::string journal_text;
  for (const auto& entry : fs::directory_iterator(fs::path(dir_ / "state") / "journal")) {
    journal_text += testing::read_file(entry.path());
  }
  EXPECT_THAT(journal_text, HasSubstr("\"class\":\"EVENT\",\"event\":\"rejected_run\""));
  EXPECT_THAT(gyrod.stderr_text(), HasSubstr("fit rejected_run at t = 11"));
}

TEST_F(ShippedGyrod, FramesWithoutAPointerSayWhyAndCarryNoPosition) {
  sim::SimulationParams params;
  params.timing.duration_s = 4.0;
  params.scene.pointer_depth = 0.0;  // the pointer is invisible
  render_image_sequence(dir_ / "seq", params);
  const std::string config = write_config(dir_.path(), params.scene);
  ChildProcess gyrod(kShipped, {"--config", config, "--replay", dir_ / "seq", "--speed", "max", "--stdout"}, {},
                     dir_ / "gyrod");
  ASSERT_EQ(gyrod.wait(60s), 0) << gyrod.stderr_text();
  int frames = 0;
  for (const auto& r : parse_ndjson(gyrod.stdout_text())) {
    if (r.at("class") != "FRAME") continue;
    ++frames;
    EXPECT_FALSE(r.contains("position")) << r.dump();
    EXPECT_FALSE(r.contains("mean")) << r.dump();
    EXPECT_TRUE(r.contains("reason")) << r.dump();
  }
  EXPECT_EQ(frames, 101);
}

TEST_F(ShippedGyrod, APitchTheTicksContradictGivesNoNumberAndSaysWhy) {
  // [scale] from another camera: px_per_incr twice the display's. The ticks between
  // give it away; no position, no linear fallback through the wrong pitch, and every
  // FRAME and the log say why.
  sim::SimulationParams params;
  params.timing.duration_s = 4.0;
  render_image_sequence(dir_ / "seq", params);
  sim::SceneParams configured = params.scene;
  configured.scale.px_per_incr *= 2.0;
  const std::string config = write_config(dir_.path(), configured);
  ChildProcess gyrod(kShipped, {"--config", config, "--replay", dir_ / "seq", "--speed", "max", "--stdout"}, {},
                     dir_ / "gyrod");
  ASSERT_EQ(gyrod.wait(60s), 0) << gyrod.stderr_text();
  EXPECT_THAT(gyrod.stderr_text(), HasSubstr("error: scale: the tick rows show a tick between"));
  int frames = 0;
  for (const auto& r : parse_ndjson(gyrod.stdout_text())) {
    if (r.at("class") != "FRAME") continue;
    ++frames;
    EXPECT_FALSE(r.contains("position")) << r.dump();
    EXPECT_EQ(r.value("reason", ""), "no_scale") << r.dump();
    EXPECT_THAT(r.value("scale_reason", ""), HasSubstr("scale.px_per_incr")) << r.dump();
    EXPECT_THAT(r.value("state_reason", ""), HasSubstr("contradict")) << r.dump();
  }
  EXPECT_EQ(frames, 101);
}

TEST_F(ShippedGyrod, TicksThatCannotConfirmTheScaleGiveASuspectMeanNeverAConvergedOne) {
  // scale.mode "ticks" (the default), but the ticks cannot be used (here: scale.tick_rows
  // on rows without ticks; in the hold-out JPEG scene it was a zero tick the finder could
  // not fit): the readings go through the linear [scale], which nothing checked. A
  // surveyed [scale] 0.002 px off had given a converged mean 20 sigma off. The mean is
  // still given, with the reason it is not to be signed; never "converged".
  GYROD_SKIP_UNDER_TSAN("1250 frames for the fit's verdict; the replay above runs gyrod's threads");
  sim::SimulationParams params;
  sim::apply_signal_preset(params, "tape-zero");
  params.timing.duration_s = 100.0;
  params.timing.fps = 12.5;
  params.seed = 13;
  render_image_sequence(dir_ / "seq", params);
  const std::string config = write_config(dir_.path(), params.scene, "[measurement]\nkind = \"tape-zero\"\n");
  {
    std::string text = testing::read_file(config);
    const std::size_t at = text.find("[scale]\n");
    ASSERT_NE(at, std::string::npos) << text;
    text.insert(at + 8, "tick_rows = [400, 440]\n");
    std::ofstream(config) << text;
  }
  ChildProcess gyrod(kShipped, {"--config", config, "--replay", dir_ / "seq", "--speed", "max", "--stdout"}, {},
                     dir_ / "gyrod");
  ASSERT_EQ(gyrod.wait(120s), 0) << gyrod.stderr_text();
  const auto records = parse_ndjson(gyrod.stdout_text());
  int suspect = 0;
  for (const auto& r : records) {
    if (r.at("class") != "FRAME") continue;
    EXPECT_NE(r.at("state"), "converged") << r.dump();
    if (r.contains("position")) {
      EXPECT_EQ(r.value("scale", ""), "linear") << r.dump();
      EXPECT_THAT(r.value("scale_reason", ""), HasSubstr("fewer than 5 ticks")) << r.dump();
    }
    if (r.at("state") == "suspect") {
      ++suspect;
      EXPECT_THAT(r.value("state_reason", ""), HasSubstr("the ticks could not confirm the linear [scale]")) << r.dump();
    }
  }
  EXPECT_GT(suspect, 100);
  const json& summary = records.back();
  ASSERT_EQ(summary.at("class"), "SUMMARY");
  EXPECT_EQ(summary.at("state"), "suspect") << summary.dump();
  EXPECT_THAT(summary.value("state_reason", ""), HasSubstr("scale.mode = \"linear\" accepts it"));
  ASSERT_TRUE(summary.contains("mean")) << summary.dump();
  EXPECT_LT(std::abs(summary.at("mean").get<double>() - params.signal.mean_incr),
            5.0 * summary.at("mean_sigma").get<double>());
}

TEST_F(ShippedGyrod, ABadReplayIsNamedAndNothingIsMeasured) {
  fs::create_directories(dir_ / "empty");
  sim::SimulationParams params;
  const std::string config = write_config(dir_.path(), params.scene);
  ChildProcess gyrod(kShipped, {"--config", config, "--replay", dir_ / "empty", "--speed", "max", "--stdout"}, {},
                     dir_ / "gyrod");
  const auto status = gyrod.wait(120s);
  ASSERT_TRUE(status);
  EXPECT_NE(*status, 0);
  EXPECT_THAT(gyrod.stderr_text(), HasSubstr(dir_ / "empty"));
  EXPECT_THAT(gyrod.stdout_text(), ::testing::Not(HasSubstr("FRAME")));
}

TEST_F(ShippedGyrod, TheBuiltInSimulatorRunsAndSigtermEndsWithASummary) {
  const fs::path config = dir_ / "sim.toml";
  std::ofstream(config) << "[source]\nuri = \"sim\"\n[sim]\nspeed = \"max\"\n";
  ChildProcess gyrod(kShipped, {"--config", config, "--stdout"}, {}, dir_ / "gyrod");
  // Wait until frames flow, then ask it to stop.
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (gyrod.stdout_text().find("\"class\":\"FRAME\"") == std::string::npos &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
  }
  gyrod.signal(SIGTERM);
  ASSERT_EQ(gyrod.wait(120s), 0) << gyrod.stderr_text();
  const auto records = parse_ndjson(gyrod.stdout_text());
  ASSERT_FALSE(records.empty());
  EXPECT_EQ(records.back().at("class"), "SUMMARY");
  EXPECT_EQ(records.back().at("end"), "shutdown");
  int with_position = 0;
  for (const auto& r : records) with_position += r.at("class") == "FRAME" && r.contains("position");
  EXPECT_GT(with_position, 0);
}

// `top -H -p $(pidof gyrod)` tells the threads apart: each is named after its job
// while the pipeline runs (the main thread keeps the program's name).
TEST_F(ShippedGyrod, EveryThreadIsNamedAfterItsJob) {
  const fs::path config = dir_ / "sim.toml";
  std::ofstream(config) << "[source]\nuri = \"sim\"\n[socket]\npath = \"" << (dir_ / "gyrod.sock")
                        << "\"\n[journal]\ndirectory = \"" << (dir_ / "state") << "\"\n";
  ChildProcess gyrod(kShipped, {"--config", config}, {{"NOTIFY_SOCKET", ""}}, dir_ / "gyrod");
  {
    TestClient client(dir_ / "gyrod.sock");
    client.request(R"({"class":"WATCH"})", "WATCH");
    ASSERT_TRUE(client.read_until("FRAME")) << gyrod.stderr_text();
  }
  std::multiset<std::string> names;
  for (const auto& task : fs::directory_iterator("/proc/" + std::to_string(gyrod.pid()) + "/task")) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    if (std::getline(comm, name)) names.insert(name);
  }
  std::string listed;
  for (const auto& n : names) listed += " " + n;
  for (const char* job :
       {"gyrod-capture", "gyrod-fake-v4l2", "gyrod-process", "gyrod-socket", "gyrod-journal", "gyrod-recorder"}) {
    EXPECT_GE(names.count(job), 1u) << job << " in the threads:" << listed;
  }
  // ThreadSanitizer's runtime starts a background thread of its own, named like the
  // program; no other thread may keep the program's name.
#if defined(__SANITIZE_THREAD__)
  constexpr std::size_t kRuntimeThreads = 1;
#else
  constexpr std::size_t kRuntimeThreads = 0;
#endif
  // Under qemu-user (scripts/cross-test arm64) the process's executable is the emulator,
  // which runs a thread of its own (its RCU thread), also named like the program.
  std::error_code exe_error;
  const std::string exe =
      fs::read_symlink("/proc/" + std::to_string(gyrod.pid()) + "/exe", exe_error).filename().string();
  const std::size_t emulator_threads = exe.find("qemu") != std::string::npos ? 1 : 0;
  EXPECT_EQ(names.count("gyrod"), 1u + kRuntimeThreads + emulator_threads)
      << "only the main thread keeps the program's name; threads:" << listed;
  gyrod.signal(SIGTERM);
  EXPECT_EQ(gyrod.wait(120s), 0) << gyrod.stderr_text();
}

}  // namespace
}  // namespace gyrod::daemon
