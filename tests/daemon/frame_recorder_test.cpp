// FrameRecorder (daemon/frame_recorder.hpp) driven as the processing loop drives it
// (daemon/processing_loop.cpp, processing_loop_recorder.cpp): requests, then per step
// the events, the frame through the tap, the events again; files in a temporary state
// directory, read back with capture's recording reader.
#include "daemon/frame_recorder.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "capture/pixel_format.hpp"
#include "capture/recording_reader.hpp"
#include "tests/daemon/temp_dir.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;
using capture::RawBuffer;
using Kind = RecorderEvent::Kind;
using testing::TempDir;

constexpr std::int64_t kFrameInterval_us = 40'000;  // 25 fps
constexpr std::int64_t kFirstTimestamp_us = 5'000'123;

// A camera's frame: pseudo-random pixels and header fields that depend on `seq`.
struct CameraFrame {
  std::vector<std::uint8_t> payload;
  RawBuffer raw;

  CameraFrame(std::int64_t seq, capture::FrameFormat format, std::size_t bytes) : payload(bytes) {
    std::uint64_t x = 0x243F6A8885A308D3ULL + static_cast<std::uint64_t>(seq) * 0x9E3779B97F4A7C15ULL;
    for (auto& b : payload) {
      x ^= x << 13;
      x ^= x >> 7;
      x ^= x << 17;
      b = static_cast<std::uint8_t>(x >> 40);
    }
    raw.format = format;
    raw.bytes = payload;
    raw.flags = 0x2000U | static_cast<std::uint32_t>(seq % 4);
    raw.device_sequence = static_cast<std::uint32_t>(700 + seq);
    raw.driver_timestamp_sec = 12'000 + seq / 25;
    raw.driver_timestamp_usec = (seq % 25) * kFrameInterval_us;
    raw.sequence = seq;
    raw.timestamp_us = kFirstTimestamp_us + seq * kFrameInterval_us;
  }
  static CameraFrame grey(std::int64_t seq, std::uint32_t width_px = 160, std::uint32_t height_px = 120) {
    const capture::FrameFormat f = capture::packed_format(capture::PixelFormat::grey, width_px, height_px);
    return CameraFrame(seq, f, std::size_t{width_px} * height_px);
  }
};

capture::FrameFormat mjpeg_format() {
  capture::FrameFormat f;
  f.pixel_format = capture::PixelFormat::mjpeg;
  f.fourcc = V4L2_PIX_FMT_MJPEG;
  f.width_px = 640;
  f.height_px = 480;
  f.size_image = 640 * 480;
  return f;
}

// The processing loop's side: requests, frames through the tap, events polled per step.
class Loop {
 public:
  explicit Loop(RecorderSettings settings) : recorder(std::move(settings)) {}

  void service() {
    RecorderEvent e;
    while (recorder.next_event(e)) events.push_back(std::move(e));
  }
  /// One processing step with a frame (service, tap, service).
  void frame(const RawBuffer& raw) {
    service();
    recorder.on_frame(raw);
    service();
  }
  /// Idle steps until an event of `kind` came (from the unread ones); nullopt after `timeout`.
  std::optional<RecorderEvent> wait_for(Kind kind, std::chrono::milliseconds timeout = 10s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      service();
      for (; read_ < events.size(); ++read_) {
        if (events[read_].kind == kind) return events[read_++];
      }
      if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
      std::this_thread::sleep_for(2ms);
    }
  }
  /// An event of `kind` among all received so far.
  [[nodiscard]] bool saw(Kind kind) const {
    for (const auto& e : events)
      if (e.kind == kind) return true;
    return false;
  }
  /// start_recording, then the recording_started event; its path.
  std::string start(const std::string& file, const RecordingLimits& limits = {}) {
    std::string why;
    EXPECT_TRUE(recorder.start_recording(file, limits, 3, "rec", why)) << why;
    const auto started = wait_for(Kind::recording_started);
    EXPECT_TRUE(started.has_value()) << "no recording_started";
    if (!started) return {};
    EXPECT_EQ(started->client, 3u);
    EXPECT_EQ(started->tag, "rec");
    return started->path;
  }

  FrameRecorder recorder;
  std::vector<RecorderEvent> events;

 private:
  std::size_t read_ = 0;
};

