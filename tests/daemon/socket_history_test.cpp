// HISTORY and JOURNAL through the socket server, with the test playing the processing
// thread: a client that connects late gets the swing so far and the current fitted
// curve; a result's journal comes back in parts, byte for byte.
#include <cmath>
#include <fstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "daemon/socket_server.hpp"
#include "tests/daemon/temp_dir.hpp"
#include "tests/daemon/test_client.hpp"
#include "tests/support/counting_allocator.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using ::testing::HasSubstr;
using testing::TempDir;
using testing::TestClient;

class SocketHistoryTest : public ::testing::Test {
 protected:
  void start(std::vector<SummaryRecord> results = {}) {
    config::SocketConfig socket;
    socket.path = dir_ / "gyrod.sock";
    SocketServerSettings settings{socket, SiteInfo{50.9, 1, 0.001}, "sim"};
    settings.journal_directory = dir_.path();
    server_ = std::make_unique<SocketServer>(settings, events_, commands_, stats_, std::move(results));
    thread_ = std::thread([this] { server_->run(300ms); });
  }
  void TearDown() override {
    if (thread_.joinable()) {
      server_->request_stop();
      thread_.join();
    }
  }
  void publish(PublishEvent e) {
    gyrod::testing::UncountedThreadScope uncounted;
    while (!events_.try_push(std::move(e))) std::this_thread::sleep_for(100us);
  }
  static MeasurementInfo info(const std::string& id) {
    MeasurementInfo i;
    i.id = MeasurementId(id);
    i.kind = MeasurementKind::gyro;
    i.started_utc = "2026-12-13T18:42:37Z";
    return i;
  }

  TempDir dir_;
  Handoff<PublishEvent> events_{1 << 16};
  Handoff<Command> commands_{64};
  DaemonStats stats_;
  std::unique_ptr<SocketServer> server_;
  std::thread thread_;
};

TEST_F(SocketHistoryTest, ALateClientGetsTheSwingSoFarAndTheFittedCurve) {
  start();
  const MeasurementInfo m = info("20261213-184237-gyro");
  publish(MeasurementStarted{m, 0, ""});
  FitCurve curve;
  curve.valid = true;
  curve.mean_incr = 0.08;
  curve.amplitude_incr = 6.0;
  curve.damping_per_s = -1e-5;
  curve.omega_rad_s = 0.0138;
  curve.phase_rad = 0.3;
  constexpr int kFrames = 25 * 600;  // 10 min at 25 fps
  for (int i = 0; i < kFrames; ++i) {
    FrameRecord f;
    f.seq = i;
    f.t_s = i * 0.04;
    f.position_incr = curve.main_at(*f.t_s) + 0.01 * std::sin(i * 1.7);
    f.measurement = m.id;
    f.fit.state = FitState::estimating;
    f.curve = curve;
    publish(FrameEvent{f});
  }
  TestClient c(dir_ / "gyrod.sock");
  std::optional<json> h;
  for (int tries = 0; tries < 50; ++tries) {  // until the server has taken every frame
    c.send_line(R"({"class":"HISTORY","points":300,"tag":"h"})");
    h = c.read_until("HISTORY");
    ASSERT_TRUE(h);
    if (h->at("samples") == kFrames) break;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(h->at("tag"), "h");
  EXPECT_EQ(h->at("id"), "20261213-184237-gyro");
  EXPECT_EQ(h->at("running"), true);
  EXPECT_EQ(h->at("state"), "estimating");
  const auto& t = h->at("t");
  ASSERT_GT(t.size(), 150U);
  ASSERT_LE(t.size(), 300U);
  EXPECT_LT(t.front().get<double>(), 10.0);  // from the start ...
  EXPECT_GT(t.back().get<double>(), 590.0);  // ... to now: the whole swing
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ti = t[i].get<double>();
    EXPECT_NEAR(h->at("fit")[i].get<double>(), curve.main_at(ti), 2e-5);
    EXPECT_LE(h->at("min")[i].get<double>(), h->at("position")[i].get<double>());
    EXPECT_GE(h->at("max")[i].get<double>(), h->at("position")[i].get<double>());
    EXPECT_NEAR(h->at("position")[i].get<double>(), curve.main_at(ti), 0.35);  // a bin spans a few s of swing
  }
  EXPECT_DOUBLE_EQ(h->at("model").at("omega").get<double>(), 0.0138);
  c.send_line(R"({"class":"HISTORY","points":0})");
  EXPECT_THAT(c.read_until("ERROR")->at("message").get<std::string>(), HasSubstr("\"points\""));
}

