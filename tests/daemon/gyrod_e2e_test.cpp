// gyrod end to end, as real processes: gyrod linked with the TEST FAKE pipeline, driven
// over its real socket, its stdout, signals, sd_notify and its journal (the daemon
// around the pipeline), and the shipped gyrod's --check-config. The shipped gyrod's
// measurements are tested in gyrod_replay_e2e_test.cpp.
#include <fstream>
#include <optional>
#include <set>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>

#include "capture/unique_fd.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/output_text.hpp"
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

const std::string kFake = GYROD_TEST_FAKE_BIN;
const std::string kShipped = GYROD_BIN;
const std::string kExample = std::string(GYROD_SOURCE_DIR) + "/config/gyrod.toml";

class GyrodE2E : public ::testing::Test {
 protected:
  // A config whose socket and journal live in the test's directory.
  std::string write_config(const std::string& extra = "") {
    const std::string path = dir_ / "gyrod.toml";
    std::ofstream(path) << "[socket]\npath = \"" << socket_path() << "\"\n[journal]\ndirectory = \"" << (dir_ / "state")
                        << "\"\nfsync_interval_s = 0.2\n"
                        << extra;
    return path;
  }
  std::string socket_path() const { return dir_ / "run/gyrod.sock"; }
  std::unique_ptr<ChildProcess> spawn(const std::vector<std::string>& args, const std::string& fake,
                                      std::map<std::string, std::string> env = {}, const std::string& name = "gyrod") {
    env["GYROD_FAKE"] = fake;
    env["GYROD_FAKE_LEDS"] = dir_ / "leds";
    env.emplace("NOTIFY_SOCKET", "");
    return std::make_unique<ChildProcess>(kFake, args, env, dir_ / name);
  }
  TempDir dir_;
};

TEST_F(GyrodE2E, CheckConfig) {
  ChildProcess good(kShipped, {"--check-config", kExample}, {}, dir_ / "good");
  EXPECT_EQ(good.wait(60s), 0);
  EXPECT_THAT(good.stdout_text(), HasSubstr(": ok"));
  const std::string bad = dir_ / "bad.toml";
  std::ofstream(bad) << "[socket]\nmode = 0o666\n[sim]\nspeed = \"warp\"\n";
  ChildProcess rejected(kShipped, {"--check-config", bad}, {}, dir_ / "bad");
  EXPECT_EQ(rejected.wait(60s), 2);
  EXPECT_THAT(rejected.stderr_text(), HasSubstr(bad + ":2:8: socket.mode"));
  EXPECT_THAT(rejected.stderr_text(), HasSubstr(bad + ":4:9: sim.speed"));
  ChildProcess usage(kShipped, {"--speed", "warp"}, {}, dir_ / "usage");
  EXPECT_EQ(usage.wait(60s), 2);
  EXPECT_THAT(usage.stderr_text(), HasSubstr("speed 'warp' is not a pacing"));
}

// The acceptance checks' command line, with the fake pipeline behind it.
TEST_F(GyrodE2E, StdoutModeStreamsFramesAndEndsWithASummary) {
  const std::string config = write_config("[measurement]\nautostart = false\n");  // a stream starts one anyway
  auto gyrod = spawn({"--config", config, "--replay", dir_.path(), "--speed", "max", "--stdout"},
                     "fps=0,frames=300,lose_every=50,no_pointer_every=40");
  ASSERT_EQ(gyrod->wait(120s), 0) << gyrod->stderr_text();
  const auto out = parse_ndjson(gyrod->stdout_text());
  ASSERT_GE(out.size(), 303u);
  EXPECT_EQ(out.front().at("class"), "VERSION");
  EXPECT_EQ(out.back().at("class"), "SUMMARY");
  std::vector<json> frames;
  for (const auto& r : out) {
    if (r.at("class") == "FRAME") frames.push_back(r);
  }
  ASSERT_EQ(frames.size(), 300u);
  EXPECT_EQ(frames.front().at("t"), 0.0);
  double last_t = -1;
  std::int64_t last_seq = -1;
  for (const auto& f : frames) {
    EXPECT_GT(f.at("t").get<double>(), last_t);
    EXPECT_GT(f.at("seq").get<std::int64_t>(), last_seq);
    last_t = f.at("t").get<double>();
    last_seq = f.at("seq").get<std::int64_t>();
    EXPECT_TRUE(f.contains("state"));
    for (const auto& [key, value] : f.items()) EXPECT_FALSE(value.is_null()) << key;
    if (!f.contains("reason")) {
      EXPECT_TRUE(f.at("position").is_number());
      EXPECT_TRUE(f.at("position_px").is_number());
    } else {
      EXPECT_FALSE(f.contains("position"));
    }
  }
  const json& summary = out.back();
  EXPECT_EQ(summary.at("frames"), 300);
  EXPECT_EQ(summary.at("frames_lost"), 6);  // every 50th sequence number skipped
  EXPECT_EQ(summary.at("end"), "end-of-stream");
  EXPECT_EQ(summary.at("mean"), frames.back().at("mean"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "state/journal")) << "--stdout journals only with --journal";
}

