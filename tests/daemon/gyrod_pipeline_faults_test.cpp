// The shipped gyrod's real pipeline (fake V4L2 device -> capture -> readout -> fitter)
// end to end when things go wrong (the daemon's acceptance checks): the camera unplugged and
// replugged mid-measurement ([source] faults, the fake device's fault injection), with
// the measurement going on and the lost frames counted; SIGKILL mid-measurement and a
// restart that recovers the journal; SIGTERM ending cleanly with the LEDs in their
// exit state. Clients talk over the real socket. The replay is a simulated tape-zero
// measurement (known truth) as an image-sequence directory, rendered once: 40 s at
// 12.5 fps, about half a period, long enough for the fit to publish a mean.
//
// Wall-clock independence: every count is checked by conservation (frames + lost =
// the source's frames) or against the truth by sequence number, never by timing; the
// waits are for events, with generous deadlines.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/stat.h>

#include "sim/measurement_simulator.hpp"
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
using ::testing::HasSubstr;
using testing::last_line;
using testing::parse_ndjson;
using testing::read_file;
using testing::TempDir;
using testing::TestClient;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kShipped = GYROD_BIN;
const std::string kWithFileLeds = GYROD_WITH_FILE_LEDS_BIN;

constexpr double kFps = 12.5;
constexpr std::int64_t kFrames = 500;  // 40 s

struct Truth {
  double t_s = 0.0;
  double position_incr = 0.0;
};

// The replay every test uses: rendered once per binary.
class Recording {
 public:
  static const Recording& get() {
    static const Recording recording;
    return recording;
  }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const sim::SceneParams& scene() const { return params_.scene; }
  [[nodiscard]] const core::OscillationModel& signal() const { return params_.signal; }
  [[nodiscard]] const std::vector<Truth>& truth() const { return truth_; }

 private:
  Recording() {
    sim::apply_signal_preset(params_, "tape-zero");
    params_.timing.fps = kFps;
    params_.timing.duration_s = static_cast<double>(kFrames - 1) / kFps;
    params_.seed = 3;
    path_ = dir_ / "seq";
    for (const auto& frame : testing::render_image_sequence(path_, params_)) {
      truth_.push_back({frame.t_s, frame.true_position_incr});
    }
  }
  TempDir dir_;
  sim::SimulationParams params_;
  std::string path_;
  std::vector<Truth> truth_;
};

std::int64_t count_samples(const std::string& journal) {
  std::int64_t n = 0;
  for (std::size_t at = 0; (at = journal.find("\"class\":\"SAMPLE\"", at)) != std::string::npos; ++at) ++n;
  return n;
}

// A FRAME (or a journal SAMPLE) is the truth's frame `seq`: its time since the first
// frame to the microsecond (a wrong seq after an outage would be off by 40 ms), its
// reading within the readout's accuracy.
void expect_matches_truth(const json& record) {
  const auto& truth = Recording::get().truth();
  const std::int64_t seq = record.at("seq");
  ASSERT_GE(seq, 0);
  ASSERT_LT(seq, static_cast<std::int64_t>(truth.size())) << record.dump();
  const auto& f = truth[static_cast<std::size_t>(seq)];
  EXPECT_NEAR(record.at("t").get<double>(), f.t_s - truth.front().t_s, 1e-6) << record.dump();
  ASSERT_TRUE(record.contains("position")) << record.dump();
  EXPECT_NEAR(record.at("position").get<double>(), f.position_incr, 0.02) << record.dump();
}

class PipelineFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { (void)Recording::get(); }

  // Socket and journal in the test's directory, the replay as the source.
  std::string write_config(const std::string& source_extra, const std::string& extra = "") {
    const sim::SceneParams& scene = Recording::get().scene();
    const std::string path = dir_ / "gyrod.toml";
    std::ofstream(path) << "[source]\nuri = \"replay:" << Recording::get().path() << "\"\n"
                        << source_extra << testing::scene_toml(scene)
                        << "[measurement]\nkind = \"tape-zero\"\n[socket]\npath = \"" << socket_path()
                        << "\"\n[journal]\ndirectory = \"" << (dir_ / "state") << "\"\nfsync_interval_s = 0.2\n"
                        << extra;
    return path;
  }
  std::string socket_path() const { return dir_ / "gyrod.sock"; }
  std::unique_ptr<ChildProcess> spawn(const std::string& program, const std::vector<std::string>& args,
                                      const std::string& name) {
    return std::make_unique<ChildProcess>(
        program, args, std::map<std::string, std::string>{{"NOTIFY_SOCKET", ""}, {"GYROD_FAKE_LEDS", dir_ / "leds"}},
        dir_ / name);
  }
  // Polls STATUS until `state` or the deadline.
  bool wait_for_source_state(TestClient& c, const std::string& state, std::chrono::seconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      if (c.request(R"({"class":"STATUS"})", "STATUS").value("source_state", "") == state) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  TempDir dir_;
};

// The cable pulled before frame 100 (8 s into the measurement) and back 1 s later
// (long enough for a STATUS poller on a loaded machine to see the camera away), with
// the replay at 4x (50 frames/s, so 4 s of the measurement are lost; a 12 s hole
// leaves the fit still acquiring at the end): the capture sees the device vanish, waits,
// reopens it and the measurement goes on; the frames due meanwhile are lost and counted,
// and the SUMMARY's mean still matches the simulator's truth within 3 sigma.
TEST_F(PipelineFaults, CameraUnplugAndReplugMidMeasurement) {
  const std::string config = write_config("speed = 4\nfaults = \"unplug@100:1\"\n");
  auto gyrod = spawn(kShipped, {"--config", config}, "gyrod");
  TestClient watcher(socket_path(), 20000ms);
  watcher.request(R"({"class":"WATCH"})", "WATCH");
  TestClient status(socket_path());
  std::vector<json> frames;
  std::optional<json> summary;
  bool saw_waiting = false;
  bool saw_streaming_again = false;
  const auto deadline = Clock::now() + 120s;
  while (!summary && !watcher.eof() && Clock::now() < deadline) {
    watcher.pump([&](const std::string& line) {
      json r = json::parse(line);
      const std::string cls = r.at("class");
      if (cls == "FRAME") frames.push_back(std::move(r));
      if (cls == "SUMMARY") summary = std::move(r);
    });
    if (!saw_streaming_again) {
      const std::string state = status.request(R"({"class":"STATUS"})", "STATUS").value("source_state", "");
      saw_waiting = saw_waiting || state == "waiting";
      saw_streaming_again = saw_waiting && state == "streaming";
    }
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(summary) << "no SUMMARY; stderr:\n" << gyrod->stderr_text();
  EXPECT_EQ(gyrod->wait(30s), 0) << gyrod->stderr_text();
  EXPECT_TRUE(saw_waiting) << "STATUS never said the camera was away";
  EXPECT_TRUE(saw_streaming_again) << "STATUS never said it streamed again";
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("device_lost"));

  // One measurement throughout, ended by the end of the replay, not by the unplug.
  ASSERT_FALSE(frames.empty());
  const std::string id = summary->at("id");
  EXPECT_EQ(summary->at("end"), "end-of-stream");
  std::int64_t before = 0;
  std::int64_t after = 0;
  std::int64_t last_seq = -1;
  std::int64_t widest_gap = 0;
  for (const auto& f : frames) {
    EXPECT_EQ(f.at("measurement"), id);
    const std::int64_t seq = f.at("seq");
    EXPECT_GT(seq, last_seq);
    if (last_seq >= 0) widest_gap = std::max(widest_gap, seq - last_seq - 1);
    last_seq = seq;
    (seq < 100 ? before : after) += 1;
    expect_matches_truth(f);
  }
  EXPECT_GT(before, 0);
  EXPECT_GT(after, 0) << "nothing measured after the replug";
  // 1 s of a 50 frames/s replay at least, and every frame accounted for.
  const std::int64_t lost = summary->at("frames_lost");
  EXPECT_GE(lost, 45);
  EXPECT_GE(widest_gap, 45) << "the outage shows as one gap in seq";
  EXPECT_EQ(summary->at("frames").get<std::int64_t>() + lost, last_seq + 1);
  EXPECT_LE(last_seq, kFrames - 1);
  EXPECT_EQ(frames.back().at("frames_lost"), lost);

  // The fit over both sides of the outage (half a period): the truth within 3 sigma.
  ASSERT_TRUE(summary->contains("mean") && summary->contains("mean_sigma")) << summary->dump();
  const double mean = summary->at("mean");
  const double sigma = summary->at("mean_sigma");
  EXPECT_GT(sigma, 0.0);
  EXPECT_LT(sigma, 0.05) << "too uncertain for the 3 sigma check to mean anything";
  EXPECT_LE(std::abs(mean - Recording::get().signal().mean_incr), 3.0 * sigma) << "mean " << mean << " +- " << sigma;
  std::printf("unplug: %lld frames, %lld lost; mean %.5f +- %.5f incr, truth %.5f\n",
              static_cast<long long>(summary->at("frames").get<std::int64_t>()), static_cast<long long>(lost), mean,
              sigma, Recording::get().signal().mean_incr);
}

