// Image-sequence directories and video files replayed through the fake V4L2 device:
// every frame, in order, with the times of frames.csv; strict frames.csv parsing.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "capture/fake_v4l2_device.hpp"
#include "capture/image_sequence_reader.hpp"
#include "capture/image_sequence_writer.hpp"
#include "capture/open_capture.hpp"
#include "capture_test_support.hpp"
#include "core/error.hpp"

namespace gyrod::capture {
namespace {

using testing::drain;
using testing::PatternSource;
using testing::TempDir;

cv::Mat pattern_image(std::int64_t n) {
  PatternSource p(n + 1);
  SourceFrame f;
  for (std::int64_t i = 0; i <= n; ++i) p.next(f);
  return cv::Mat(48, 64, CV_8UC1, f.bytes.data()).clone();
}

void write_csv(const std::filesystem::path& dir, const std::string& text) {
  std::ofstream(dir / "frames.csv", std::ios::binary) << text;
}

TEST(ImageSequence, FramesCsvIsParsedStrictlyWithTheLineNamed) {
  TempDir dir;
  const auto expect_bad = [&](const std::string& csv, const std::string& says) {
    write_csv(dir.path(), csv);
    try {
      image_sequence::Reader r(dir.path());
      ADD_FAILURE() << csv;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  expect_bad("file,time\na.png,0\n", "header");
  expect_bad("file,t\na.png,zero\n", "line 2");
  expect_bad("file,t\na.png,0\nb.png,0.04\nc.png,0.04\n", "line 4: times must increase");
  expect_bad("file,t\n", "no frames");
  std::filesystem::remove(dir.path() / "frames.csv");
  expect_bad("", "frames.csv");
  write_csv(dir.path(),
            "\xEF\xBB\xBF"
            "file,t\r\nx,y.png,0.5\r\n\r\nz.png,1.25\r\n");  // BOM, CRLF, comma in a name
  image_sequence::Reader r(dir.path());
  ASSERT_EQ(r.entries().size(), 2U);
  EXPECT_EQ(r.entries()[0].file, "x,y.png");
  EXPECT_DOUBLE_EQ(r.entries()[1].t_s, 1.25);
  EXPECT_FALSE(r.numbered_by_file_name());
  EXPECT_EQ(r.entries()[1].sequence, 1);
}

TEST(ImageSequence, ASimulatorDirectoryReplaysEveryFrameInOrderWithItsTimes) {
  TempDir dir;
  std::vector<std::int64_t> numbers;
  std::vector<double> times;
  {
    image_sequence::Writer w(dir.path(), image_sequence::ImageFormat::png);
    for (std::int64_t n = 0; n < 40; ++n) {
      if (n == 7 || n == 8 || n == 30) continue;  // lost frames: gaps in the names, as gyrosim writes
      const double t = static_cast<double>(n) / 25.0 + (n % 3) * 1e-4;  // jitter
      w.write(pattern_image(n), n, t);
      numbers.push_back(n);
      times.push_back(t);
    }
  }
  CaptureOptions options;
  options.pacing = Pacing::as_fast_as_possible();
  auto capture = open_capture("replay:" + dir.path().string(), options);
  std::size_t i = 0;
  const PopResult end = drain(*capture, 20.0, [&](const Frame& f) {
    ASSERT_LT(i, numbers.size());
    EXPECT_EQ(f.sequence(), numbers[i]);
    EXPECT_EQ(f.raw().timestamp_us, std::llround(times[i] * 1e6));
    EXPECT_NEAR(f.timestamp_s(), times[i], 1e-6);
    EXPECT_EQ(f.raw().timestamp_source, TimestampSource::mid_exposure);  // frames.csv's t, said so
    EXPECT_EQ(PatternSource::index_of(f.grey()), numbers[i]);
    EXPECT_EQ(cv::norm(f.grey(), pattern_image(numbers[i]), cv::NORM_INF), 0.0);
    ++i;
  });
  EXPECT_EQ(end, PopResult::ended);
  EXPECT_EQ(i, numbers.size());
  const auto c = capture->counters();
  EXPECT_EQ(c.sequence_gaps, 3);  // the lost frames stay visible
  EXPECT_EQ(c.queue_drops, 0);
  EXPECT_EQ(capture->state(), CaptureState::ended);
  EXPECT_EQ(capture->info().timestamp_source, TimestampSource::mid_exposure);
}

TEST(ImageSequence, JpegAndPgmFramesWithFreeNamesUseTheRowOrder) {
  TempDir dir;
  std::string csv = "file,t\n";
  for (int n = 0; n < 6; ++n) {
    const std::string name =
        (n % 2 == 0 ? "frame_" + std::to_string(n) + ".pgm" : "shot-" + std::to_string(n) + ".jpg");
    cv::Mat colour;
    cv::cvtColor(pattern_image(n), colour, cv::COLOR_GRAY2BGR);
    cv::imwrite((dir.path() / name).string(), n % 2 == 0 ? pattern_image(n) : colour);
    csv += name + "," + std::to_string(0.5 * n) + "\n";
  }
  write_csv(dir.path(), csv);
  CaptureOptions options;
  options.pacing = Pacing::as_fast_as_possible();
  auto capture = open_capture("replay:" + dir.path().string(), options);
  std::int64_t n = 0;
  drain(*capture, 20.0, [&](const Frame& f) {
    EXPECT_EQ(f.sequence(), n);
    EXPECT_EQ(f.raw().timestamp_us, 500000 * n);
    if (n % 2 == 0) {
      EXPECT_EQ(PatternSource::index_of(f.grey()), n);  // PGM is exact
    }
    ++n;
  });
  EXPECT_EQ(n, 6);
}

TEST(ImageSequence, RealtimePacingWithASpeedFactorFollowsFramesCsv) {
  TempDir dir;
  {
    image_sequence::Writer w(dir.path(), image_sequence::ImageFormat::pgm);
    for (int n = 0; n < 11; ++n) w.write(pattern_image(n), n, 0.1 * n);  // 1 s of recording
  }
  CaptureOptions options;
  options.pacing = Pacing::parse("5");
  const auto t0 = std::chrono::steady_clock::now();
  auto capture = open_capture("replay:" + dir.path().string(), options);
  std::int64_t n = 0;
  drain(*capture, 20.0, [&](const Frame&) { ++n; });
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(n, 11);
  // The schedule exactly, the wall clock only from below: a slow machine cannot fail this.
  const auto log = dynamic_cast<FakeV4l2Device&>(capture->device()).pacing_log();
  ASSERT_EQ(log.size(), 11U);
  for (std::size_t k = 0; k < log.size(); ++k) {
    EXPECT_NEAR(log[k].due_s, 0.1 * static_cast<double>(k) / 5.0, 1e-6) << k;
    EXPECT_GE(log[k].late_s, 0.0);
  }
  EXPECT_GE(elapsed, 1.0 / 5.0);
}

TEST(VideoFile, AnyVideoOpenCvReadsReplaysAsGrey) {
  TempDir dir;
  const auto path = dir.path() / "clip.avi";
  {
    cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 20.0, cv::Size(64, 48), true);
    ASSERT_TRUE(writer.isOpened());
    for (int n = 0; n < 15; ++n) {
      cv::Mat colour;
      cv::cvtColor(pattern_image(n), colour, cv::COLOR_GRAY2BGR);
      writer.write(colour);
    }
  }
  CaptureOptions options;
  options.pacing = Pacing::as_fast_as_possible();
  auto capture = open_capture("replay:" + path.string(), options);
  std::int64_t n = 0;
  drain(*capture, 20.0, [&](const Frame& f) {
    EXPECT_EQ(f.sequence(), n);
    EXPECT_EQ(f.raw().timestamp_us, 50000 * n);
    EXPECT_EQ(f.grey().cols, 64);
    EXPECT_LT(cv::norm(f.grey()(cv::Rect(8, 8, 48, 32)), pattern_image(n)(cv::Rect(8, 8, 48, 32)), cv::NORM_L1) /
                  (48.0 * 32.0),
              8.0);
    ++n;
  });
  EXPECT_EQ(n, 15);
}

}  // namespace
}  // namespace gyrod::capture
