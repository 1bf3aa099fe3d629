// The socket server over real Unix sockets, with the test playing the processing
// thread (it publishes events and takes commands).
#include "daemon/socket_server.hpp"

#include <random>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include "tests/daemon/temp_dir.hpp"
#include "tests/daemon/test_client.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using testing::TempDir;
using testing::TestClient;

class SocketServerTest : public ::testing::Test {
 protected:
  void start(config::SocketConfig socket = {}, std::vector<SummaryRecord> results = {},
             std::unordered_map<std::string, std::int64_t> annotations = {}) {
    socket.path = dir_ / "gyrod.sock";
    SocketServerSettings settings{socket, SiteInfo{50.9, 1, 0.001}, "sim"};
    settings.annotations = std::move(annotations);
    server_ = std::make_unique<SocketServer>(settings, events_, commands_, stats_, std::move(results));
    thread_ = std::thread([this] { server_->run(300ms); });
  }
  void stop() {
    if (thread_.joinable()) {
      server_->request_stop();
      thread_.join();
    }
    server_.reset();
  }
  void TearDown() override { stop(); }

  static FrameRecord frame(std::int64_t seq) {
    FrameRecord f;
    f.seq = seq;
    f.t_s = static_cast<double>(seq) * 0.04;
    f.position_incr = std::sin(static_cast<double>(seq) * 0.01);
    f.fit.state = FitState::acquiring;
    return f;
  }
  // Publishes like the processing thread does, but waits rather than drops when the
  // handoff is full, so the test knows exactly what was published.
  void publish(PublishEvent e) {
    while (!events_.try_push(std::move(e))) std::this_thread::sleep_for(100us);
  }
  std::string path() const { return dir_ / "gyrod.sock"; }

  TempDir dir_;
  Handoff<PublishEvent> events_{1024};
  Handoff<Command> commands_{64};
  DaemonStats stats_;
  std::unique_ptr<SocketServer> server_;
  std::thread thread_;
};