RecorderSettings settings_in(const std::string& state) {
  RecorderSettings s;
  s.state_directory = state;
  s.header_metadata = [] { return nlohmann::json{{"camera", "test camera"}, {"fps", 25}}; };
  s.min_free_bytes = 0;  // never "disk nearly full" on a crowded /tmp
  return s;
}

struct ReadBack {
  nlohmann::json metadata;
  std::vector<capture::recording::FrameRecord> records;
  std::vector<std::vector<std::uint8_t>> payloads;
  capture::recording::End end = capture::recording::End::not_yet;
  std::string end_reason;
};

ReadBack read_recording(const std::string& path) {
  capture::recording::Reader reader(path);
  ReadBack out;
  out.metadata = reader.metadata();
  capture::recording::FrameRecord r;
  std::vector<std::uint8_t> payload;
  while (reader.next(r, payload)) {
    out.records.push_back(r);
    out.payloads.push_back(payload);
  }
  out.end = reader.end();
  out.end_reason = reader.end_reason();
  return out;
}

// The file's frame `i` is exactly `f`: header fields and payload, bit for bit.
void expect_same_frame(const ReadBack& file, std::size_t i, const CameraFrame& f) {
  ASSERT_LT(i, file.records.size());
  const auto& r = file.records[i];
  EXPECT_EQ(r.fourcc, f.raw.format.fourcc);
  EXPECT_EQ(r.width_px, f.raw.format.width_px);
  EXPECT_EQ(r.height_px, f.raw.format.height_px);
  EXPECT_EQ(r.bytes_per_line, f.raw.format.bytes_per_line);
  EXPECT_EQ(r.bytes_used, f.payload.size());
  EXPECT_EQ(r.flags, f.raw.flags);
  EXPECT_EQ(r.device_sequence, f.raw.device_sequence);
  EXPECT_EQ(r.driver_timestamp_sec, f.raw.driver_timestamp_sec);
  EXPECT_EQ(r.driver_timestamp_usec, f.raw.driver_timestamp_usec);
  EXPECT_EQ(r.sequence, f.raw.sequence);
  EXPECT_EQ(r.timestamp_us, f.raw.timestamp_us);
  EXPECT_TRUE(file.payloads[i] == f.payload) << "payload of frame " << f.raw.sequence << " differs";
}

std::uint64_t file_bytes(const std::string& path) {
  return std::filesystem::file_size(path);
}

