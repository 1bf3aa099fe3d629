// Hardening, the shipped gyrod fed damaged inputs: image files whose headers lie,
// recordings with impossible timestamps, sizes and payloads, frames.csv rows that point
// at devices, configs --check-config accepted but start-up refused, a recording that
// filled the disk, symlinks in the state directory. Each test failed on the main
// branch before the fix; the comment says how.
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <zlib.h>

#include "capture/pixel_format.hpp"
#include "capture/recording_format.hpp"
#include "codec/jpeg_codec.hpp"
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
using testing::TempDir;
using testing::TestClient;
namespace fs = std::filesystem;
namespace rec = capture::recording;

const std::string kShipped = GYROD_BIN;

// ---- inputs ------------------------------------------------------------------------

void put_be32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((v >> shift) & 0xFFu);
}

void png_chunk(std::string& out, const char* type, const std::string& data) {
  put_be32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out += body;
  put_be32(out, static_cast<std::uint32_t>(
                    ::crc32(0L, reinterpret_cast<const Bytef*>(body.data()), static_cast<uInt>(body.size()))));
}

// A valid PNG header declaring width x height grey pixels, with a few bytes of data.
std::string lying_png(std::uint32_t width, std::uint32_t height) {
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put_be32(ihdr, width);
  put_be32(ihdr, height);
  ihdr += std::string("\x08\x00\x00\x00\x00", 5);  // 8-bit grey, deflate, no filter, no interlace
  png_chunk(png, "IHDR", ihdr);
  const std::string zeros(1024, '\0');
  std::string compressed(compressBound(zeros.size()), '\0');
  uLongf size = compressed.size();
  ::compress(reinterpret_cast<Bytef*>(compressed.data()), &size, reinterpret_cast<const Bytef*>(zeros.data()),
             zeros.size());
  compressed.resize(size);
  png_chunk(png, "IDAT", compressed);
  png_chunk(png, "IEND", "");
  return png;
}

sim::SimulationParams tape_zero(double duration_s, double fps, std::uint64_t seed) {
  sim::SimulationParams params;
  sim::apply_signal_preset(params, "tape-zero");
  params.timing.duration_s = duration_s;
  params.timing.fps = fps;
  params.seed = seed;
  return params;
}

struct RecordedFrame {
  rec::FrameRecord header;
  std::vector<std::uint8_t> payload;
};

// The simulator's frames as a camera's MJPEG buffers (what a recording of one holds).
std::vector<RecordedFrame> simulated_mjpeg(const sim::SimulationParams& params) {
  sim::MeasurementSimulator simulator(params);
  codec::JpegCodec jpeg;
  std::vector<RecordedFrame> frames;
  cv::Mat image;
  while (const auto f = simulator.next()) {
    simulator.render(*f, image);
    const auto bytes = jpeg.encode_grey(image, 85);
    RecordedFrame r;
    r.payload.assign(bytes.begin(), bytes.end());
    r.header.fourcc = V4L2_PIX_FMT_MJPEG;
    r.header.width_px = static_cast<std::uint32_t>(image.cols);
    r.header.height_px = static_cast<std::uint32_t>(image.rows);
    r.header.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE;
    r.header.sequence = f->sequence;
    r.header.device_sequence = static_cast<std::uint32_t>(f->sequence);
    r.header.timestamp_us = std::llround(f->t_s * 1e6);
    frames.push_back(std::move(r));
  }
  return frames;
}

// A native recording written byte by byte (docs/recording-format.md), so a test can
// put into it what no camera would.
void write_recording(const std::string& path, const json& metadata, const std::vector<RecordedFrame>& frames) {
  std::ofstream out(path, std::ios::binary);
  const std::string text = metadata.dump();
  std::array<std::uint8_t, 16> fixed{};
  std::copy(rec::kFileMagic.begin(), rec::kFileMagic.end(), fixed.begin());
  rec::put_u32(&fixed[8], rec::kVersion);
  rec::put_u32(&fixed[12], static_cast<std::uint32_t>(text.size()));
  out.write(reinterpret_cast<const char*>(fixed.data()), fixed.size());
  out << text;
  std::array<std::uint8_t, 4> crc{};
  rec::put_u32(crc.data(), rec::crc32({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}));
  out.write(reinterpret_cast<const char*>(crc.data()), crc.size());
  for (const auto& f : frames) {
    rec::FrameRecord h = f.header;
    h.bytes_used = static_cast<std::uint32_t>(f.payload.size());
    h.payload_crc = rec::crc32(f.payload);
    const auto bytes = rec::encode_frame_header(h);
    out.write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    out.write(reinterpret_cast<const char*>(f.payload.data()), static_cast<std::streamsize>(f.payload.size()));
  }
}