// Every kind of camera trouble the fake device can show, on the acceptance checks' call
// (--speed max --stdout): the stream ends normally, and the frames delivered plus the
// frames lost are exactly the recording's, each delivered frame at its own place.
TEST_F(PipelineFaults, EveryFaultOnTheStdoutStreamIsCountedAndTheRestMeasured) {
  const std::string config =
      write_config("faults = \"gap@40:5,error@60,stall@80:0.2,unplug@120:0.2,eio@160,stray@200,empty@220,tiny@240\"\n");
  auto gyrod = spawn(kShipped, {"--config", config, "--speed", "max", "--stdout"}, "gyrod");
  const auto status = gyrod->wait(120s);
  ASSERT_TRUE(status) << "gyrod did not finish";
  ASSERT_EQ(*status, 0) << gyrod->stderr_text();
  const auto records = parse_ndjson(gyrod->stdout_text());
  ASSERT_FALSE(records.empty());
  const json& summary = records.back();
  ASSERT_EQ(summary.at("class"), "SUMMARY");
  EXPECT_EQ(summary.at("end"), "end-of-stream");
  std::set<std::int64_t> seen;
  for (const auto& r : records) {
    if (r.at("class") != "FRAME") continue;
    EXPECT_TRUE(seen.insert(r.at("seq").get<std::int64_t>()).second) << "seq twice: " << r.dump();
    expect_matches_truth(r);
  }
  for (std::int64_t s = 40; s < 45; ++s) EXPECT_EQ(seen.count(s), 0u) << "frame " << s << " of the gap";
  EXPECT_EQ(seen.count(60), 0u) << "the error-flagged frame was measured";
  // gap 5 + error 1 + empty 1 + tiny 1, and what the unplug and the queue error cost.
  const std::int64_t lost = summary.at("frames_lost");
  EXPECT_GE(lost, 8);
  EXPECT_EQ(summary.at("frames").get<std::int64_t>(), static_cast<std::int64_t>(seen.size()));
  EXPECT_EQ(summary.at("frames").get<std::int64_t>() + lost, *seen.rbegin() + 1);
  EXPECT_EQ(*seen.rbegin(), kFrames - 1) << "the last frame of a max-paced replay is never lost";
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("device_lost"));
}