TEST_F(SocketHistoryTest, FramesCostTheServerNoAllocationForTheHistory) {
  start();
  publish(MeasurementStarted{info("20261213-184237-gyro"), 0, ""});
  TestClient c(dir_ / "gyrod.sock");
  c.send_line(R"({"class":"STATUS"})");
  ASSERT_TRUE(c.read_until("STATUS"));
  FrameRecord f;
  f.measurement = MeasurementId("20261213-184237-gyro");
  // Warm-up: the first frames grow the server's buffers.
  for (int i = 0; i < 100; ++i) {
    f.t_s = i * 0.04;
    f.position_incr = std::sin(i * 0.01);
    publish(FrameEvent{f});
  }
  std::this_thread::sleep_for(200ms);
  const auto before = gyrod::testing::allocation_count();
  for (int i = 100; i < 20000; ++i) {
    f.t_s = i * 0.04;
    f.position_incr = std::sin(i * 0.01);
    publish(FrameEvent{f});
  }
  for (int tries = 0; tries < 100 && events_.size_approx() > 0; ++tries) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(gyrod::testing::allocation_count(), before);
}

TEST_F(SocketHistoryTest, AJournalComesBackInPartsByteForByte) {
  const std::string id = "20261213-184237-gyro";
  std::string contents;
  for (int i = 0; i < 3000; ++i) {
    contents += json{{"class", "SAMPLE"},
                     {"seq", i},
                     {"t", i * 0.04},
                     {"position", std::sin(i * 0.01)},
                     {"note", "a \"quoted\" text"}}
                    .dump() +
                "\n";
  }
  std::ofstream(dir_ / (id + ".ndjson")) << contents << "{\"class\":\"SAMPLE\",\"seq\":";  // a torn last line
  SummaryRecord result;
  result.info = info(id);
  start({result});
  TestClient c(dir_ / "gyrod.sock");
  std::string back;
  std::int64_t offset = 0;
  int parts = 0;
  for (;;) {
    c.send_line(json{{"class", "JOURNAL"}, {"id", id}, {"offset", offset}, {"tag", "j"}}.dump());
    const auto part = c.read_until("JOURNAL");
    ASSERT_TRUE(part);
    EXPECT_EQ(part->at("offset"), offset);
    back += part->at("data").get<std::string>();
    const std::int64_t next = part->at("next_offset");
    if (next == offset) break;  // nothing complete beyond: the torn line waits
    offset = next;
    ++parts;
  }
  EXPECT_GT(parts, 3);
  EXPECT_EQ(back, contents);
  c.send_line(R"({"class":"JOURNAL","id":"20990101-000000-gyro"})");
  EXPECT_THAT(c.read_until("ERROR")->at("message").get<std::string>(), HasSubstr("no measurement with id"));
  c.send_line(R"({"class":"JOURNAL","id":"../../etc/passwd"})");
  EXPECT_EQ(c.read_until("ERROR")->at("class"), "ERROR");
  c.send_line(R"({"class":"JOURNAL"})");
  EXPECT_THAT(c.read_until("ERROR")->at("message").get<std::string>(), HasSubstr("\"id\" is required"));
}

}  // namespace
}  // namespace gyrod::daemon