TEST_F(SocketServerTest, VersionComesFirstAndTheSocketHasItsMode) {
  start();
  TestClient c(path());
  const auto v = c.read();
  ASSERT_TRUE(v);
  EXPECT_EQ(v->at("class"), "VERSION");
  EXPECT_EQ(v->at("proto_major"), 1);
  struct stat st {};
  ASSERT_EQ(::stat(path().c_str(), &st), 0);
  EXPECT_TRUE(S_ISSOCK(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777u, 0660u);
  stop();
  EXPECT_NE(::stat(path().c_str(), &st), 0) << "the socket file outlived the server";
}

TEST_F(SocketServerTest, WatchersGetEveryFrameInOrderOrEveryNth) {
  start();
  TestClient all(path());
  TestClient tenth(path());
  TestClient idle(path());
  all.send_line(R"({"class":"WATCH"})");
  tenth.send_line(R"({"class":"WATCH","decimate":10,"tag":"w"})");
  ASSERT_EQ(all.read_until("WATCH")->at("enable"), true);
  const auto w = tenth.read_until("WATCH");
  EXPECT_EQ(w->at("decimate"), 10);
  EXPECT_EQ(w->at("tag"), "w");
  for (int i = 0; i < 100; ++i) publish(FrameEvent{frame(i)});
  for (int i = 0; i < 100; ++i) {
    const auto f = all.read_until("FRAME");
    ASSERT_TRUE(f) << i;
    EXPECT_EQ(f->at("seq"), i);
  }
  for (int i = 0; i < 100; i += 10) EXPECT_EQ(tenth.read_until("FRAME")->at("seq"), i);
  EXPECT_EQ(idle.read()->at("class"), "VERSION");
  EXPECT_FALSE(idle.read(200ms)) << "a client that did not WATCH got frames";
}

TEST_F(SocketServerTest, MalformedInputGetsAnErrorAndTheConnectionLives) {
  config::SocketConfig socket;
  socket.max_line_bytes = 256;
  start(socket);
  TestClient c(path());
  (void)c.read();
  c.send_line("this is not json");
  EXPECT_THAT(c.read_until("ERROR")->at("message").get<std::string>(), ::testing::HasSubstr("not a JSON object"));
  c.send_raw(std::string(1000, 'x'));
  c.send_line(std::string(1000, 'y'));
  EXPECT_THAT(c.read_until("ERROR")->at("message").get<std::string>(), ::testing::HasSubstr("longer than 256 bytes"));
  c.send_raw(std::string("\x00\xff\r\n", 4));
  EXPECT_EQ(c.read_until("ERROR")->at("class"), "ERROR");
  c.send_line(R"({"class":"STATUS","tag":"s"})");
  const auto status = c.read_until("STATUS");
  ASSERT_TRUE(status);
  EXPECT_EQ(status->at("source"), "sim");
  EXPECT_EQ(status->at("state"), "idle");
  EXPECT_EQ(status->at("clients"), 1);
}

TEST_F(SocketServerTest, StartAndStopGoToTheProcessingThreadAndTheRequesterGetsItsTag) {
  start();
  TestClient watcher(path());
  watcher.send_line(R"({"class":"WATCH"})");
  (void)watcher.read_until("WATCH");
  TestClient c(path());
  c.send_line(R"({"class":"START","kind":"tape-zero","note":"n1","tag":"go"})");
  Command command;
  for (int i = 0; i < 500 && !commands_.try_pop(command); ++i) std::this_thread::sleep_for(2ms);
  ASSERT_TRUE(std::holds_alternative<StartRequest>(command.body));
  EXPECT_EQ(std::get<StartRequest>(command.body).kind, MeasurementKind::tape_zero);
  EXPECT_EQ(command.tag, "go");

  MeasurementInfo info{MeasurementId("m1"), MeasurementKind::tape_zero, "2025-03-01T10:15:02Z", {}, {}, {}};
  info.metadata.notes = {{"2025-03-01T10:15:02Z", "n1"}};
  publish(MeasurementStarted{info, command.client, command.tag});
  const auto mine = c.read_until("MEASUREMENT");
  EXPECT_EQ(mine->at("tag"), "go");
  EXPECT_EQ(mine->at("event"), "started");
  const auto theirs = watcher.read_until("MEASUREMENT");
  EXPECT_FALSE(theirs->contains("tag"));
  EXPECT_EQ(theirs->at("id"), "m1");

  c.send_line(R"({"class":"STATUS"})");
  EXPECT_EQ(c.read_until("STATUS")->at("measurement"), "m1");
  c.send_line(R"({"class":"ANNOTATE","id":"nope","z":1})");
  EXPECT_THAT(c.read_until("ERROR")->at("message").get<std::string>(),
              ::testing::HasSubstr("no measurement with id nope"));

  SummaryRecord summary;
  summary.info = info;
  summary.frames = 10;
  summary.fit.mean_incr = 0.16707;
  summary.fit.mean_sigma_incr = 4.2e-4;
  summary.fit.state = FitState::converged;
  publish(MeasurementEnded{summary, 0, ""});
  EXPECT_EQ(watcher.read_until("SUMMARY")->at("frames"), 10);
  c.send_line(R"({"class":"RESULTS"})");
  const auto results = c.read_until("RESULTS");
  ASSERT_EQ(results->at("results").size(), 1u);
  EXPECT_EQ(results->at("results")[0].at("mean"), 0.16707);
  c.send_line(R"({"class":"EXPORT"})");
  const auto exported = c.read_until("EXPORT");
  EXPECT_EQ(exported->at("set").at("t_m").at("value"), 0.16707);
  EXPECT_EQ(exported->at("set").at("latitude_deg"), 50.9);
  EXPECT_EQ(exported->at("sources").at("tape_zero"), "m1");
}

TEST_F(SocketServerTest, FiftyClientsOneStuckNobodyWaits) {
  start();
  std::vector<std::unique_ptr<TestClient>> clients;
  for (int i = 0; i < 50; ++i) {
    clients.push_back(std::make_unique<TestClient>(path()));
    clients.back()->send_line(R"({"class":"WATCH"})");
  }
  TestClient& stuck = *clients.back();  // never reads until the end
  for (int i = 0; i < 49; ++i) ASSERT_TRUE(clients[static_cast<std::size_t>(i)]->read_until("WATCH"));

  // 49 clients read everything, in order, while the 50th takes nothing: far more than
  // its buffer and the kernel's hold. Frames come at 1 kHz, forty times 25 fps (slow
  // enough for the one reader thread to keep up with 49 clients under the sanitizers).
  constexpr int kFrames = 2500;
  std::vector<std::atomic<std::int64_t>> next(49);
  std::atomic<bool> done{false};
  std::atomic<bool> in_order{true};
  std::thread reader([&] {
    while (!done.load()) {
      bool all_done = true;
      for (std::size_t i = 0; i < 49; ++i) {
        clients[i]->pump([&, i](const std::string& line) {
          if (line.find("DROPPED") != std::string::npos) std::cerr << "client " << i << ": " << line << "\n";
          const auto at = line.find("\"seq\":");
          if (line.find("\"class\":\"FRAME\"") == std::string::npos || at == std::string::npos) return;
          const std::int64_t seq = std::stoll(line.substr(at + 6));
          if (seq != next[i] && in_order.exchange(false)) {
            std::cerr << "client " << i << ": expected seq " << next[i] << ", got " << seq << "\n";
          }
          next[i] = seq + 1;
        });
        all_done = all_done && next[i] == kFrames;
      }
      if (all_done) return;
      std::this_thread::sleep_for(100us);
    }
  });
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kFrames; ++i) {
    publish(FrameEvent{frame(i)});
    std::this_thread::sleep_until(t0 + i * 1000us);
  }
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline &&
         std::any_of(next.begin(), next.end(), [](const std::atomic<std::int64_t>& n) { return n.load() < kFrames; })) {
    std::this_thread::sleep_for(5ms);
  }
  done = true;
  reader.join();
  for (std::size_t i = 0; i < 49; ++i) EXPECT_EQ(next[i].load(), kFrames) << "client " << i;
  EXPECT_TRUE(in_order.load());
  EXPECT_EQ(events_.refused(), 0u);

  // The stuck client now reads: it finds a gap, announced by a DROPPED record as soon
  // as there is room, and then gets new frames again.
  std::int64_t last_seq = -1;
  std::int64_t dropped = 0;
  bool gap = false;
  while (auto r = stuck.read(2000ms)) {
    if (r->at("class") == "DROPPED") {
      dropped += r->at("records").get<std::int64_t>();
      break;
    }
    if (r->at("class") == "FRAME") {
      const auto seq = r->at("seq").get<std::int64_t>();
      gap = gap || (last_seq >= 0 && seq != last_seq + 1);
      last_seq = seq;
    }
  }
  EXPECT_GT(dropped, 0);
  EXPECT_GT(last_seq, 100) << "the stuck client got almost nothing before the drops";
  EXPECT_EQ(last_seq + 1 + dropped, kFrames) << "delivered and dropped must add up to what was published";
  EXPECT_FALSE(gap) << "records before the DROPPED notice must be contiguous";
  publish(FrameEvent{frame(kFrames)});
  EXPECT_EQ(stuck.read_until("FRAME")->at("seq"), kFrames);
}