TEST(FrameRecorder, ARecordingReplaysBitForBitAndItsEventAgreesWithTheFile) {
  TempDir dir;
  const std::string state = dir / "state";  // created by the recorder
  Loop loop(settings_in(state));
  EXPECT_FALSE(loop.recorder.recording());
  // Frames before the file is open are not recorded (nor are they counted).
  std::string why;
  ASSERT_TRUE(loop.recorder.start_recording("session", {}, 3, "rec", why)) << why;
  EXPECT_TRUE(loop.recorder.recording());
  EXPECT_FALSE(loop.recorder.start_recording("other", {}, 4, "x", why));
  EXPECT_FALSE(why.empty());
  loop.recorder.on_frame(CameraFrame::grey(0, 640, 480).raw);  // tapped before the loop heard "started"
  const auto started = loop.wait_for(Kind::recording_started);
  ASSERT_TRUE(started.has_value());
  EXPECT_EQ(started->path, state + "/recordings/session.gyrodrec");
  EXPECT_EQ(loop.recorder.recording_path(), started->path);

  constexpr std::int64_t kFrames = 40;  // 12 MB: the 32 MiB ring holds them all, none may drop
  std::vector<CameraFrame> frames;
  for (std::int64_t seq = 1; seq <= kFrames; ++seq) {
    frames.push_back(CameraFrame::grey(seq, 640, 480));
    loop.frame(frames.back().raw);
  }
  loop.recorder.stop_recording(RecordingEnd::stopped, 9, "stop-tag");
  loop.service();
  EXPECT_TRUE(loop.saw(Kind::recording_stopping));
  loop.frame(CameraFrame::grey(kFrames + 1, 640, 480).raw);  // after the stop: not recorded
  const auto ended = loop.wait_for(Kind::recording_ended);
  ASSERT_TRUE(ended.has_value());
  EXPECT_FALSE(loop.recorder.recording());
  EXPECT_EQ(ended->end, RecordingEnd::stopped);
  EXPECT_EQ(ended->client, 3u);
  EXPECT_EQ(ended->tag, "rec");
  EXPECT_EQ(ended->stop_client, 9u);
  EXPECT_EQ(ended->stop_tag, "stop-tag");
  EXPECT_EQ(ended->path, started->path);
  EXPECT_TRUE(ended->message.empty()) << ended->message;

  const ReadBack file = read_recording(ended->path);
  EXPECT_EQ(file.end, capture::recording::End::clean) << file.end_reason;
  EXPECT_EQ(file.metadata.value("camera", ""), "test camera");
  ASSERT_EQ(file.records.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 0; i < frames.size(); ++i) expect_same_frame(file, i, frames[i]);
  EXPECT_EQ(ended->frames, static_cast<std::int64_t>(file.records.size()));
  EXPECT_EQ(ended->dropped, 0);
  EXPECT_EQ(ended->bytes, file_bytes(ended->path));
  ASSERT_TRUE(ended->duration_s.has_value());
  EXPECT_DOUBLE_EQ(*ended->duration_s,
                   static_cast<double>(file.records.back().timestamp_us - file.records.front().timestamp_us) * 1e-6);
}

TEST(FrameRecorder, RefusesNamesThatAreNotPlainFileNames) {
  TempDir dir;
  Loop loop(settings_in(dir / "state"));
  const std::vector<std::string> bad_names = {"../escape", "sub/dir.gyrodrec", ".hidden", std::string(201, 'a'),
                                              "tab\there"};
  for (const std::string& bad : bad_names) {
    std::string why;
    EXPECT_FALSE(loop.recorder.start_recording(bad, {}, 1, "", why)) << bad;
    EXPECT_NE(why.find("plain file name"), std::string::npos) << why;
    EXPECT_FALSE(loop.recorder.recording());
    why.clear();
    EXPECT_FALSE(loop.recorder.take_snapshot(bad, 1, "", why)) << bad;
    EXPECT_FALSE(why.empty());
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "state"));
}

TEST(FrameRecorder, AFrameLimitStopsTheRecordingByItself) {
  TempDir dir;
  Loop loop(settings_in(dir.path()));
  constexpr std::int64_t kLimit = 12;
  loop.start("limited.gyrodrec", {std::nullopt, kLimit});
  std::vector<CameraFrame> frames;
  for (std::int64_t seq = 0; seq < 3 * kLimit; ++seq) {
    frames.push_back(CameraFrame::grey(seq));
    loop.frame(frames.back().raw);
    // The frame reaching the limit is the last: the loop hears "stopping" with it.
    EXPECT_EQ(loop.saw(Kind::recording_stopping), seq + 1 >= kLimit) << "frame " << seq;
  }
  const auto ended = loop.wait_for(Kind::recording_ended);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->end, RecordingEnd::limit);
  EXPECT_EQ(ended->frames + ended->dropped, kLimit);
  const ReadBack file = read_recording(ended->path);
  ASSERT_EQ(file.records.size(), static_cast<std::size_t>(ended->frames));
  ASSERT_EQ(ended->dropped, 0);  // 12 small frames in a 32 MiB ring
  for (std::size_t i = 0; i < file.records.size(); ++i) expect_same_frame(file, i, frames[i]);
}