class DamagedInputs : public ::testing::Test {
 protected:
  std::string config(const sim::SceneParams& scene,
                     const std::string& extra = "[measurement]\nkind = \"tape-zero\"\n") {
    const std::string path = dir_ / "gyrod.toml";
    std::ofstream(path) << testing::scene_toml(scene) << extra;
    return path;
  }
  struct Run {
    std::optional<int> status;
    std::vector<json> records;
    std::string log;
    std::vector<json> frames() const {
      std::vector<json> out;
      for (const auto& r : records) {
        if (r.at("class") == "FRAME") out.push_back(r);
      }
      return out;
    }
    json summary() const {
      return !records.empty() && records.back().at("class") == "SUMMARY" ? records.back() : json{};
    }
  };
  Run replay(const std::string& config_path, const std::string& what, std::chrono::seconds timeout = 120s) {
    ChildProcess gyrod(kShipped, {"--config", config_path, "--replay", what, "--speed", "max", "--stdout"}, {},
                       dir_ / ("gyrod-" + std::to_string(++runs_)));
    Run run;
    run.status = gyrod.wait(timeout);
    run.log = gyrod.stderr_text();
    try {
      run.records = parse_ndjson(gyrod.stdout_text());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "gyrod wrote a line that is not JSON: " << e.what();
    }
    return run;
  }
  TempDir dir_;
  int runs_ = 0;
};

// Every FRAME's t is a time of this measurement: finite, in [0, duration], increasing.
void expect_sane_times(const std::vector<json>& frames, double duration_s) {
  double last = -1.0;
  for (const auto& f : frames) {
    if (!f.contains("t")) continue;
    const double t = f.at("t");
    ASSERT_GE(t, 0.0) << f.dump();
    ASSERT_LE(t, duration_s + 1.0) << f.dump();
    ASSERT_GT(t, last) << f.dump();
    last = t;
  }
}

// Before: a 1 kB PNG declaring 20000 x 20000 as a later frame drove RSS to 398 MB;
// 100000 x 100000 ran out of memory and ended the replay (end-of-stream, exit 0) with
// every frame after it lost; a PGM header of 65535 x 65535 and a frames.csv row
// pointing at /dev/zero ended it the same way.
TEST_F(DamagedInputs, ImageHeadersAreCheckedBeforeAnythingIsAllocated) {
  const auto params = tape_zero(6.0, 5.0, 5);
  const auto truth = testing::render_image_sequence(dir_ / "seq", params);
  ASSERT_EQ(truth.size(), 31u);
  std::vector<std::string> names;
  {
    std::ifstream csv(dir_ / "seq/frames.csv");
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) names.push_back(line.substr(0, line.rfind(',')));
  }
  std::ofstream(dir_ / ("seq/" + names[5]), std::ios::binary | std::ios::trunc) << lying_png(20000, 20000);
  std::ofstream(dir_ / ("seq/" + names[10]), std::ios::binary | std::ios::trunc) << lying_png(100000, 100000);
  std::ofstream(dir_ / ("seq/" + names[15]), std::ios::binary | std::ios::trunc) << "P5\n65535 65535\n255\n\x01\x02";
  std::ofstream(dir_ / ("seq/" + names[20]), std::ios::binary | std::ios::trunc)
      << lying_png(1000, 1000);  // wrong size
  fs::remove(dir_ / ("seq/" + names[25]));
  fs::create_symlink("/dev/zero", dir_ / ("seq/" + names[25]));
  const Run run = replay(config(params.scene), dir_ / "seq");
  ASSERT_EQ(run.status, 0) << run.log;
  EXPECT_EQ(run.frames().size(), truth.size() - 5) << "frames after a bad one were lost";
  EXPECT_EQ(run.summary().value("end", ""), "end-of-stream");
  EXPECT_EQ(run.summary().value("frames_lost", -1), 5);
  EXPECT_THAT(run.log, HasSubstr("20000x20000 pixels is larger than gyrod reads"));
  EXPECT_THAT(run.log, HasSubstr("1000x1000 pixels where the frames are"));
  EXPECT_THAT(run.log, HasSubstr("not a regular file"));
  rusage usage{};
  ASSERT_EQ(::getrusage(RUSAGE_CHILDREN, &usage), 0);
  EXPECT_LT(usage.ru_maxrss, 300L * 1024) << "kB: an image header decided how much memory gyrod took";
}