TEST_F(SocketServerTest, OverflowCanDisconnectInstead) {
  config::SocketConfig socket;
  socket.client_buffer_bytes = 4096;
  socket.overflow = config::SocketConfig::Overflow::disconnect;
  start(socket);
  TestClient stuck(path());
  stuck.send_line(R"({"class":"WATCH"})");
  ASSERT_TRUE(stuck.read_until("WATCH"));  // watching before the frames come; then it stops reading
  for (int i = 0; i < 3000; ++i) publish(FrameEvent{frame(i)});
  std::this_thread::sleep_for(100ms);
  while (stuck.read(1000ms)) {
  }
  EXPECT_TRUE(stuck.eof());
}

TEST_F(SocketServerTest, AStalledClientIsDisconnected) {
  config::SocketConfig socket;
  socket.client_buffer_bytes = 4096;
  socket.stall_timeout_s = 0.3;
  start(socket);
  TestClient stuck(path());
  stuck.send_line(R"({"class":"WATCH"})");
  ASSERT_TRUE(stuck.read_until("WATCH"));  // watching before the frames come; then it stops reading
  for (int i = 0; i < 2000; ++i) publish(FrameEvent{frame(i)});
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (stats_.clients.load() != 0 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(stats_.clients.load(), 0u) << "the stalled client is still connected";
}

TEST_F(SocketServerTest, ClientsBeyondTheLimitAreToldAndClosed) {
  config::SocketConfig socket;
  socket.max_clients = 2;
  start(socket);
  TestClient a(path());
  TestClient b(path());
  (void)a.read();
  (void)b.read();
  TestClient c(path());
  const auto e = c.read();
  ASSERT_TRUE(e);
  EXPECT_EQ(e->at("class"), "ERROR");
  EXPECT_THAT(e->at("message").get<std::string>(), ::testing::HasSubstr("too many clients"));
  EXPECT_FALSE(c.read(500ms));
  EXPECT_TRUE(c.eof());
}

TEST_F(SocketServerTest, AOneShotClientGetsItsReplyAfterShuttingDownItsSide) {
  start();
  TestClient c(path());
  c.send_line(R"({"class":"STATUS"})");
  ::shutdown(c.fd(), SHUT_WR);  // like `echo ... | nc -U -N`
  EXPECT_TRUE(c.read_until("STATUS"));
  EXPECT_FALSE(c.read(1000ms));
  EXPECT_TRUE(c.eof());
}

TEST_F(SocketServerTest, ShutdownDeliversTheLastRecords) {
  start();
  TestClient c(path());
  c.send_line(R"({"class":"WATCH"})");
  (void)c.read_until("WATCH");
  SummaryRecord s;
  s.info.id = MeasurementId("last");
  s.end = EndReason::shutdown;
  publish(MeasurementEnded{s, 0, ""});
  server_->request_stop();
  const auto summary = c.read_until("SUMMARY");
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->at("end"), "shutdown");
  EXPECT_FALSE(c.read(1000ms));
  EXPECT_TRUE(c.eof());
}