TEST_F(GyrodE2E, ClientsStartStopListAndExportOverTheSocket) {
  const std::string config = write_config("[measurement]\nautostart = false\n[site]\nlatitude_deg = 50.92\n");
  auto gyrod = spawn({"--config", config}, "fps=250");
  TestClient c(socket_path());
  EXPECT_EQ(c.read()->at("class"), "VERSION");
  struct stat st {};
  ASSERT_EQ(::stat(socket_path().c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777u, 0660u);
  EXPECT_EQ(c.request(R"({"class":"STATUS"})", "STATUS").at("state"), "idle");
  c.request(R"({"class":"WATCH","decimate":5})", "WATCH");
  const json idle_frame = *c.read_until("FRAME");
  EXPECT_FALSE(idle_frame.contains("t")) << "t before any measurement";
  EXPECT_EQ(idle_frame.at("state"), "idle");

  const json started = c.request(R"({"class":"START","kind":"tape-zero","alpha_s":307.2,"tag":"s"})", "MEASUREMENT");
  EXPECT_EQ(started.at("tag"), "s");
  const std::string id = started.at("id");
  EXPECT_THAT(c.request(R"({"class":"START","kind":"gyro"})", "ERROR").at("message").get<std::string>(),
              HasSubstr("is running; STOP it first"));
  json frame;
  for (int i = 0; i < 200; ++i) {
    frame = *c.read_until("FRAME");
    if (frame.value("state", "") == "estimating" || frame.value("state", "") == "converged") break;
  }
  EXPECT_EQ(frame.at("measurement"), id);
  EXPECT_TRUE(frame.at("mean").is_number());
  const json summary = c.request(R"({"class":"STOP","note":"done","tag":"x"})", "SUMMARY");
  EXPECT_EQ(summary.at("tag"), "x");
  EXPECT_EQ(summary.at("id"), id);
  EXPECT_EQ(summary.at("note"), "done");
  EXPECT_EQ(summary.at("end"), "stopped");
  // The fit leaves acquiring only after 33 samples (docs/fitter.md), and it was estimating.
  EXPECT_GE(summary.at("frames").get<int>(), 33);

  const json results = c.request(R"({"class":"RESULTS"})", "RESULTS");
  ASSERT_EQ(results.at("results").size(), 1u);
  EXPECT_EQ(results.at("results")[0].at("mean"), summary.at("mean"));
  c.request(R"({"class":"ANNOTATE","id":")" + id + R"(","note":"checked"})", "MEASUREMENT");
  // Stopped while still estimating: the export passes it over unless it is named.
  EXPECT_FALSE(c.request(R"({"class":"EXPORT"})", "EXPORT").at("set").contains("t_m"));
  const json exported = c.request(R"({"class":"EXPORT","tape_zero":")" + id + R"("})", "EXPORT");
  ASSERT_TRUE(exported.at("set").contains("t_m")) << exported.dump();
  EXPECT_EQ(exported.at("set").at("t_m").at("value"), summary.at("mean"));
  EXPECT_EQ(exported.at("set").at("latitude_deg"), 50.92);
  EXPECT_EQ(exported.at("set").at("scale_sign"), 1);

  gyrod->signal(SIGTERM);
  EXPECT_EQ(gyrod->wait(60s), 0) << gyrod->stderr_text();
  EXPECT_NE(::stat(socket_path().c_str(), &st), 0) << "the socket outlived gyrod";
  EXPECT_EQ(last_line(read_file(dir_ / "leds")), "heartbeat=0 pointer=0 converged=0 fault=0");
  // The journal holds the result, with the annotation.
  const std::string journal = read_file(dir_ / ("state/journal/" + id + ".ndjson"));
  EXPECT_THAT(journal, HasSubstr("\"class\":\"SUMMARY\""));
  EXPECT_THAT(journal, HasSubstr("\"note\":\"checked\""));
}

TEST_F(GyrodE2E, SigtermEndsTheMeasurementCleanly) {
  const std::string config = write_config();
  auto gyrod = spawn({"--config", config}, "fps=200");
  TestClient c(socket_path());
  c.request(R"({"class":"WATCH"})", "WATCH");
  ASSERT_TRUE(c.read_until("FRAME"));
  gyrod->signal(SIGTERM);
  const auto summary = c.read_until("SUMMARY", 60000ms);
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->at("end"), "shutdown");
  EXPECT_FALSE(c.read(5000ms));
  EXPECT_TRUE(c.eof());
  EXPECT_EQ(gyrod->wait(60s), 0);
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("signal 15: stopping"));
  EXPECT_EQ(last_line(read_file(dir_ / "leds")), "heartbeat=0 pointer=0 converged=0 fault=0");
}

