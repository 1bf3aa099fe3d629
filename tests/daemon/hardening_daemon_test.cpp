// Hardening, the daemon attacked as a hostile local client would: gyrod (with the TEST
// FAKE pipeline, so only the daemon is under test) over its real socket, its journal
// on a filesystem that fills up, its state directory. Each test failed on the main
// branch before the fix; the comment says how.
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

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
using testing::parse_ndjson;
using testing::read_file;
using testing::TempDir;
using testing::TestClient;
namespace fs = std::filesystem;

const std::string kFake = GYROD_TEST_FAKE_BIN;

class Hardening : public ::testing::Test {
 protected:
  std::string write_config(const std::string& state, const std::string& extra_socket = "",
                           const std::string& extra = "") {
    const std::string path = dir_ / "gyrod.toml";
    std::ofstream(path) << "[socket]\npath = \"" << socket_path() << "\"\n"
                        << extra_socket << "[journal]\ndirectory = \"" << state << "\"\nfsync_interval_s = 0.1\n"
                        << "[measurement]\nautostart = false\n"
                        << extra;
    return path;
  }
  std::string socket_path() const { return dir_ / "run/gyrod.sock"; }
  std::unique_ptr<ChildProcess> spawn(const std::string& config, const std::string& fake,
                                      const std::string& name = "gyrod") {
    return std::make_unique<ChildProcess>(
        kFake, std::vector<std::string>{"--config", config},
        std::map<std::string, std::string>{
            {"GYROD_FAKE", fake}, {"GYROD_FAKE_LEDS", dir_ / "leds"}, {"NOTIFY_SOCKET", ""}},
        dir_ / name);
  }
  static void stop(ChildProcess& gyrod) {
    gyrod.signal(SIGTERM);
    EXPECT_EQ(gyrod.wait(60s), 0) << gyrod.stderr_text();
  }
  TempDir dir_;
};

bool every_line_complete_and_valid(const std::string& text, std::string& bad) {
  if (!text.empty() && text.back() != '\n') {
    bad = text.substr(text.rfind('\n') + 1);
    return false;
  }
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = text.find('\n', begin);
    if (!json::accept(text.substr(begin, end - begin))) {
      bad = text.substr(begin, std::min<std::size_t>(end - begin, 200));
      return false;
    }
    begin = end + 1;
  }
  return true;
}

// Before: 6 x START/STOP in one write gave ids -gyro, -2, -3, -2, -3, -2 (new_id()
// looked for journal files the journal thread had not created yet); the journal logged
// "File exists" and STATUS stayed "journal":"failing" for good.
TEST_F(Hardening, MeasurementIdsNeverCollide) {
  const std::string config = write_config(dir_ / "state");
  auto gyrod = spawn(config, "fps=500");
  TestClient c(socket_path());
  (void)c.read();
  std::string burst;
  for (int i = 0; i < 6; ++i) burst += "{\"class\":\"START\",\"kind\":\"gyro\"}\n{\"class\":\"STOP\"}\n";
  c.send_raw(burst);
  std::set<std::string> ids;
  for (int i = 0; i < 6; ++i) {
    const auto summary = c.read_until("SUMMARY");
    ASSERT_TRUE(summary) << "summary " << i;
    ids.insert(summary->at("id").get<std::string>());
  }
  EXPECT_EQ(ids.size(), 6u) << "ids collided";
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(c.request(R"({"class":"STATUS"})", "STATUS").at("journal"), "ok");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "state/journal")) files += e.path().extension() == ".ndjson";
  EXPECT_EQ(files, 6);
  EXPECT_THAT(gyrod->stderr_text(), ::testing::Not(HasSubstr("File exists")));
  stop(*gyrod);
}

// Before: with socket.max_line_bytes raised, a START whose alpha_s was 50,000 nested
// arrays killed gyrod (SIGSEGV in the recursive dump() of the ERROR's echo).
TEST_F(Hardening, ADeepRequestGetsAnErrorAndGyrodLives) {
  const std::string config = write_config(dir_ / "state", "max_line_bytes = 65536\n");
  auto gyrod = spawn(config, "fps=100");
  TestClient c(socket_path());
  (void)c.read();
  c.send_line(R"({"class":"START","kind":"gyro","alpha_s":)" + std::string(30000, '[') + std::string(30000, ']') + "}");
  const json error =
      c.request(R"({"class":"RESULTS","last":)" + std::string(1000, '[') + "1" + std::string(1000, ']') + "}", "ERROR");
  EXPECT_LT(error.dump().size(), 300u);
  EXPECT_EQ(c.request(R"({"class":"STATUS"})", "STATUS").at("state"), "idle");
  stop(*gyrod);
}