// Random bytes, request fragments, over-long lines and abrupt disconnects from many
// clients: the server answers what it can, and a new client is served normally after.
TEST_F(SocketServerTest, FuzzedInputOverTheSocketBreaksNothing) {
  config::SocketConfig socket;
  socket.max_line_bytes = 512;
  start(socket);
  static const char* kPieces[] = {
      "{\"class\":\"", "STATUS", "WATCH",    "START", "\"kind\":\"gyro\"", "}",      "\n", "\r\n", "{", "\"tag\":",
      "\"x\"",         ",",      "\xff\xfe", "\\",    "\"decimate\":0",    "RESULTS"};
  std::mt19937_64 rng(3);
  std::uint64_t bytes = 0;
  for (int round = 0; round < 4; ++round) {
    std::vector<std::unique_ptr<TestClient>> clients;
    for (int i = 0; i < 16; ++i) clients.push_back(std::make_unique<TestClient>(path()));
    for (int k = 0; k < 1500; ++k) {
      auto& c = *clients[rng() % clients.size()];
      std::string chunk;
      const int parts = 1 + static_cast<int>(rng() % 8);
      for (int p = 0; p < parts; ++p) {
        if (rng() % 5 == 0) {
          chunk += std::string(1 + rng() % 700, static_cast<char>(rng()));
        } else {
          chunk += kPieces[rng() % std::size(kPieces)];
        }
      }
      try {
        c.send_raw(chunk);
        bytes += chunk.size();
      } catch (const std::exception&) {
        // the server may have closed a client whose buffer overflowed: fine
      }
      c.pump([](const std::string& line) { ASSERT_TRUE(json::accept(line)) << line; });
    }
    // Half the clients vanish mid-line, the others stay.
    clients.resize(8);
  }
  TestClient fresh(path());
  fresh.send_line(R"({"class":"STATUS"})");
  const auto status = fresh.read_until("STATUS");
  ASSERT_TRUE(status) << "the server stopped answering after " << bytes << " fuzzed bytes";
  EXPECT_EQ(status->at("class"), "STATUS");
}

TEST_F(SocketServerTest, SeededResultsAreListed) {
  SummaryRecord r;
  r.info.id = MeasurementId("old");
  r.end = EndReason::recovered;
  start({}, {r, r});
  TestClient c(path());
  c.send_line(R"({"class":"RESULTS","last":1})");
  const auto results = c.read_until("RESULTS");
  ASSERT_EQ(results->at("results").size(), 1u);
  EXPECT_EQ(results->at("results")[0].at("end"), "recovered");
}