// Before: frames.csv with t = 1e298 published t = -9.2e12 s (signed overflow in the
// fake device, UBSan).
TEST_F(DamagedInputs, AnImpossibleTimeInFramesCsvIsRefusedNamingTheLine) {
  const auto params = tape_zero(2.0, 5.0, 6);
  (void)testing::render_image_sequence(dir_ / "seq", params);
  std::string csv = testing::read_file(dir_ / "seq/frames.csv");
  const auto lines = std::count(csv.begin(), csv.end(), '\n');
  csv = csv.substr(0, csv.rfind(',') + 1) + "1e298\n";
  std::ofstream(dir_ / "seq/frames.csv", std::ios::trunc) << csv;
  const Run run = replay(config(params.scene), dir_ / "seq");
  EXPECT_EQ(run.status, 2) << run.log;
  EXPECT_THAT(run.log, HasSubstr("frames.csv line " + std::to_string(lines) + ": t = 1e298 is not a time gyrod takes"));
  EXPECT_TRUE(run.frames().empty());
}

// Before: a recorded timestamp of INT64_MIN published t = -9.2e12 s; one INT64_MAX in
// a replay left the fit "acquiring"; a 300 s jump back was accepted silently.
TEST_F(DamagedInputs, ImpossibleAndJumpingTimestampsAreGapsNotTimes) {
  GYROD_SKIP_UNDER_TSAN("1250 frames for the timestamps' checks (46 s)");
  const auto params = tape_zero(100.0, 12.5, 7);
  std::vector<RecordedFrame> frames = simulated_mjpeg(params);
  ASSERT_GT(frames.size(), 1000u);
  frames[300].header.timestamp_us = std::numeric_limits<std::int64_t>::min();
  frames[600].header.timestamp_us = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 900; i < frames.size(); ++i)
    frames[i].header.timestamp_us -= 300'000'000;  // the clock steps back
  write_recording(dir_ / "jumps.gyrodrec", json::object(), frames);
  const Run run = replay(config(params.scene), dir_ / "jumps.gyrodrec");
  ASSERT_EQ(run.status, 0) << run.log;
  const auto out = run.frames();
  EXPECT_EQ(out.size(), frames.size() - 3) << "three frames are gaps";
  expect_sane_times(out, params.timing.duration_s);
  EXPECT_THAT(run.log, HasSubstr("has an impossible timestamp"));
  EXPECT_THAT(run.log, HasSubstr("timestamp jumps by -299.92 s"));
  const json summary = run.summary();
  EXPECT_EQ(summary.value("frames_lost", -1), 3);
  EXPECT_NE(summary.value("state", ""), "acquiring") << "one bad timestamp spoilt the fit";
  EXPECT_NEAR(summary.value("t", 0.0), params.timing.duration_s, 0.5) << "the step back shortened the measurement";
}

// Before: a recording of 0x0 frames, or with size_image = 4294967295 in its header,
// made a --stdout replay hang for ever (mmap EINVAL retried).
TEST_F(DamagedInputs, RecordingsWithImpossibleSizesEndOrPlayInsteadOfHanging) {
  const auto params = tape_zero(2.0, 5.0, 8);
  std::vector<RecordedFrame> frames = simulated_mjpeg(params);
  write_recording(dir_ / "big.gyrodrec", {{"format", {{"size_image", 4294967295U}}}}, frames);
  const Run big = replay(config(params.scene), dir_ / "big.gyrodrec", 60s);
  ASSERT_TRUE(big.status) << "hangs";
  EXPECT_EQ(*big.status, 0) << big.log;
  EXPECT_EQ(big.frames().size(), frames.size());
  EXPECT_THAT(big.log, HasSubstr("size_image 4294967295 is not a buffer size"));

  for (auto& f : frames) {
    f.header.fourcc = V4L2_PIX_FMT_GREY;
    f.header.width_px = 0;
    f.header.height_px = 0;
    f.payload.clear();
  }
  write_recording(dir_ / "empty.gyrodrec", json::object(), frames);
  const Run empty = replay(config(params.scene), dir_ / "empty.gyrodrec", 60s);
  ASSERT_TRUE(empty.status) << "hangs";
  EXPECT_EQ(*empty.status, 2) << empty.log;
  EXPECT_THAT(empty.log, HasSubstr("its frames: image size 0x0: no pixels to read"));
}