TEST(FrameRecorder, ASecondsLimitStopsWithTheFirstFrameThatLongAfterTheFirst) {
  TempDir dir;
  Loop loop(settings_in(dir.path()));
  constexpr double kSeconds = 0.3;
  loop.start("timed", {kSeconds, std::nullopt});
  std::vector<CameraFrame> frames;
  std::optional<std::size_t> last;  // the first frame kSeconds after the first
  for (std::int64_t seq = 0; seq < 30; ++seq) {
    frames.push_back(CameraFrame::grey(seq));
    if (!last && frames.back().raw.timestamp_us - frames.front().raw.timestamp_us >= std::llround(kSeconds * 1e6)) {
      last = frames.size() - 1;
    }
    loop.frame(frames.back().raw);
  }
  ASSERT_TRUE(last.has_value());
  const auto ended = loop.wait_for(Kind::recording_ended);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->end, RecordingEnd::limit);
  EXPECT_EQ(ended->dropped, 0);
  EXPECT_EQ(ended->frames, static_cast<std::int64_t>(*last + 1));
  const ReadBack file = read_recording(ended->path);
  ASSERT_EQ(file.records.size(), *last + 1);
  expect_same_frame(file, *last, frames[*last]);
  ASSERT_TRUE(ended->duration_s.has_value());
  EXPECT_GE(*ended->duration_s, kSeconds - 1e-9);
  EXPECT_DOUBLE_EQ(*ended->duration_s,
                   static_cast<double>(frames[*last].raw.timestamp_us - frames[0].raw.timestamp_us) * 1e-6);
}

// A ring too small for what comes: frames are refused, counted, and the file holds
// exactly the others, in order and intact.
TEST(FrameRecorder, ATinyRingDropsFramesAndCountsThemHonestly) {
  TempDir dir;
  RecorderSettings s = settings_in(dir.path());
  s.ring_bytes = 64 * 1024;
  Loop loop(std::move(s));
  loop.start("tiny.gyrodrec");
  // MJPEG-like frames of varying size; every 7th is larger than any entry of the ring.
  std::vector<CameraFrame> frames;
  std::int64_t too_large = 0;
  constexpr std::int64_t kTapped = 400;
  for (std::int64_t seq = 0; seq < kTapped; ++seq) {
    const std::size_t bytes = seq % 7 == 3 ? 40'000 : 6'000 + static_cast<std::size_t>(seq * 1031 % 14'000);
    if (bytes > 32 * 1024) ++too_large;
    frames.emplace_back(seq, mjpeg_format(), bytes);
    loop.frame(frames.back().raw);  // a burst: no waiting between frames
  }
  loop.recorder.stop_recording(RecordingEnd::stopped);
  const auto ended = loop.wait_for(Kind::recording_ended);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->frames + ended->dropped, kTapped);
  EXPECT_GE(ended->dropped, too_large);
  const ReadBack file = read_recording(ended->path);
  EXPECT_EQ(file.end, capture::recording::End::clean) << file.end_reason;
  ASSERT_EQ(static_cast<std::int64_t>(file.records.size()), ended->frames);
  EXPECT_EQ(ended->bytes, file_bytes(ended->path));
  std::int64_t previous = -1;
  for (std::size_t i = 0; i < file.records.size(); ++i) {
    const std::int64_t seq = file.records[i].sequence;
    ASSERT_GT(seq, previous) << "out of order or repeated";
    ASSERT_LT(seq, kTapped);
    EXPECT_NE(seq % 7, 3) << "a frame larger than the ring's entries was recorded";
    expect_same_frame(file, i, frames[static_cast<std::size_t>(seq)]);
    previous = seq;
  }
  std::printf("tiny ring: %lld frames recorded, %lld dropped (%lld larger than an entry)\n",
              static_cast<long long>(ended->frames), static_cast<long long>(ended->dropped),
              static_cast<long long>(too_large));
}