TEST_F(GyrodE2E, SigkillMidMeasurementAndRestartRecoversTheJournal) {
  const std::string config = write_config();
  std::int64_t synced_seq = -1;
  {
    auto gyrod = spawn({"--config", config}, "fps=200", {}, "first");
    TestClient c(socket_path());
    c.request(R"({"class":"WATCH"})", "WATCH");
    for (int i = 0; i < 200; ++i) synced_seq = c.read_until("FRAME")->at("seq");
    // journal.fsync_interval_s = 0.2: a second later, all that is certainly on disk.
    std::this_thread::sleep_for(1000ms);
    gyrod->signal(SIGKILL);
    EXPECT_EQ(gyrod->wait(60s), 128 + SIGKILL);
  }
  auto again = spawn({"--config", config}, "fps=200", {}, "second");
  TestClient c(socket_path());
  const json status = c.request(R"({"class":"STATUS"})", "STATUS");
  EXPECT_EQ(status.at("recovered"), 1);
  const json results = c.request(R"({"class":"RESULTS"})", "RESULTS");
  ASSERT_EQ(results.at("results").size(), 1u);
  const json& r = results.at("results")[0];
  EXPECT_EQ(r.at("end"), "recovered");
  EXPECT_GE(r.at("frames").get<std::int64_t>(), synced_seq + 1) << "lost frames that were synced";
  EXPECT_TRUE(r.at("mean").is_number()) << "the running fit of the last sync point";
  EXPECT_THAT(again->stderr_text(), HasSubstr("recovered measurement " + r.at("id").get<std::string>()));
  again->signal(SIGTERM);
  EXPECT_EQ(again->wait(60s), 0);
}