// Before: idle connections held every client slot for ever.
TEST_F(Hardening, IdleConnectionsDoNotHoldTheClientSlots) {
  const std::string config = write_config(dir_ / "state", "max_clients = 4\nidle_timeout_s = 0.5\n");
  auto gyrod = spawn(config, "fps=100");
  std::vector<std::unique_ptr<TestClient>> idle;
  for (int i = 0; i < 4; ++i) {
    idle.push_back(std::make_unique<TestClient>(socket_path()));
    ASSERT_EQ(idle.back()->read()->at("class"), "VERSION");
  }
  std::this_thread::sleep_for(1500ms);
  TestClient late(socket_path());
  EXPECT_EQ(late.read()->at("class"), "VERSION") << "the slots are still held";
  for (auto& c : idle) {
    const auto bye = c->read(5s);
    ASSERT_TRUE(bye);
    EXPECT_THAT(bye->at("message").get<std::string>(), HasSubstr("idle"));
  }
  stop(*gyrod);
}

// Before: a 0777 state directory was accepted and a symlinked journal/ was followed
// (recordings/ and snapshots/: hardening_inputs_test.cpp, with the shipped pipeline).
TEST_F(Hardening, TheStateDirectoryIsCheckedAndLinksAreNotFollowed) {
  const std::string open_state = dir_ / "open-state";
  fs::create_directory(open_state);
  ::chmod(open_state.c_str(), 0777);
  auto refused = spawn(write_config(open_state), "fps=100", "refused");
  ASSERT_EQ(refused->wait(60s), 2);
  EXPECT_THAT(refused->stderr_text(), HasSubstr(open_state + " has mode 0777"));

  const std::string state = dir_ / "state";
  fs::create_directory(state);
  ::chmod(state.c_str(), 0750);
  fs::create_directory(dir_ / "elsewhere");
  fs::create_directory_symlink(dir_ / "elsewhere", state + "/journal");
  auto linked = spawn(write_config(state), "fps=100", "linked");
  ASSERT_EQ(linked->wait(60s), 2);
  EXPECT_THAT(linked->stderr_text(), HasSubstr(state + "/journal is not a directory (a symlink"));
  EXPECT_TRUE(fs::is_empty(dir_ / "elsewhere"));
}

// A tmpfs of `bytes` at `dir` (mode 0700, so it passes the state-directory check);
// unmounted on destruction. Needs CAP_SYS_ADMIN: tests skip without it.
class SmallFilesystem {
 public:
  SmallFilesystem(const std::string& dir, std::size_t bytes) : dir_(dir) {
    fs::create_directories(dir);
    const std::string options = "size=" + std::to_string(bytes) + ",mode=0700";
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
  }
  ~SmallFilesystem() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  SmallFilesystem(const SmallFilesystem&) = delete;
  SmallFilesystem& operator=(const SmallFilesystem&) = delete;
  [[nodiscard]] bool mounted() const { return mounted_; }
  /// Writes `path` until the filesystem is full.
  static void fill(const std::string& path) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    ASSERT_GE(fd, 0);
    const std::string chunk(4096, 'f');
    while (::write(fd, chunk.data(), chunk.size()) > 0) {
    }
    const std::string byte(1, 'f');
    while (::write(fd, byte.data(), 1) > 0) {
    }
    ::close(fd);
  }

 private:
  std::string dir_;
  bool mounted_ = false;
};