TEST(FrameRecorder, RefusedWhenTheDirectoryCannotBeCreated) {
  TempDir dir;
  { std::ofstream(dir / "plain-file") << "not a directory\n"; }
  const std::string state = dir / "plain-file" + "/state";
  Loop loop(settings_in(state));
  std::string why;
  ASSERT_TRUE(loop.recorder.start_recording("never", {}, 5, "t", why)) << why;
  const auto refused = loop.wait_for(Kind::recording_refused);
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->client, 5u);
  EXPECT_EQ(refused->tag, "t");
  EXPECT_NE(refused->message.find(state), std::string::npos) << refused->message;
  EXPECT_FALSE(loop.recorder.recording());
  EXPECT_FALSE(loop.saw(Kind::recording_started));
  // Frames still flow and nothing is written.
  for (std::int64_t seq = 0; seq < 5; ++seq) loop.frame(CameraFrame::grey(seq).raw);
  EXPECT_FALSE(std::filesystem::exists(state));
  // The recorder is not stuck: the next request is taken (and refused the same way).
  ASSERT_TRUE(loop.recorder.start_recording("again", {}, 5, "t2", why)) << why;
  EXPECT_TRUE(loop.wait_for(Kind::recording_refused).has_value());
}

// Hardening: a fast recording stopped with 9-35 MiB free, not the documented 64 MiB
// (free space was looked at once a second). A disk that fills with what is written:
// the recording stops with the threshold still free, whatever the frame rate.
TEST(FrameRecorder, ARecordingStopsBeforeTheDiskHasLessThanTheThresholdFree) {
  TempDir dir;
  RecorderSettings s = settings_in(dir.path());
  constexpr std::uint64_t kCapacity = std::uint64_t{24} << 20;
  s.min_free_bytes = std::uint64_t{16} << 20;
  const std::string recordings = dir / "recordings";
  s.free_bytes = [&](const std::string&) -> std::optional<std::uint64_t> {
    std::uint64_t used = 0;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(recordings, ec)) used += e.file_size(ec);
    return used < kCapacity ? kCapacity - used : 0;
  };
  Loop loop(std::move(s));
  const std::string path = loop.start("fill.gyrodrec");
  // 1 MiB a frame, all within a second.
  for (std::int64_t seq = 0; seq < 40 && !loop.saw(Kind::recording_ended); ++seq) {
    CameraFrame f = CameraFrame::grey(seq, 1024, 1024);
    loop.frame(f.raw);
  }
  const auto ended = loop.wait_for(Kind::recording_ended);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->end, RecordingEnd::error);
  EXPECT_NE(ended->message.find("nearly full"), std::string::npos) << ended->message;
  EXPECT_LE(file_bytes(path), kCapacity - (std::uint64_t{16} << 20)) << "wrote into the space kept free";
  EXPECT_GE(ended->frames, 6) << "stopped far too early";
}

TEST(FrameRecorder, AnExistingFileIsNeverReplaced) {
  TempDir dir;
  std::filesystem::create_directories(dir / "recordings");
  std::filesystem::permissions(dir / "recordings", std::filesystem::perms::owner_all |
                                                       std::filesystem::perms::group_read |
                                                       std::filesystem::perms::group_exec);  // 0750, as gyrod makes it
  { std::ofstream(dir / "recordings/kept.gyrodrec") << "precious\n"; }
  Loop loop(settings_in(dir.path()));
  std::string why;
  ASSERT_TRUE(loop.recorder.start_recording("kept", {}, 1, "", why)) << why;
  const auto refused = loop.wait_for(Kind::recording_refused);
  ASSERT_TRUE(refused.has_value());
  EXPECT_NE(refused->message.find("already exists"), std::string::npos) << refused->message;
  std::ifstream in(dir / "recordings/kept.gyrodrec");
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "precious");
}

TEST(FrameRecorder, AFormatChangeEndsTheRecordingWithAnError) {
  TempDir dir;
  Loop loop(settings_in(dir.path()));
  loop.start("changing");
  for (std::int64_t seq = 0; seq < 5; ++seq) loop.frame(CameraFrame::grey(seq).raw);
  loop.frame(CameraFrame::grey(5, 320, 240).raw);
  const auto ended = loop.wait_for(Kind::recording_ended);
  ASSERT_TRUE(ended.has_value());
  EXPECT_EQ(ended->end, RecordingEnd::error);
  EXPECT_NE(ended->message.find("format changed"), std::string::npos) << ended->message;
  EXPECT_EQ(ended->frames, 5);
  const ReadBack file = read_recording(ended->path);
  EXPECT_EQ(file.records.size(), 5u);
}