// The pipeline never waits for a client: with one client stuck, 49 others get every
// frame and the pipeline runs on far past what the stuck client's buffers hold.
TEST_F(GyrodE2E, FiftyClientsOneStuck) {
  const std::string config = write_config();
  auto gyrod = spawn({"--config", config}, "fps=400");
  std::vector<std::unique_ptr<TestClient>> clients;
  for (int i = 0; i < 50; ++i) {
    clients.push_back(std::make_unique<TestClient>(socket_path()));
    clients.back()->send_line(R"({"class":"WATCH"})");
  }
  for (int i = 0; i < 49; ++i) ASSERT_TRUE(clients[static_cast<std::size_t>(i)]->read_until("WATCH"));
  std::vector<std::int64_t> next(49, -1);
  bool in_order = true;
  TestClient status_client(socket_path());
  std::int64_t frames = 0;
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  // The stuck client's buffers (64 KiB here, ~200 KiB in the kernel) hold ~900 frames.
  while (frames < 2500 && std::chrono::steady_clock::now() < deadline) {
    for (std::size_t i = 0; i < 49; ++i) {
      clients[i]->pump([&, i](const std::string& line) {
        const auto at = line.find("\"seq\":");
        if (line.find("\"class\":\"FRAME\"") == std::string::npos || at == std::string::npos) return;
        const std::int64_t seq = std::stoll(line.substr(at + 6));
        if (next[i] >= 0 && seq != next[i]) in_order = false;
        next[i] = seq + 1;
      });
    }
    frames = status_client.request(R"({"class":"STATUS"})", "STATUS").at("frames");
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_GE(frames, 2500) << "the pipeline stalled behind the stuck client";
  // A reading client misses a frame only if the socket thread itself fell behind (on
  // a slow, sanitised build), and then STATUS counts it in "dropped".
  const std::int64_t dropped = status_client.request(R"({"class":"STATUS"})", "STATUS").at("dropped");
  if (dropped == 0) {
    EXPECT_TRUE(in_order) << "a reading client lost frames the socket thread did not drop";
  }
  for (std::size_t i = 0; i < 49; ++i) EXPECT_GT(next[i], 2000) << i;
  gyrod->signal(SIGTERM);
  EXPECT_EQ(gyrod->wait(60s), 0);
}

TEST_F(GyrodE2E, CameraUnplugAndReplugMidMeasurement) {
  const std::string config = write_config();
  auto gyrod = spawn({"--config", config}, "fps=100,unplug_at=1.0,unplug_for=1.5");
  TestClient c(socket_path());
  c.request(R"({"class":"WATCH"})", "WATCH");
  const std::string id = c.read_until("FRAME")->at("measurement");
  bool saw_waiting = false;
  const auto deadline = std::chrono::steady_clock::now() + 6s;
  TestClient status_client(socket_path());
  while (!saw_waiting && std::chrono::steady_clock::now() < deadline) {
    saw_waiting = status_client.request(R"({"class":"STATUS"})", "STATUS").at("source_state") == "waiting";
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(saw_waiting);
  std::this_thread::sleep_for(2000ms);  // the camera is back
  const json status = status_client.request(R"({"class":"STATUS"})", "STATUS");
  EXPECT_EQ(status.at("source_state"), "streaming");
  EXPECT_EQ(status.at("measurement"), id) << "the measurement did not survive the unplug";
  const std::string leds = read_file(dir_ / "leds");
  EXPECT_THAT(leds, HasSubstr("fault=1")) << "the fault LED never lit while the camera was away";
  EXPECT_THAT(last_line(leds), HasSubstr("fault=0"));
  gyrod->signal(SIGTERM);
  EXPECT_EQ(gyrod->wait(60s), 0);
}

// sd_notify: READY, STATUS and WATCHDOG pings, which stop when processing wedges.
TEST_F(GyrodE2E, WatchdogIsFedOnlyWhileProcessingAdvances) {
  const std::string notify_path = dir_ / "notify";
  capture::UniqueFd notify(::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, notify_path.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(notify.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  timeval timeout{0, 100000};
  ::setsockopt(notify.get(), SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);

  const std::string config = write_config();
  auto gyrod = spawn({"--config", config}, "fps=100,stall_at=150",
                     {{"NOTIFY_SOCKET", notify_path}, {"WATCHDOG_USEC", "400000"}});
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::pair<double, std::string>> messages;
  std::optional<double> ready_at;
  for (;;) {
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if ((ready_at && now > *ready_at + 4.0) || now > 30.0) break;
    char buffer[1024];
    const ssize_t n = ::recv(notify.get(), buffer, sizeof buffer, 0);
    if (n <= 0) continue;
    messages.emplace_back(now, std::string(buffer, static_cast<std::size_t>(n)));
    if (!ready_at && messages.back().second.find("READY=1") != std::string::npos) ready_at = now;
  }
  ASSERT_TRUE(ready_at) << "no READY=1";
  EXPECT_THAT(messages.front().second, HasSubstr("READY=1"));
  EXPECT_THAT(messages.front().second, HasSubstr("STATUS="));
  double last_ping = -1;
  int pings = 0;
  for (const auto& [t, m] : messages) {
    if (m == "WATCHDOG=1") {
      last_ping = t - *ready_at;
      ++pings;
    }
  }
  // Frames stop 1.5 s after the start; pings (every 0.2 s until then) stop within a
  // couple of check periods, and none comes in the 1.5 s after that.
  EXPECT_GE(pings, 4);
  EXPECT_GT(last_ping, 1.0);
  EXPECT_LT(last_ping, 2.5);
  gyrod->signal(SIGKILL);  // wedged: SIGTERM cannot finish (systemd would SIGABRT it)
  (void)gyrod->wait(60s);
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("watchdog: processing did not advance"));
}

}  // namespace
}  // namespace gyrod::daemon