// Before: a measurement running while the state filesystem filled up tore the journal
// ("position":5.6{"class":"SAMPLE",... on one line); STATUS stayed "failing"; after
// space returned and a restart, recovery cut the file at the tear and the stopped
// measurement came back as "recovered" with a fraction of its frames.
TEST_F(Hardening, AFullDiskTearsNothingLosesNothingAndTheStatusRecovers) {
  const std::string state = dir_ / "state";
  SmallFilesystem disk(state, 4 << 20);
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs CAP_SYS_ADMIN)";
  const std::string config = write_config(state);
  std::string id;
  std::int64_t frames = 0;
  {
    auto gyrod = spawn(config, "fps=500");
    TestClient c(socket_path());
    (void)c.read();
    id = c.request(R"({"class":"START","kind":"gyro"})", "MEASUREMENT").at("id");
    std::this_thread::sleep_for(500ms);
    SmallFilesystem::fill(state + "/filler");
    json status;
    for (int i = 0; i < 100; ++i) {
      std::this_thread::sleep_for(50ms);
      status = c.request(R"({"class":"STATUS"})", "STATUS");
      if (status.at("journal") == "failing") break;
    }
    EXPECT_EQ(status.at("journal"), "failing") << "a full disk is not reported";
    std::this_thread::sleep_for(1000ms);  // frames keep coming while the disk is full
    std::string bad;
    EXPECT_TRUE(every_line_complete_and_valid(read_file(state + "/journal/" + id + ".ndjson"), bad))
        << "torn while full: " << bad;
    fs::remove(state + "/filler");
    for (int i = 0; i < 100; ++i) {
      std::this_thread::sleep_for(50ms);
      status = c.request(R"({"class":"STATUS"})", "STATUS");
      if (status.at("journal") == "ok") break;
    }
    EXPECT_EQ(status.at("journal"), "ok") << "STATUS stays failing after space returned";
    const json summary = c.request(R"({"class":"STOP"})", "SUMMARY");
    frames = summary.at("frames");
    EXPECT_GT(frames, 500);
    stop(*gyrod);
  }
  const std::string text = read_file(state + "/journal/" + id + ".ndjson");
  std::string bad;
  EXPECT_TRUE(every_line_complete_and_valid(text, bad)) << "torn: " << bad;
  std::int64_t samples = 0;
  std::int64_t last_seq = -1;
  bool in_order = true;
  for (const auto& r : parse_ndjson(text)) {
    if (r.at("class") != "SAMPLE") continue;
    ++samples;
    in_order = in_order && r.at("seq").get<std::int64_t>() > last_seq;
    last_seq = r.at("seq");
  }
  EXPECT_EQ(samples, frames) << "samples lost while the disk was full";
  EXPECT_TRUE(in_order);
  EXPECT_THAT(text, HasSubstr("\"class\":\"SUSPENDED\""));
  // A restart reads the measurement back as it ended: stopped, with all its frames.
  auto again = spawn(config, "fps=100", "again");
  TestClient c(socket_path());
  (void)c.read();
  const json results = c.request(R"({"class":"RESULTS"})", "RESULTS");
  ASSERT_EQ(results.at("results").size(), 1u);
  EXPECT_EQ(results.at("results")[0].at("end"), "stopped");
  EXPECT_EQ(results.at("results")[0].at("frames"), frames);
  EXPECT_EQ(c.request(R"({"class":"STATUS"})", "STATUS").at("recovered"), 0);
  stop(*again);
}

// Before: 20,000 ANNOTATEs of 1 kB on a finished result while another measurement ran:
// 302 of its 5,573 samples reached the journal, the old result's file grew 10.8 MB; no
// ERROR, nothing logged.
TEST_F(Hardening, AnAnnotateFloodIsBoundedAndStarvesNothing) {
  const std::string config = write_config(dir_ / "state", "max_requests_per_s = 200\n");
  auto gyrod = spawn(config, "fps=250");
  TestClient c(socket_path());
  (void)c.read();
  const std::string old = c.request(R"({"class":"START","kind":"gyro"})", "MEASUREMENT").at("id");
  c.request(R"({"class":"STOP"})", "SUMMARY");
  const std::string now = c.request(R"({"class":"START","kind":"gyro"})", "MEASUREMENT").at("id");
  TestClient flood(socket_path());
  (void)flood.read();
  const std::string line = R"({"class":"ANNOTATE","id":")" + old + R"(","note":")" + std::string(1000, 'n') + "\"}\n";
  int errors = 0;
  std::set<std::string> reasons;
  for (int round = 0; round < 40; ++round) {
    std::string burst;
    for (int i = 0; i < 500; ++i) burst += line;
    flood.send_raw(burst);
    flood.pump([&](const std::string& reply) {
      const json j = json::parse(reply);
      if (j.at("class") != "ERROR") return;
      ++errors;
      reasons.insert(j.at("message").get<std::string>().substr(0, 30));
    });
    std::this_thread::sleep_for(25ms);
  }
  EXPECT_GT(errors, 0) << "nothing said no";
  const json summary = c.request(R"({"class":"STOP"})", "SUMMARY");
  std::this_thread::sleep_for(500ms);
  std::int64_t samples = 0;
  for (const auto& r : parse_ndjson(read_file(dir_ / ("state/journal/" + now + ".ndjson")))) {
    samples += r.at("class") == "SAMPLE";
  }
  EXPECT_EQ(samples, summary.at("frames")) << "the running measurement's samples were starved";
  // At most kMaxAnnotationsPerResult META lines, each with the note twice ("note" and
  // "notes" with its time): about 2.1 kB each.
  EXPECT_LT(fs::file_size(dir_ / ("state/journal/" + old + ".ndjson")), 250000u) << "the old result's file grew";
  EXPECT_THAT(gyrod->stderr_text(), HasSubstr("requests per second"));
  stop(*gyrod);
}

}  // namespace
}  // namespace gyrod::daemon