// Before: a measurement whose 250 frames were all corrupt reported frames_lost 0.
TEST_F(DamagedInputs, CorruptFramesCountAsLost) {
  const auto params = tape_zero(2.0, 5.0, 9);
  std::vector<RecordedFrame> frames = simulated_mjpeg(params);
  const std::vector<std::uint8_t> good_first = frames.front().payload;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    auto& p = frames[i].payload;
    if (i % 2 == 1) std::fill(p.begin() + 2, p.begin() + 400, 0x5A);  // SOI and EOI kept: only the decoder can tell
    if (i % 2 == 0) p.resize(p.size() / 2);                           // cut off: no EOI
  }
  frames.front().payload = good_first;  // the recording's format is read from its first frame
  write_recording(dir_ / "corrupt.gyrodrec", json::object(), frames);
  const Run run = replay(config(params.scene), dir_ / "corrupt.gyrodrec");
  ASSERT_EQ(run.status, 0) << run.log;
  const std::int64_t delivered = static_cast<std::int64_t>(run.frames().size());
  EXPECT_LE(delivered, 1);
  EXPECT_EQ(run.summary().value("frames_lost", -1), static_cast<std::int64_t>(frames.size()) - delivered)
      << "corrupt frames went uncounted";
}

// Before: --check-config accepted values gyrod then refused at start without file or
// line; tracking_half_width_px 201..10000 was refused naming a key that does not
// exist; sim.fps above 50 was refused though the docs say 1000.
TEST_F(DamagedInputs, CheckConfigRefusesWhatStartUpRefusesWithFileAndLine) {
  const std::pair<std::string, std::string> cases[] = {
      {"[scale]\npx_per_incr = 1.5\n", ":2:15: scale.px_per_incr"},
      {"[scale]\nzero_px = 200000\n", ":2:11: scale.zero_px"},
      {"[pointer]\nrows = [0, 5000]\n", ":2:8: pointer.rows"},
      {"[pointer]\nmin_contrast_dn = 255\n", ":2:19: pointer.min_contrast_dn"},
      {"[pointer]\ntracking_half_width_px = 500\n", ":2:26: pointer.tracking_half_width_px"},
      {"[source]\nuri = \"v4l2:/dev/video7\"\n[camera]\nheight_px = 240\n[pointer]\nrows = [200, 300]\n",
       ":6:8: pointer.rows"},
  };
  int n = 0;
  for (const auto& [text, where] : cases) {
    const std::string path = dir_ / ("bad" + std::to_string(n++) + ".toml");
    std::ofstream(path) << text;
    ChildProcess check(kShipped, {"--check-config", path}, {}, dir_ / ("check" + std::to_string(n)));
    EXPECT_EQ(check.wait(60s), 2) << text;
    EXPECT_THAT(check.stderr_text(), HasSubstr(path + where)) << text;
    EXPECT_THAT(check.stderr_text(), ::testing::Not(HasSubstr("track_half_width_px must"))) << text;
    ChildProcess start(kShipped, {"--config", path, "--stdout"}, {}, dir_ / ("start" + std::to_string(n)));
    EXPECT_EQ(start.wait(60s), 2) << text;
    EXPECT_THAT(start.stderr_text(), HasSubstr(path + where)) << "start-up says less than --check-config";
  }
  // What --check-config accepts, gyrod runs: the simulator at 60 fps (docs: up to 1000).
  const std::string fast = dir_ / "fast.toml";
  std::ofstream(fast) << "[sim]\nfps = 60\nduration_s = 1\nspeed = \"max\"\n";
  ChildProcess check(kShipped, {"--check-config", fast}, {}, dir_ / "check-fast");
  EXPECT_EQ(check.wait(60s), 0) << check.stderr_text();
  ChildProcess run(kShipped, {"--config", fast, "--stdout"}, {}, dir_ / "run-fast");
  EXPECT_EQ(run.wait(60s), 0) << run.stderr_text();
  EXPECT_THAT(run.stdout_text(), HasSubstr("\"class\":\"SUMMARY\""));
}