// Hardening: 64 connections that never sent a thing held every client slot for ever
// (the stall timeout covers only clients with output pending).
TEST_F(SocketServerTest, IdleClientsTimeOutWatchersAndRecordersDoNot) {
  config::SocketConfig socket;
  socket.idle_timeout_s = 0.4;
  socket.max_clients = 3;
  start(socket);
  TestClient idle(path());
  TestClient watcher(path());
  TestClient recorder(path());
  ASSERT_EQ(idle.read()->at("class"), "VERSION");
  watcher.request(R"({"class":"WATCH"})", "WATCH");
  recorder.send_line(R"({"class":"RECORD","file":"long"})");  // waits for RECORDING "ended", says nothing
  const auto bye = idle.read(10s);
  ASSERT_TRUE(bye) << "the idle client was not told";
  EXPECT_EQ(bye->at("class"), "ERROR");
  EXPECT_THAT(bye->at("message").get<std::string>(), ::testing::HasSubstr("socket.idle_timeout_s"));
  EXPECT_FALSE(idle.read(2s));
  EXPECT_TRUE(idle.eof());
  // Its slot is free again; the watcher and the recording client are still there.
  TestClient next(path());
  EXPECT_EQ(next.read()->at("class"), "VERSION");
  std::this_thread::sleep_for(600ms);
  EXPECT_EQ(watcher.request(R"({"class":"STATUS"})", "STATUS").at("clients"), 2);  // `next` timed out meanwhile
  Command command;
  EXPECT_TRUE(commands_.try_pop(command)) << "the RECORD reached the processing thread";
}

// Hardening: 20,000 ANNOTATEs in one go used to be forwarded one by one (each an open,
// write and fdatasync of a finished result's file), starving the running
// measurement's journal; nothing said no.
TEST_F(SocketServerTest, RequestsBeyondTheRateGetOneErrorAndAreIgnored) {
  config::SocketConfig socket;
  socket.max_requests_per_s = 10.0;  // bursts of 20
  socket.client_buffer_bytes = 1 << 20;
  SummaryRecord old;
  old.info.id = MeasurementId("20250301-101502-gyro");
  start(socket, {old});
  TestClient c(path());
  (void)c.read();
  std::string burst;
  for (int i = 0; i < 2000; ++i)
    burst += R"({"class":"ANNOTATE","id":"20250301-101502-gyro","note":"n"})"
             "\n";
  c.send_raw(burst);
  std::this_thread::sleep_for(300ms);
  int errors = 0;
  c.pump([&](const std::string& line) {
    const json j = json::parse(line);
    if (j.at("class") == "ERROR") {
      EXPECT_THAT(j.at("message").get<std::string>(), ::testing::HasSubstr("socket.max_requests_per_s"));
      ++errors;
    }
  });
  EXPECT_GE(errors, 1);
  EXPECT_LE(errors, 2) << "one ERROR per burst, not one per ignored line";
  int forwarded = 0;
  Command command;
  while (commands_.try_pop(command)) ++forwarded;
  EXPECT_GE(forwarded, 20);
  EXPECT_LE(forwarded, 30) << "the burst was not limited";
  // A second later the client may talk again.
  std::this_thread::sleep_for(1100ms);
  EXPECT_EQ(c.request(R"({"class":"STATUS","tag":"t"})", "STATUS").at("tag"), "t");
}

TEST_F(SocketServerTest, AResultTakesABoundedNumberOfAnnotations) {
  config::SocketConfig socket;
  socket.max_requests_per_s = 10000.0;
  SummaryRecord old;
  old.info.id = MeasurementId("20250301-101502-gyro");
  start(socket, {old}, {{"20250301-101502-gyro", kMaxAnnotationsPerResult - 2}});  // from the journal
  TestClient c(path());
  (void)c.read();
  for (int i = 0; i < 2; ++i) c.send_line(R"({"class":"ANNOTATE","id":"20250301-101502-gyro","note":"n"})");
  const json refused = c.request(R"({"class":"ANNOTATE","id":"20250301-101502-gyro","note":"n","tag":"x"})", "ERROR");
  EXPECT_EQ(refused.at("tag"), "x");
  EXPECT_THAT(refused.at("message").get<std::string>(), ::testing::HasSubstr("already has 100 annotations"));
  int forwarded = 0;
  Command command;
  while (commands_.try_pop(command)) ++forwarded;
  EXPECT_EQ(forwarded, 2);
}

}  // namespace
}  // namespace gyrod::daemon