// An 8-bit binary PGM (P5): width, height and the pixels.
struct Pgm {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
};
std::optional<Pgm> read_pgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  in >> magic;
  if (magic != "P5") return std::nullopt;
  const auto number = [&in]() {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      in >> std::ws;
    }
    int value = -1;
    in >> value;
    return value;
  };
  Pgm p;
  p.width = number();
  p.height = number();
  const int maxval = number();
  if (p.width <= 0 || p.height <= 0 || maxval != 255) return std::nullopt;
  in.get();  // the single whitespace before the pixels
  p.pixels.resize(static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height));
  in.read(reinterpret_cast<char*>(p.pixels.data()), static_cast<std::streamsize>(p.pixels.size()));
  if (!in || in.peek() != std::char_traits<char>::eof()) return std::nullopt;
  return p;
}

TEST(FrameRecorder, ASnapshotDecodesToTheFrame) {
  TempDir dir;
  Loop loop(settings_in(dir.path()));
  std::string why;
  ASSERT_TRUE(loop.recorder.take_snapshot("scale", 6, "snap", why)) << why;
  EXPECT_FALSE(loop.recorder.take_snapshot("second", 6, "snap2", why));
  std::vector<CameraFrame> frames;
  std::optional<RecorderEvent> written;
  // Frames keep coming (every 5 ms) until the recorder says which one it wrote.
  for (std::int64_t seq = 0; seq < 400 && !written; ++seq) {
    frames.push_back(CameraFrame::grey(seq, 96, 64));
    loop.frame(frames.back().raw);
    written = loop.wait_for(Kind::snapshot_written, 5ms);
  }
  ASSERT_TRUE(written.has_value());
  EXPECT_EQ(written->client, 6u);
  EXPECT_EQ(written->tag, "snap");
  EXPECT_EQ(written->path, dir / "snapshots/scale.pgm");
  EXPECT_EQ(written->width_px, 96);
  EXPECT_EQ(written->height_px, 64);
  EXPECT_EQ(written->format, "GREY");
  ASSERT_GE(written->sequence, 0);
  ASSERT_LT(written->sequence, static_cast<std::int64_t>(frames.size()));
  const auto pgm = read_pgm(written->path);
  ASSERT_TRUE(pgm.has_value()) << "not an 8-bit PGM: " << written->path;
  EXPECT_EQ(pgm->width, 96);
  EXPECT_EQ(pgm->height, 64);
  EXPECT_TRUE(pgm->pixels == frames[static_cast<std::size_t>(written->sequence)].payload);
  // No temporary file is left behind; the next snapshot is taken.
  EXPECT_EQ(
      std::distance(std::filesystem::directory_iterator(dir / "snapshots"), std::filesystem::directory_iterator{}), 1);
  EXPECT_TRUE(loop.recorder.take_snapshot("", 6, "snap3", why)) << why;
}

TEST(FrameRecorder, ASnapshotWithoutFramesTimesOutWithAMessage) {
  TempDir dir;
  RecorderSettings s = settings_in(dir.path());
  s.snapshot_timeout = 150ms;
  Loop loop(std::move(s));
  std::string why;
  const auto asked = std::chrono::steady_clock::now();
  ASSERT_TRUE(loop.recorder.take_snapshot("nothing", 2, "s", why)) << why;
  const auto failed = loop.wait_for(Kind::snapshot_failed, 5s);
  ASSERT_TRUE(failed.has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - asked, 150ms);
  EXPECT_EQ(failed->client, 2u);
  EXPECT_EQ(failed->tag, "s");
  EXPECT_NE(failed->message.find("no frame came"), std::string::npos) << failed->message;
  EXPECT_FALSE(std::filesystem::exists(dir / "snapshots/nothing.pgm"));
  // A frame now is not written for the abandoned request; a new request is taken.
  loop.frame(CameraFrame::grey(1).raw);
  EXPECT_FALSE(loop.wait_for(Kind::snapshot_written, 100ms).has_value());
  EXPECT_FALSE(std::filesystem::exists(dir / "snapshots/nothing.pgm"));
  EXPECT_TRUE(loop.recorder.take_snapshot("next", 2, "s2", why)) << why;
}