// SIGKILL while measuring (nothing can be cleaned up), then a restart: the journal
// holds every frame the client had seen a sync period earlier, as the readout read it,
// and gyrod says what it recovered.
TEST_F(PipelineFaults, SigkillMidMeasurementThenRestartRecoversTheJournal) {
  const std::string config = write_config("speed = \"realtime\"\n");
  std::int64_t seen = 0;
  std::string id;
  {
    auto gyrod = spawn(kShipped, {"--config", config}, "first");
    TestClient c(socket_path(), 20000ms);
    c.request(R"({"class":"WATCH"})", "WATCH");
    while (seen < 50) {
      const auto frame = c.read_until("FRAME", 20000ms);
      ASSERT_TRUE(frame) << gyrod->stderr_text();
      id = frame->at("measurement");
      ++seen;
    }
    // What the journal thread has written survives SIGKILL (a power loss only what it
    // synced, every 0.2 s here): wait for every seen frame to be in the file, by event.
    const std::string written = dir_ / ("state/journal/" + id + ".ndjson");
    const auto deadline = Clock::now() + 60s;
    while (count_samples(read_file(written)) < seen && Clock::now() < deadline) std::this_thread::sleep_for(20ms);
    ASSERT_FALSE(gyrod->wait(0ms)) << "the replay ended before the kill";
    gyrod->signal(SIGKILL);
    EXPECT_EQ(gyrod->wait(10s), 128 + SIGKILL);
  }
  const std::string journal = dir_ / ("state/journal/" + id + ".ndjson");
  ASSERT_TRUE(fs::exists(journal));
  EXPECT_THAT(read_file(journal), ::testing::Not(HasSubstr("\"class\":\"SUMMARY\""))) << "SIGKILL cannot write one";

  auto again = spawn(kShipped, {"--config", config}, "second");
  TestClient c(socket_path(), 20000ms);
  EXPECT_EQ(c.request(R"({"class":"STATUS"})", "STATUS").at("recovered"), 1);
  const json results = c.request(R"({"class":"RESULTS"})", "RESULTS");
  ASSERT_EQ(results.at("results").size(), 1u) << results.dump();
  const json& r = results.at("results")[0];
  EXPECT_EQ(r.at("id"), id);
  EXPECT_EQ(r.at("end"), "recovered");
  EXPECT_GE(r.at("frames").get<std::int64_t>(), seen) << "frames the client saw before the last sync are gone";
  EXPECT_THAT(again->stderr_text(), HasSubstr("recovered measurement " + id));
  again->signal(SIGTERM);
  EXPECT_EQ(again->wait(20s), 0) << again->stderr_text();

  // The recovered file: every sample the real readout's, then RECOVERED and SUMMARY.
  std::int64_t samples = 0;
  std::vector<std::string> classes;
  for (const auto& rec : parse_ndjson(read_file(journal))) {
    classes.push_back(rec.at("class"));
    if (rec.at("class") != "SAMPLE") continue;
    ++samples;
    expect_matches_truth(rec);
  }
  EXPECT_EQ(samples, r.at("frames").get<std::int64_t>());
  ASSERT_GE(classes.size(), 3u);
  EXPECT_EQ(classes.front(), "JOURNAL");
  EXPECT_EQ(classes[classes.size() - 2], "RECOVERED");
  EXPECT_EQ(classes.back(), "SUMMARY");
}

