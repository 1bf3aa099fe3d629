// The shipped gyrod on its built-in simulator with the simulated total station
// ([total_station] device = "sim"), driven over its real socket: STATUS says connected,
// a gyro measurement started without alpha_s gets it from the instrument (at START, then
// START and STOP together), TARGET reads z, a typed alpha_s wins, a tracking run gets
// its circle readings, and a TARGET on a tracking run is refused with the reason.
#include <fstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>

#include "daemon/total_station_link.hpp"
#include "tests/daemon/child_process.hpp"
#include "tests/daemon/temp_dir.hpp"
#include "tests/daemon/test_client.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::ChildProcess;
using ::testing::HasSubstr;
using testing::TempDir;
using testing::TestClient;

const std::string kShipped = GYROD_BIN;

/// The result `id` as RESULTS has it.
json result_of(TestClient& client, const std::string& id) {
  const json r = client.request(R"({"class":"RESULTS","id":")" + id + R"("})", "RESULTS");
  return r.contains("results") && !r["results"].empty() ? r["results"][0] : json::object();
}

/// Waits until the result `id` has `key` (readings come after the SUMMARY).
json result_with(TestClient& client, const std::string& id, const std::string& key) {
  json r;
  const auto end = std::chrono::steady_clock::now() + 15s;
  while (std::chrono::steady_clock::now() < end) {
    r = result_of(client, id);
    if (r.contains(key)) break;
    std::this_thread::sleep_for(100ms);
  }
  return r;
}

TEST(TotalStationE2E, ACompleteSessionWithoutTyping) {
  TempDir dir;
  const std::string socket = dir / "run/gyrod.sock";
  const std::string config = dir / "gyrod.toml";
  std::ofstream(config) << "[socket]\npath = \"" << socket << "\"\n[journal]\ndirectory = \"" << (dir / "state")
                        << "\"\n[measurement]\nautostart = false\n"
                        << "[total_station]\nenabled = true\ndevice = \"sim\"\nsetting_readings = 3\n"
                        << "tracking_rate_hz = 2\n";
  ChildProcess gyrod(kShipped, {"--config", config, "--speed", "realtime"}, {{"NOTIFY_SOCKET", ""}}, dir / "gyrod");
  TestClient client(socket);
  (void)client.read_until("VERSION");

  json status;
  for (int i = 0; i < 100; ++i) {
    status = client.request(R"({"class":"STATUS"})", "STATUS");
    if (status.value("total_station", "") == "connected") break;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_EQ(status.value("total_station", ""), "connected") << status.dump();
  EXPECT_EQ(status.value("total_station_instrument", ""), "TS30 364100");

  // A gyro measurement without alpha_s: read at START; TARGET reads z; STOP reads again.
  const json started = client.request(R"({"class":"START","kind":"gyro","tag":"s"})", "MEASUREMENT");
  const std::string id = started.value("id", "");
  ASSERT_FALSE(id.empty()) << started.dump();
  const json target = client.request(R"({"class":"TARGET","tag":"z"})", "MEASUREMENT", 20000ms);
  EXPECT_EQ(target.value("event", ""), "annotated") << target.dump();
  EXPECT_EQ(target.value("id", ""), id);
  ASSERT_TRUE(target.contains("z")) << target.dump();
  EXPECT_NEAR(target["z"].get<double>(), kSimulatedSettingGon, 0.002);
  EXPECT_GT(target.value("z_sigma", 0.0), 0.0);
  std::this_thread::sleep_for(1s);
  (void)client.request(R"({"class":"STOP","tag":"e"})", "SUMMARY", 30000ms);
  const json gyro = result_with(client, id, "alpha_s");
  ASSERT_TRUE(gyro.contains("alpha_s")) << gyro.dump();
  EXPECT_NEAR(gyro["alpha_s"].get<double>(), kSimulatedSettingGon, 4 * gyro.value("alpha_s_sigma", 0.0));
  EXPECT_GT(gyro.value("alpha_s_sigma", 0.0), 0.00015);  // at least the TS30's 0.5" spec

  // Typed values win: alpha_s at START, nothing read in its place at STOP.
  const json typed = client.request(R"({"class":"START","kind":"gyro","alpha_s":100.25,"tag":"t"})", "MEASUREMENT");
  const std::string typed_id = typed.value("id", "");
  std::this_thread::sleep_for(1s);
  (void)client.request(R"({"class":"STOP","tag":"e2"})", "SUMMARY", 30000ms);
  std::this_thread::sleep_for(1500ms);  // what a STOP reading would take
  const json kept = result_of(client, typed_id);
  EXPECT_DOUBLE_EQ(kept.value("alpha_s", 0.0), 100.25) << kept.dump();

  // A tracking run: the circle at 2 Hz, as READING would store it.
  const json tracking = client.request(R"({"class":"START","kind":"tracking","tag":"k"})", "MEASUREMENT");
  const std::string tracking_id = tracking.value("id", "");
  std::this_thread::sleep_for(3s);
  const json refused = client.request(R"({"class":"TARGET","id":")" + tracking_id + R"(","tag":"r"})", "ERROR");
  EXPECT_THAT(refused.value("message", ""), HasSubstr("z belongs to a gyro one"));
  (void)client.request(R"({"class":"STOP","tag":"e3"})", "SUMMARY", 30000ms);
  // RESULTS carries the readings fit (core/fit/readings_fit.hpp) of what was stored.
  const json run = result_with(client, tracking_id, "readings");
  ASSERT_TRUE(run.contains("readings")) << run.dump();
  EXPECT_GE(run["readings"].get<int>(), 4);  // ~6 in 3 s
  EXPECT_LE(run["readings"].get<int>(), 9);

  gyrod.signal(SIGTERM);
  EXPECT_EQ(gyrod.wait(30s), 0) << gyrod.stderr_text();
}

}  // namespace
}  // namespace gyrod::daemon