TEST(FrameRecorder, ASnapshotOfAnUndecodableFrameFailsWithAMessage) {
  TempDir dir;
  Loop loop(settings_in(dir.path()));
  std::string why;
  ASSERT_TRUE(loop.recorder.take_snapshot("broken", 2, "s", why)) << why;
  std::optional<RecorderEvent> failed;
  for (std::int64_t seq = 0; seq < 400 && !failed; ++seq) {
    loop.frame(CameraFrame(seq, mjpeg_format(), 5000).raw);  // random bytes: no JPEG
    failed = loop.wait_for(Kind::snapshot_failed, 5ms);
  }
  ASSERT_TRUE(failed.has_value());
  EXPECT_NE(failed->message.find("does not decode"), std::string::npos) << failed->message;
  EXPECT_FALSE(std::filesystem::exists(dir / "snapshots/broken.pgm"));
}

// The processing loop's end (finish) mid-recording: the file is complete and readable.
TEST(FrameRecorder, FinishMidRecordingLeavesAReadableFile) {
  TempDir dir;
  Loop loop(settings_in(dir.path()));
  loop.start("interrupted");
  std::vector<CameraFrame> frames;
  for (std::int64_t seq = 0; seq < 20; ++seq) {
    frames.push_back(CameraFrame::grey(seq));
    loop.frame(frames.back().raw);
  }
  std::vector<RecorderEvent> finished;
  loop.recorder.finish(RecordingEnd::shutdown, 5s, [&](const RecorderEvent& e) { finished.push_back(e); });
  ASSERT_FALSE(finished.empty());
  EXPECT_EQ(finished.back().kind, Kind::recording_ended);
  EXPECT_EQ(finished.back().end, RecordingEnd::shutdown);
  EXPECT_EQ(finished.back().frames, 20);
  EXPECT_FALSE(loop.recorder.recording());
  const ReadBack file = read_recording(finished.back().path);
  EXPECT_EQ(file.end, capture::recording::End::clean) << file.end_reason;
  ASSERT_EQ(file.records.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) expect_same_frame(file, i, frames[i]);
}

// gyrod going away without a stop (the recorder destroyed mid-recording): every frame
// handed over is in the file, which reads back cleanly.
TEST(FrameRecorder, DestructionMidRecordingLeavesAReadableFile) {
  TempDir dir;
  std::vector<CameraFrame> frames;
  std::string path;
  {
    Loop loop(settings_in(dir.path()));
    path = loop.start("abandoned");
    for (std::int64_t seq = 0; seq < 30; ++seq) {
      frames.push_back(CameraFrame::grey(seq, 640, 480));
      loop.recorder.on_frame(frames.back().raw);  // no events polled: gone at once
    }
  }
  ASSERT_FALSE(path.empty());
  const ReadBack file = read_recording(path);
  EXPECT_EQ(file.end, capture::recording::End::clean) << file.end_reason;
  ASSERT_EQ(file.records.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) expect_same_frame(file, i, frames[i]);
}

TEST(FrameRecorder, DefaultNamesDoNotCollide) {
  TempDir dir;
  Loop loop(settings_in(dir.path()));
  std::vector<std::string> paths;
  for (int k = 0; k < 3; ++k) {
    paths.push_back(loop.start(""));
    loop.frame(CameraFrame::grey(k).raw);
    loop.recorder.stop_recording(RecordingEnd::stopped);
    const auto ended = loop.wait_for(Kind::recording_ended);
    ASSERT_TRUE(ended.has_value());
    EXPECT_EQ(ended->frames, 1);
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(paths[a].rfind(dir / "recordings/", 0), 0u) << paths[a];
    EXPECT_TRUE(std::filesystem::exists(paths[a]));
    for (int b = a + 1; b < 3; ++b) EXPECT_NE(paths[a], paths[b]);
  }
}

}  // namespace
}  // namespace gyrod::daemon