// SIGTERM mid-measurement, after an unplug that the fault LED showed: the measurement
// ends with a SUMMARY, clients get it and EOF, the socket goes, and every LED is off.
// (The LED levels come from gyrod_with_file_leds: the shipped pipeline, file LEDs.)
TEST_F(PipelineFaults, SigtermEndsCleanlyWithTheLedsInTheirExitState) {
  const std::string config = write_config("speed = 2\nfaults = \"unplug@50:1.5\"\n");
  auto gyrod = spawn(kWithFileLeds, {"--config", config}, "gyrod");
  TestClient watcher(socket_path(), 20000ms);
  watcher.request(R"({"class":"WATCH"})", "WATCH");
  TestClient status(socket_path());
  ASSERT_TRUE(wait_for_source_state(status, "waiting", 60s)) << gyrod->stderr_text();
  ASSERT_TRUE(wait_for_source_state(status, "streaming", 60s)) << gyrod->stderr_text();
  // Measuring again after the replug.
  std::int64_t seq = 0;
  while (seq <= 50) {
    const auto frame = watcher.read_until("FRAME", 20000ms);
    ASSERT_TRUE(frame) << gyrod->stderr_text();
    seq = frame->at("seq");
  }
  ASSERT_FALSE(gyrod->wait(0ms)) << "the replay ended before SIGTERM";
  gyrod->signal(SIGTERM);
  const auto summary = watcher.read_until("SUMMARY", 20000ms);
  ASSERT_TRUE(summary) << gyrod->stderr_text();
  EXPECT_EQ(summary->at("end"), "shutdown");
  EXPECT_GT(summary->at("frames_lost").get<std::int64_t>(), 0);
  EXPECT_FALSE(watcher.read(10000ms));
  EXPECT_TRUE(watcher.eof());
  EXPECT_EQ(gyrod->wait(20s), 0) << gyrod->stderr_text();
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("signal 15: stopping"));
  struct stat st {};
  EXPECT_NE(::stat(socket_path().c_str(), &st), 0) << "the socket outlived gyrod";

  const std::string leds = read_file(dir_ / "leds");
  EXPECT_THAT(leds, HasSubstr("pointer=1")) << "the pointer LED never showed the pointer";
  EXPECT_THAT(leds, HasSubstr("fault=1")) << "the fault LED never showed the camera away";
  EXPECT_EQ(last_line(leds), "heartbeat=0 pointer=0 converged=0 fault=0");
}

// A clean stop is not a problem: no warning, unless frames were really lost while
// measuring (a loaded machine; the SUMMARY says so). The frames that come after the
// processing thread finished and before capture stopped are discarded on purpose, not
// warned about as drops (Capture::stop_delivering; capture_test has the exact check).
TEST_F(PipelineFaults, ACleanStopWarnsOfNothing) {
  const std::string config = write_config("speed = 4\n");
  auto gyrod = spawn(kShipped, {"--config", config}, "gyrod");
  TestClient watcher(socket_path(), 20000ms);
  watcher.request(R"({"class":"WATCH"})", "WATCH");
  for (int frames = 0; frames < 60; ++frames) ASSERT_TRUE(watcher.read_until("FRAME", 20000ms)) << gyrod->stderr_text();
  ASSERT_FALSE(gyrod->wait(0ms)) << "the replay ended before SIGTERM";
  gyrod->signal(SIGTERM);
  const auto summary = watcher.read_until("SUMMARY", 20000ms);
  ASSERT_TRUE(summary) << gyrod->stderr_text();
  EXPECT_EQ(gyrod->wait(20s), 0) << gyrod->stderr_text();
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("signal 15: stopping"));
  if (summary->value("frames_lost", std::int64_t{0}) == 0) {
    EXPECT_THAT(gyrod->stderr_text(), ::testing::Not(HasSubstr("warning")));
  }
}

TEST_F(PipelineFaults, ABadDrillIsRefusedAtStartNamingTheKey) {
  const std::string config = write_config("faults = \"unplug@soon\"\n");
  auto gyrod = spawn(kShipped, {"--config", config, "--stdout"}, "gyrod");
  EXPECT_EQ(gyrod->wait(30s), 2);
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("source.faults"));
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("unplug@soon"));
  EXPECT_THAT(gyrod->stdout_text(), ::testing::Not(HasSubstr("FRAME")));

  const std::string camera = dir_ / "camera.toml";
  std::ofstream(camera) << "[source]\nuri = \"v4l2:/dev/video0\"\nfaults = \"unplug@100:0.5\"\n";
  auto check = spawn(kShipped, {"--check-config", camera}, "check");
  EXPECT_EQ(check->wait(30s), 2);
  EXPECT_THAT(check->stderr_text(), HasSubstr("source.faults"));
}

}  // namespace
}  // namespace gyrod::daemon
