// Native recordings: round trip, refusal to overwrite, files cut short or damaged by a
// power loss read back to their last complete frame, a live capture recorded and
// replayed bit for bit, and v4l2-ctl --stream-to-hdr files.
#include <cstring>
#include <fstream>

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "capture/mjpeg_encoder.hpp"
#include "capture/open_capture.hpp"
#include "capture/recording_reader.hpp"
#include "capture/recording_writer.hpp"
#include "capture_test_support.hpp"
#include "core/error.hpp"

namespace gyrod::capture {
namespace {

using testing::drain;
using testing::make_fake_capture;
using testing::PatternSource;
using testing::TempDir;

RawBuffer frame(std::int64_t n, std::vector<std::uint8_t>& storage) {
  storage.assign(static_cast<std::size_t>(100 + 37 * n), 0);
  for (std::size_t i = 0; i < storage.size(); ++i)
    storage[i] = static_cast<std::uint8_t>(i * 3 + static_cast<std::size_t>(n));
  RawBuffer b;
  b.format = packed_format(PixelFormat::mjpeg, 64, 48);
  b.bytes = storage;
  b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_MAPPED;
  b.device_sequence = static_cast<std::uint32_t>(1000 + n);
  b.driver_timestamp_sec = 12345 + n;
  b.driver_timestamp_usec = 678 * n;
  b.sequence = n * 2;
  b.timestamp_us = 12345000000 + n * 40000;
  return b;
}

std::uintmax_t write_recording(const std::filesystem::path& path, int frames) {
  recording::Writer w(path, {{"camera", {{"card", "test"}}}, {"note", "unit test"}}, 0.0);
  std::vector<std::uint8_t> storage;
  for (int n = 0; n < frames; ++n) w.append(frame(n, storage));
  EXPECT_EQ(w.frames_written(), frames);
  return w.bytes_written();
}

TEST(Recording, RoundTripKeepsEveryFieldAndTheMetadata) {
  TempDir dir;
  const auto path = dir.path() / "run.gyrodrec";
  write_recording(path, 6);
  recording::Reader r(path);
  EXPECT_EQ(r.metadata()["note"], "unit test");
  EXPECT_EQ(r.metadata()["camera"]["card"], "test");
  EXPECT_TRUE(r.metadata().contains("created_utc"));
  EXPECT_EQ(r.metadata()["format_version"], 1);
  recording::FrameRecord rec;
  std::vector<std::uint8_t> payload;
  std::vector<std::uint8_t> expected;
  for (int n = 0; n < 6; ++n) {
    ASSERT_TRUE(r.next(rec, payload)) << n;
    const RawBuffer b = frame(n, expected);
    EXPECT_EQ(payload, expected);
    EXPECT_EQ(rec.fourcc, V4L2_PIX_FMT_MJPEG);
    EXPECT_EQ(rec.width_px, 64U);
    EXPECT_EQ(rec.flags, b.flags);
    EXPECT_EQ(rec.device_sequence, b.device_sequence);
    EXPECT_EQ(rec.driver_timestamp_sec, b.driver_timestamp_sec);
    EXPECT_EQ(rec.driver_timestamp_usec, b.driver_timestamp_usec);
    EXPECT_EQ(rec.sequence, b.sequence);
    EXPECT_EQ(rec.timestamp_us, b.timestamp_us);
  }
  EXPECT_FALSE(r.next(rec, payload));
  EXPECT_EQ(r.end(), recording::End::clean);
  EXPECT_TRUE(recording::Reader::is_recording(path));
}

TEST(Recording, NeverOverwritesAndRefusesAFormatChange) {
  TempDir dir;
  const auto path = dir.path() / "run.gyrodrec";
  write_recording(path, 1);
  EXPECT_THROW(recording::Writer(path, {}), InputError);
  recording::Writer w(dir.path() / "other.gyrodrec", {});
  std::vector<std::uint8_t> storage;
  w.append(frame(0, storage));
  RawBuffer b = frame(1, storage);
  b.format.size_image += 4096;  // a driver's buffer size, e.g. after a reopen: the same frames
  EXPECT_NO_THROW(w.append(b));
  b.format.width_px = 32;
  EXPECT_THROW(w.append(b), InputError);
  EXPECT_EQ(w.frames_written(), 2);
}

TEST(Recording, AFileCutAnywhereReadsBackToItsLastCompleteFrame) {
  TempDir dir;
  const auto full = dir.path() / "full.gyrodrec";
  write_recording(full, 4);
  std::ifstream in(full, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Where the file header and each frame record end.
  std::vector<std::size_t> ends;
  {
    recording::Reader r(full);
    recording::FrameRecord rec;
    std::vector<std::uint8_t> payload;
    std::vector<std::size_t> sizes;
    std::size_t records = 0;
    while (r.next(rec, payload)) {
      sizes.push_back(recording::kFrameHeaderBytes + payload.size());
      records += sizes.back();
    }
    std::size_t at = bytes.size() - records;
    ends.push_back(at);
    for (const auto size : sizes) ends.push_back(at += size);
  }
  ASSERT_EQ(ends.size(), 5U);
  for (std::size_t cut = ends[0]; cut <= bytes.size(); cut += 7) {
    const auto path = dir.path() / ("cut" + std::to_string(cut));
    std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut));
    recording::Reader r(path);
    recording::FrameRecord rec;
    std::vector<std::uint8_t> payload;
    int frames = 0;
    while (r.next(rec, payload)) ++frames;
    const auto complete = static_cast<int>(std::upper_bound(ends.begin(), ends.end(), cut) - ends.begin()) - 1;
    EXPECT_EQ(frames, complete) << "cut at " << cut;
    const bool on_boundary = std::find(ends.begin(), ends.end(), cut) != ends.end();
    EXPECT_EQ(r.end(), on_boundary ? recording::End::clean : recording::End::truncated) << cut;
    std::filesystem::remove(path);
  }
  // A file cut inside its own header is refused outright.
  const auto stub = dir.path() / "stub";
  std::ofstream(stub, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(ends[0] - 3));
  EXPECT_THROW(recording::Reader{stub}, InputError);
}

TEST(Recording, DamageStopsTheReaderAtTheLastIntactFrame) {
  TempDir dir;
  const auto path = dir.path() / "run.gyrodrec";
  write_recording(path, 5);
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(f.tellg());
  // The last record's payload: its last byte. Then a header byte of the 4th record.
  for (const std::size_t offset : {size - 1, size - (100 + 37 * 4) - 80 - 40}) {
    f.seekg(static_cast<std::streamoff>(offset));
    char c = 0;
    f.read(&c, 1);
    c = static_cast<char>(c ^ 0x5A);
    f.seekp(static_cast<std::streamoff>(offset));
    f.write(&c, 1);
  }
  f.close();
  recording::Reader r(path);
  recording::FrameRecord rec;
  std::vector<std::uint8_t> payload;
  int frames = 0;
  while (r.next(rec, payload)) ++frames;
  EXPECT_EQ(frames, 3);
  EXPECT_EQ(r.end(), recording::End::damaged);
  EXPECT_NE(r.end_reason().find("after 3 frames"), std::string::npos) << r.end_reason();
}

TEST(Recording, SomethingElseIsNotTakenForARecording) {
  TempDir dir;
  const auto path = dir.path() / "x";
  std::ofstream(path) << "GYRODREX and then some";
  EXPECT_FALSE(recording::Reader::is_recording(path));
  EXPECT_THROW(recording::Reader{path}, InputError);
  const auto future = dir.path() / "future";
  write_recording(future, 1);
  std::fstream f(future, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(8);
  const char version[4] = {9, 0, 0, 0};
  f.write(version, 4);
  f.close();
  try {
    recording::Reader r(future);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 9"), std::string::npos) << e.what();
  }
}

std::unique_ptr<Capture> replay_as_fast_as_possible(const std::filesystem::path& path) {
  CaptureOptions options;
  options.pacing = Pacing::as_fast_as_possible();
  return open_capture("replay:" + path.string(), options);
}

struct Seen {
  std::int64_t sequence = 0;
  std::int64_t timestamp_us = 0;
  std::int64_t lost = 0;
  std::vector<std::uint8_t> raw;
  cv::Mat grey;
};

TEST(Recording, ALiveCaptureRecordedReplaysBitForBit) {
  TempDir dir;
  const auto path = dir.path() / "live.gyrodrec";
  std::vector<Seen> live;
  {
    FakeDeviceConfig device;
    device.pacing = Pacing::as_fast_as_possible();
    device.formats = {PixelFormat::mjpeg};
    device.faults = parse_fault_plan("gap@10:2,error@20,corrupt@25");
    device.sequence_base = 4000;
    CaptureSettings settings;
    settings.overflow = OverflowPolicy::block;
    auto fc = make_fake_capture(std::make_unique<PatternSource>(60), device, settings);
    std::unique_ptr<recording::Writer> writer;
    drain(*fc.capture, 20.0, [&](const Frame& f) {
      if (f.sequence() < 5) return;  // the recording starts mid-run: its numbers are not 0-based
      if (!writer) {
        writer = std::make_unique<recording::Writer>(path, to_json(fc.capture->info()));
      }
      writer->append(f.raw());
      Seen seen;
      seen.sequence = f.sequence();
      seen.timestamp_us = f.raw().timestamp_us;
      seen.lost = f.frames_lost();
      seen.raw.assign(f.raw().bytes.begin(), f.raw().bytes.end());
      seen.grey = f.grey().clone();
      live.push_back(std::move(seen));
    });
  }
  ASSERT_EQ(live.size(), 51U);
  ASSERT_EQ(live.front().sequence, 5);
  auto replay = replay_as_fast_as_possible(path);
  std::size_t i = 0;
  drain(*replay, 20.0, [&](const Frame& f) {
    ASSERT_LT(i, live.size());
    const Seen& s = live[i++];
    EXPECT_EQ(f.sequence(), s.sequence);  // the recorded numbers, gaps and all
    EXPECT_EQ(f.raw().timestamp_us, s.timestamp_us);
    EXPECT_EQ(f.raw().timestamp_source, TimestampSource::start_of_exposure);  // as recorded
    EXPECT_EQ(f.frames_lost(), s.lost - live.front().lost);                   // counted from the replay's first frame
    ASSERT_EQ(f.raw().bytes.size(), s.raw.size());
    EXPECT_EQ(std::memcmp(f.raw().bytes.data(), s.raw.data(), s.raw.size()), 0);
    EXPECT_EQ(cv::norm(f.grey(), s.grey, cv::NORM_INF), 0.0);
  });
  EXPECT_EQ(i, live.size());
  EXPECT_EQ(replay->info().granted.format.pixel_format, PixelFormat::mjpeg);
}

TEST(Recording, RecordedDequeueTimesReplayAsDequeueTimes) {
  // A driver without MONOTONIC timestamps: the capture used its dequeue time. A replay
  // keeps those times and says what they are, instead of passing them off as the driver's.
  TempDir dir;
  const auto path = dir.path() / "dequeue.gyrodrec";
  std::vector<std::int64_t> live;
  {
    FakeDeviceConfig device;
    device.pacing = Pacing::as_fast_as_possible();
    device.monotonic_timestamps = false;
    CaptureSettings settings;
    settings.overflow = OverflowPolicy::block;
    auto fc = make_fake_capture(std::make_unique<PatternSource>(10), device, settings);
    std::unique_ptr<recording::Writer> writer;
    drain(*fc.capture, 20.0, [&](const Frame& f) {
      if (!writer) writer = std::make_unique<recording::Writer>(path, to_json(fc.capture->info()));
      EXPECT_EQ(f.raw().timestamp_source, TimestampSource::dequeue_time);
      writer->append(f.raw());
      live.push_back(f.raw().timestamp_us);
    });
  }
  ASSERT_EQ(live.size(), 10U);
  auto replay = replay_as_fast_as_possible(path);
  std::size_t i = 0;
  drain(*replay, 20.0, [&](const Frame& f) {
    ASSERT_LT(i, live.size());
    EXPECT_EQ(f.raw().timestamp_us, live[i++]);
    EXPECT_EQ(f.raw().timestamp_source, TimestampSource::dequeue_time);
  });
  EXPECT_EQ(i, live.size());
  EXPECT_TRUE(replay->info().driver_timestamps);  // the fake's clock is MONOTONIC; the source says the rest
  EXPECT_EQ(replay->info().timestamp_source, TimestampSource::dequeue_time);
}

// v4l2-ctl --stream-to-hdr: per frame a big-endian 'Vhdr' and a big-endian length.
void write_hdr(const std::filesystem::path& path, const std::vector<std::vector<std::uint8_t>>& frames) {
  std::ofstream out(path, std::ios::binary);
  for (const auto& f : frames) {
    const std::uint32_t id = htonl(v4l2_fourcc('V', 'h', 'd', 'r'));
    const std::uint32_t length = htonl(static_cast<std::uint32_t>(f.size()));
    out.write(reinterpret_cast<const char*>(&id), 4);
    out.write(reinterpret_cast<const char*>(&length), 4);
    out.write(reinterpret_cast<const char*>(f.data()), static_cast<std::streamsize>(f.size()));
  }
}

TEST(Recording, V4l2CtlStreamToHdrFilesReplay) {
  TempDir dir;
  std::vector<std::vector<std::uint8_t>> jpegs;
  std::vector<std::vector<std::uint8_t>> greys;
  MjpegEncoder encoder(90);
  PatternSource pattern(12);
  SourceFrame sf;
  while (pattern.next(sf)) {
    const auto j = encoder.encode(sf.bytes.data(), 64, 64, 48);
    jpegs.emplace_back(j.begin(), j.end());
    greys.push_back(sf.bytes);
  }
  write_hdr(dir.path() / "mjpeg.hdr", jpegs);
  write_hdr(dir.path() / "grey.hdr", greys);
  CaptureOptions options;
  options.pacing = Pacing::as_fast_as_possible();
  options.camera.fps = 30.0;
  auto mjpeg = open_capture("replay:" + (dir.path() / "mjpeg.hdr").string(), options);
  std::int64_t n = 0;
  drain(*mjpeg, 20.0, [&](const Frame& f) {
    EXPECT_EQ(f.sequence(), n);
    EXPECT_EQ(f.raw().timestamp_us, std::llround(static_cast<double>(n) * 1e6 / 30.0));
    EXPECT_EQ(f.grey().cols, 64);
    ++n;
  });
  EXPECT_EQ(n, 12);
  // GREY files do not say their size: [camera] must.
  EXPECT_THROW((void)open_capture("replay:" + (dir.path() / "grey.hdr").string(), options), InputError);
  options.camera.format = PixelFormat::grey;
  options.camera.width_px = 64;
  options.camera.height_px = 48;
  auto grey = open_capture("replay:" + (dir.path() / "grey.hdr").string(), options);
  n = 0;
  drain(*grey, 20.0, [&](const Frame& f) {
    EXPECT_EQ(PatternSource::index_of(f.grey()), n);
    ++n;
  });
  EXPECT_EQ(n, 12);
}

}  // namespace
}  // namespace gyrod::capture
