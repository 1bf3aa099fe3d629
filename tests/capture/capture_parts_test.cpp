// The small parts of the capture: sequence rebasing, payload checks, the fault-plan,
// pacing and source grammars, pixel formats and [camera] validation.
#include <limits>

#include <gtest/gtest.h>

#include "capture/camera_config.hpp"
#include "capture/fault_plan.hpp"
#include "capture/open_capture.hpp"
#include "capture/pacing.hpp"
#include "capture/payload_check.hpp"
#include "capture/pixel_format.hpp"
#include "capture/sequence_tracker.hpp"
#include "capture/timestamp_guard.hpp"
#include "capture/timestamp_source.hpp"
#include "core/error.hpp"

namespace gyrod::capture {
namespace {

TEST(SequenceTracker, RebasesOnTheFirstFrameAndCountsGaps) {
  SequenceTracker t;
  EXPECT_EQ(t.next(500, 10.00, true).sequence, 0);
  EXPECT_EQ(t.next(501, 10.04, true).sequence, 1);
  const auto gap = t.next(505, 10.20, true);
  EXPECT_EQ(gap.sequence, 5);
  EXPECT_EQ(gap.missing, 3);
  EXPECT_NEAR(t.frame_interval_s(), 0.04, 1e-9);
}

TEST(SequenceTracker, WrapsAroundAt32Bits) {
  SequenceTracker t;
  t.next(0xFFFFFFFEU, 1.0, true);
  const auto a = t.next(0xFFFFFFFFU, 1.04, true);
  const auto b = t.next(1U, 1.12, true);
  EXPECT_EQ(a.sequence, 1);
  EXPECT_EQ(b.sequence, 3);
  EXPECT_EQ(b.missing, 1);
}

TEST(SequenceTracker, ARepeatOrStepBackIsAnAnomalyTakenAsTheNextFrame) {
  SequenceTracker t;
  t.next(10, 1.0, true);
  const auto repeat = t.next(10, 1.04, true);
  EXPECT_TRUE(repeat.anomaly);
  EXPECT_EQ(repeat.sequence, 1);
  const auto back = t.next(3, 1.08, true);
  EXPECT_TRUE(back.anomaly);
  EXPECT_EQ(back.sequence, 2);
  EXPECT_EQ(back.missing, 0);
}

TEST(SequenceTracker, AReopenIsBridgedByTimeAndTheMeasuredInterval) {
  SequenceTracker t;
  for (int i = 0; i < 10; ++i) t.next(static_cast<std::uint32_t>(i), 100.0 + 0.04 * i, true);  // seq 0..9
  t.new_session();
  const auto after = t.next(0, 100.36 + 1.0, true);  // one second later, numbering restarted
  EXPECT_EQ(after.sequence, 9 + 25);
  EXPECT_EQ(after.missing, 24);
  EXPECT_EQ(t.next(1, 100.36 + 1.04, true).sequence, 35);  // then the driver's numbers again
  t.new_session();
  const auto other_clock = t.next(77, 5.0, false);  // no common clock: cannot estimate
  EXPECT_EQ(other_clock.sequence, 36);
  EXPECT_EQ(other_clock.missing, 0);
}

// Hardening: timestamps used to be taken as they came (t = 1e298 s overflowed; one
// INT64_MAX spoilt a fit; a 300 s step back was accepted silently).
TEST(TimestampGuard, ImpossibleTimesAreGapsNotTimes) {
  TimestampGuard g;
  EXPECT_EQ(g.next(1'000'000).t_us, 1'000'000);
  EXPECT_EQ(g.next(1'040'000).t_us, 1'040'000);
  const auto bad = g.next(std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(bad.kind, TimestampGuard::Step::Kind::invalid);
  EXPECT_EQ(bad.t_us, 1'080'000) << "the dropped frame's slot";
  EXPECT_EQ(g.next(0, false).kind, TimestampGuard::Step::Kind::invalid);
  EXPECT_EQ(g.next(1'120'000).kind, TimestampGuard::Step::Kind::ok);
  EXPECT_EQ(g.next(std::numeric_limits<std::int64_t>::min()).kind, TimestampGuard::Step::Kind::invalid);
}

TEST(TimestampGuard, OneBadFrameIsDroppedAndTheTimelineGoesOn) {
  TimestampGuard g;
  for (std::int64_t i = 0; i < 10; ++i) ASSERT_EQ(g.next(i * 40'000).kind, TimestampGuard::Step::Kind::ok);
  const auto spike = g.next(5'000'000'000);  // 5000 s ahead, one frame only
  EXPECT_EQ(spike.kind, TimestampGuard::Step::Kind::jump);
  EXPECT_NEAR(spike.jump_s, 5000.0 - 0.36, 1e-9);
  const auto next = g.next(11 * 40'000);
  EXPECT_EQ(next.kind, TimestampGuard::Step::Kind::ok);
  EXPECT_EQ(next.t_us, 11 * 40'000) << "back on the old timeline, unshifted";
}

TEST(TimestampGuard, AClockThatStepsBackIsReanchoredWithoutAStep) {
  TimestampGuard g;
  for (std::int64_t i = 0; i < 10; ++i) (void)g.next(1'000'000'000 + i * 40'000);
  const std::int64_t back = 300'000'000;
  EXPECT_EQ(g.next(1'000'000'000 + 10 * 40'000 - back).kind, TimestampGuard::Step::Kind::jump);
  const auto after = g.next(1'000'000'000 + 11 * 40'000 - back);
  ASSERT_EQ(after.kind, TimestampGuard::Step::Kind::ok);
  EXPECT_EQ(after.t_us, 1'000'000'000 + 11 * 40'000) << "the measurement's time runs on";
  EXPECT_EQ(g.next(1'000'000'000 + 12 * 40'000 - back).t_us, 1'000'000'000 + 12 * 40'000);
}

TEST(TimestampGuard, TimeThatPassedIsKept) {
  TimestampGuard g;
  for (std::int64_t i = 0; i < 10; ++i) (void)g.next(i * 40'000);
  // A forward step within a session: dropped, then confirmed by the next frame: real time.
  EXPECT_EQ(g.next(60'000'000).kind, TimestampGuard::Step::Kind::jump);
  EXPECT_EQ(g.next(60'040'000).t_us, 60'040'000);
  // After a reopen (an unplugged camera), an hour's outage is simply a gap.
  g.new_session();
  const auto resumed = g.next(3'660'040'000);
  EXPECT_EQ(resumed.kind, TimestampGuard::Step::Kind::ok);
  EXPECT_EQ(resumed.t_us, 3'660'040'000);
  // Small jitter back is taken as it is.
  EXPECT_EQ(g.next(3'660'030'000).kind, TimestampGuard::Step::Kind::ok);
}

TEST(PixelFormat, AFormatFromAFileIsValidatedOnce) {
  EXPECT_NO_THROW(validate_frame_format(packed_format(PixelFormat::grey, 640, 480), "t"));
  FrameFormat empty = packed_format(PixelFormat::grey, 0, 0);
  EXPECT_THROW(validate_frame_format(empty, "t"), InputError);
  FrameFormat huge = packed_format(PixelFormat::grey, 640, 480);
  huge.size_image = 4294967295U;
  try {
    validate_frame_format(huge, "recording x");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("recording x: a buffer size (size_image) of 4294967295"), std::string::npos)
        << e.what();
  }
  FrameFormat short_rows = packed_format(PixelFormat::yuyv, 640, 480);
  short_rows.bytes_per_line = 640;
  EXPECT_THROW(validate_frame_format(short_rows, "t"), InputError);
  EXPECT_THROW(validate_frame_format(packed_format(PixelFormat::mjpeg, 20000, 20000), "t"), InputError);
}

TEST(PayloadCheck, UncompressedNeedsEveryRow) {
  const FrameFormat grey = packed_format(PixelFormat::grey, 64, 48);
  std::vector<std::uint8_t> bytes(64 * 48, 1);
  EXPECT_EQ(check_payload(grey, bytes, bytes.size()), PayloadProblem::none);
  EXPECT_EQ(check_payload(grey, std::span(bytes).first(64 * 47), bytes.size()), PayloadProblem::too_small);
  EXPECT_EQ(check_payload(grey, std::span(bytes).first(0), bytes.size()), PayloadProblem::empty);
  EXPECT_EQ(check_payload(grey, bytes, bytes.size() - 1), PayloadProblem::too_large);
  FrameFormat padded = packed_format(PixelFormat::yuyv, 64, 48);
  padded.bytes_per_line = 160;
  std::vector<std::uint8_t> rows(160 * 47 + 128, 1);  // the last row needs no padding
  EXPECT_EQ(check_payload(padded, rows, rows.size()), PayloadProblem::none);
  EXPECT_EQ(check_payload(padded, std::span(rows).first(rows.size() - 1), rows.size()), PayloadProblem::too_small);
}

TEST(PayloadCheck, MjpegNeedsSoiEoiAndSomeSubstance) {
  const FrameFormat mjpeg = packed_format(PixelFormat::mjpeg, 64, 48);
  std::vector<std::uint8_t> jpeg(400, 0x11);
  jpeg[0] = 0xFF;
  jpeg[1] = 0xD8;
  jpeg[398] = 0xFF;
  jpeg[399] = 0xD9;
  EXPECT_EQ(check_payload(mjpeg, jpeg, 4096), PayloadProblem::none);
  std::vector<std::uint8_t> padded = jpeg;
  padded.resize(1000, 0x00);  // zeros after EOI, as some cameras send
  EXPECT_EQ(check_payload(mjpeg, padded, 4096), PayloadProblem::none);
  EXPECT_EQ(check_payload(mjpeg, std::span(jpeg).first(300), 4096), PayloadProblem::no_jpeg_end);
  EXPECT_EQ(check_payload(mjpeg, std::span(jpeg).first(100), 4096), PayloadProblem::too_small);
  jpeg[1] = 0xD9;
  EXPECT_EQ(check_payload(mjpeg, jpeg, 4096), PayloadProblem::no_jpeg_start);
}

TEST(FaultPlan, ParsesEveryKind) {
  const auto plan = parse_fault_plan(
      "unplug@100:0.5,eio@7,stall@200:0.25,gap@300:5,error@50,corrupt@1,truncated@2,tiny@3,empty@4,stray@6");
  ASSERT_EQ(plan.size(), 10U);
  EXPECT_EQ(plan[0].kind, FaultKind::unplug);
  EXPECT_EQ(plan[0].frame, 100);
  EXPECT_DOUBLE_EQ(plan[0].seconds, 0.5);
  EXPECT_EQ(plan[1].kind, FaultKind::io_error);
  EXPECT_EQ(plan[2].kind, FaultKind::stall);
  EXPECT_DOUBLE_EQ(plan[2].seconds, 0.25);
  EXPECT_EQ(plan[3].kind, FaultKind::sequence_gap);
  EXPECT_EQ(plan[3].count, 5);
  EXPECT_EQ(plan[9].kind, FaultKind::stray_index);
  EXPECT_TRUE(parse_fault_plan("").empty());
}

TEST(FaultPlan, RejectsWhatItCannotParseNamingTheItem) {
  for (const char* bad : {"unplug", "bogus@3", "gap@3:0.5", "stall@-1", "error@x", "stall@3:-2"}) {
    try {
      (void)parse_fault_plan(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

TEST(Pacing, ParsesMaxRealtimeAndFactors) {
  EXPECT_EQ(Pacing::parse("max").mode, Pacing::Mode::max);
  EXPECT_EQ(Pacing::parse("realtime").mode, Pacing::Mode::timestamps);
  EXPECT_DOUBLE_EQ(Pacing::parse("realtime").speed, 1.0);
  EXPECT_DOUBLE_EQ(Pacing::parse("4").speed, 4.0);
  EXPECT_DOUBLE_EQ(Pacing::parse("0.5").speed, 0.5);
  for (const char* bad : {"", "fast", "0", "-2", "4x", "nan"}) {
    EXPECT_THROW((void)Pacing::parse(bad), InputError) << bad;
  }
}

TEST(SourceSpec, KnowsCamerasReplaysAndTheSimulator) {
  EXPECT_EQ(parse_source("sim").kind, SourceSpec::Kind::sim);
  const auto cam = parse_source("v4l2:/dev/video2");
  EXPECT_EQ(cam.kind, SourceSpec::Kind::v4l2);
  EXPECT_EQ(cam.path, "/dev/video2");
  const auto by_id = parse_source("/dev/v4l/by-id/usb-Logitech_C920-video-index0");
  EXPECT_EQ(by_id.kind, SourceSpec::Kind::v4l2);
  EXPECT_EQ(by_id.path, "/dev/v4l/by-id/usb-Logitech_C920-video-index0");
  const auto replay = parse_source("replay:/data/run 1");
  EXPECT_EQ(replay.kind, SourceSpec::Kind::replay);
  EXPECT_EQ(replay.path, "/data/run 1");
  for (const char* bad : {"", "camera", "v4l2:video0", "replay:", "simulator"}) {
    EXPECT_THROW((void)parse_source(bad), InputError) << bad;
  }
}

TEST(OpenCapture, ReplayOfSomethingMissingOrUnreadableFailsAtOnce) {
  CaptureOptions options;
  EXPECT_THROW((void)open_capture("replay:/nonexistent/gyrod", options), InputError);
  EXPECT_THROW((void)open_capture("replay:/etc/hostname", options), InputError);  // not a video either
  EXPECT_THROW((void)open_capture("replay:/tmp", options), InputError);           // no frames.csv
}

TEST(TimestampSource, FlagsSayWhatTheTimeIsAndRoundTrip) {
  EXPECT_EQ(timestamp_source(V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_SOE),
            TimestampSource::start_of_exposure);
  EXPECT_EQ(timestamp_source(V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_EOF),
            TimestampSource::end_of_frame);
  EXPECT_EQ(timestamp_source(V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN | V4L2_BUF_FLAG_TSTAMP_SRC_SOE),
            TimestampSource::dequeue_time);
  EXPECT_EQ(timestamp_source(V4L2_BUF_FLAG_TIMESTAMP_COPY), TimestampSource::dequeue_time);
  EXPECT_EQ(timestamp_source(V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | 0x00040000U), TimestampSource::unknown);
  for (const auto s : {TimestampSource::start_of_exposure, TimestampSource::end_of_frame, TimestampSource::mid_exposure,
                       TimestampSource::dequeue_time, TimestampSource::unknown}) {
    const std::uint32_t flags = timestamp_flags(s) | V4L2_BUF_FLAG_ERROR;
    EXPECT_EQ(timestamp_source(flags), s) << to_string(s);
    EXPECT_EQ(flags & V4L2_BUF_FLAG_TIMESTAMP_MASK, static_cast<std::uint32_t>(V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC));
  }
  EXPECT_EQ(to_string(TimestampSource::mid_exposure), "mid_exposure");
}

TEST(PixelFormat, NamesAndFourccs) {
  EXPECT_EQ(parse_pixel_format("GREY"), PixelFormat::grey);
  EXPECT_EQ(parse_pixel_format("yuyv"), PixelFormat::yuyv);
  EXPECT_EQ(parse_pixel_format("MJPG"), PixelFormat::mjpeg);
  EXPECT_THROW((void)parse_pixel_format("rgb24"), InputError);
  EXPECT_EQ(fourcc_string(V4L2_PIX_FMT_MJPEG), "MJPG");
  EXPECT_EQ(pixel_format_from_fourcc(V4L2_PIX_FMT_JPEG), PixelFormat::mjpeg);
  EXPECT_FALSE(pixel_format_from_fourcc(V4L2_PIX_FMT_RGB24).has_value());
  const auto yuyv = packed_format(PixelFormat::yuyv, 640, 480);
  EXPECT_EQ(yuyv.bytes_per_line, 1280U);
  EXPECT_EQ(yuyv.size_image, 1280U * 480U);
}

TEST(PixelFormat, EqualityIgnoresOnlyTheDriversBufferSize) {
  const FrameFormat a = packed_format(PixelFormat::mjpeg, 640, 480);
  FrameFormat b = a;
  b.size_image = a.size_image * 2;
  EXPECT_EQ(a, b);
  b.height_px = 240;
  EXPECT_NE(a, b);
  b = a;
  b.fourcc = V4L2_PIX_FMT_JPEG;
  EXPECT_NE(a, b);
  FrameFormat c = packed_format(PixelFormat::grey, 640, 480);
  FrameFormat d = c;
  d.bytes_per_line = 704;
  EXPECT_NE(c, d);
}

TEST(SequenceTracker, KeepingTheNumberingStartsAtTheFirstDeviceNumber) {
  SequenceTracker t(true);
  EXPECT_EQ(t.next(500, 0.0, true).sequence, 500);
  EXPECT_EQ(t.first_sequence(), 500);
  const auto s = t.next(503, 0.12, true);
  EXPECT_EQ(s.sequence, 503);
  EXPECT_EQ(s.missing, 2);
  SequenceTracker rebased;
  EXPECT_EQ(rebased.next(500, 0.0, true).sequence, 0);
  EXPECT_EQ(rebased.first_sequence(), 0);
}

TEST(CameraConfig, RejectsNonsenseNamingTheKey) {
  CameraConfig ok;
  EXPECT_NO_THROW(validate(ok));
  auto expect_bad = [](CameraConfig c, const char* key) {
    try {
      validate(c);
      ADD_FAILURE() << key;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  CameraConfig c = ok;
  c.width_px = 640;
  expect_bad(c, "width and height");
  c = ok;
  c.buffer_count = 1;
  expect_bad(c, "buffers");
  c = ok;
  c.controls.exposure_s = 2.0;
  expect_bad(c, "exposure_s");
  c = ok;
  c.controls.power_line_hz = 55;
  expect_bad(c, "power_line_hz");
  c = ok;
  c.fps = -1.0;
  expect_bad(c, "fps");
}

}  // namespace
}  // namespace gyrod::capture