// Before: pointer rows outside the image gave "wrong_size" on every frame with
// nothing logged.
TEST_F(DamagedInputs, RowsOutsideTheImageAreLogged) {
  const auto params = tape_zero(2.0, 5.0, 10);
  (void)testing::render_image_sequence(dir_ / "seq", params);
  const std::string path = dir_ / "rows.toml";
  std::ofstream(path) << "[pointer]\nrows = [600, 700]\n";
  const Run run = replay(path, dir_ / "seq");
  ASSERT_EQ(run.status, 0) << run.log;
  EXPECT_EQ(run.frames().front().value("reason", ""), "wrong_size");
  EXPECT_THAT(run.log, HasSubstr("pointer.rows = [600, 700]"));
  EXPECT_THAT(run.log, HasSubstr("wrong_size"));
}

// Shipped gyrod with the simulator and a state directory: RECORD and SNAPSHOT.
class Recording : public ::testing::Test {
 protected:
  std::unique_ptr<ChildProcess> spawn(const std::string& state, const std::string& name = "gyrod") {
    const std::string path = dir_ / "gyrod.toml";
    std::ofstream(path) << "[socket]\npath = \"" << (dir_ / "run/gyrod.sock") << "\"\n[journal]\ndirectory = \""
                        << state << "\"\n[sim]\nspeed = \"max\"\nduration_s = 3600\n[measurement]\nautostart = false\n";
    return std::make_unique<ChildProcess>(kShipped, std::vector<std::string>{"--config", path},
                                          std::map<std::string, std::string>{{"NOTIFY_SOCKET", ""}}, dir_ / name);
  }
  TempDir dir_;
};

// Before: symlinked recordings/ and snapshots/ were followed.
TEST_F(Recording, SymlinkedDirectoriesAreRefused) {
  const std::string state = dir_ / "state";
  fs::create_directory(state);
  ::chmod(state.c_str(), 0750);
  fs::create_directory(dir_ / "elsewhere");
  fs::create_directory_symlink(dir_ / "elsewhere", state + "/recordings");
  fs::create_directory_symlink(dir_ / "elsewhere", state + "/snapshots");
  auto gyrod = spawn(state);
  TestClient c(dir_ / "run/gyrod.sock");
  (void)c.read();
  EXPECT_THAT(c.request(R"({"class":"RECORD","file":"x"})", "ERROR").at("message").get<std::string>(),
              HasSubstr("symlink"));
  EXPECT_THAT(c.request(R"({"class":"SNAPSHOT"})", "ERROR").at("message").get<std::string>(), HasSubstr("symlink"));
  EXPECT_TRUE(fs::is_empty(dir_ / "elsewhere"));
  gyrod->signal(SIGTERM);
  EXPECT_EQ(gyrod->wait(60s), 0);
}

// Before: RECORD stopped with 9-35 MiB free, not the documented 64 MiB (the space was
// looked at once a second; a fast recording writes more than that in a second).
TEST_F(Recording, ARecordingStopsWhileTheDocumentedSpaceIsStillFree) {
  const std::string state = dir_ / "state";
  fs::create_directories(state);
  const std::string options = "size=" + std::to_string(100 << 20) + ",mode=0700";
  if (::mount("tmpfs", state.c_str(), "tmpfs", 0, options.c_str()) != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here (needs CAP_SYS_ADMIN)";
  }
  struct Unmount {
    std::string dir;
    ~Unmount() { ::umount2(dir.c_str(), MNT_DETACH); }
  } unmount{state};
  auto gyrod = spawn(state);
  TestClient c(dir_ / "run/gyrod.sock");
  (void)c.read();
  const json started = c.request(R"({"class":"RECORD","file":"fill"})", "RECORDING", 30s);
  EXPECT_EQ(started.at("event"), "started");
  const auto ended = c.read_until("RECORDING", 120s);
  ASSERT_TRUE(ended) << "the recording did not stop";
  EXPECT_EQ(ended->at("end"), "error");
  EXPECT_THAT(ended->at("message").get<std::string>(), HasSubstr("nearly full"));
  struct statvfs fs {};
  ASSERT_EQ(::statvfs(state.c_str(), &fs), 0);
  const std::uint64_t free = static_cast<std::uint64_t>(fs.f_bavail) * fs.f_frsize;
  EXPECT_GE(free, std::uint64_t{64} << 20) << "MiB free: " << (free >> 20);
  gyrod->signal(SIGTERM);
  EXPECT_EQ(gyrod->wait(60s), 0);
}

}  // namespace
}  // namespace gyrod::daemon
