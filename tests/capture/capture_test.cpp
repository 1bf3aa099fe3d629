// The real capture code (capture thread, queue, decoding, reopen) driven through the
// fake V4L2 device: every format, pacing, the overflow policies and every fault.
#include "capture/capture.hpp"

#include <cmath>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "capture/open_capture.hpp"
#include "capture_test_support.hpp"
#include "sim/measurement_simulator.hpp"

namespace gyrod::capture {
namespace {

using testing::drain;
using testing::fast_tuning;
using testing::LogCollector;
using testing::make_fake_capture;
using testing::PatternSource;
using testing::StateLog;
using Clock = std::chrono::steady_clock;

struct Rig {
  std::int64_t frames = 100;
  double fps = 25.0;
  FakeDeviceConfig device;
  CaptureSettings settings;
  Rig() {
    device.pacing = Pacing::as_fast_as_possible();
    settings.overflow = OverflowPolicy::block;
    settings.tuning = fast_tuning();
  }
};

testing::FakeCapture start(Rig s, LogCollector* log = nullptr, StateLog* states = nullptr,
                           PatternSource** source_out = nullptr) {
  auto source = std::make_unique<PatternSource>(s.frames, 64, 48, s.fps);
  if (source_out != nullptr) *source_out = source.get();
  if (log != nullptr) s.settings.log = log->sink();
  if (states != nullptr) s.settings.on_state = states->callback();
  return make_fake_capture(std::move(source), std::move(s.device), std::move(s.settings));
}

// Every frame checked against the pattern; returns the sequence numbers delivered.
std::vector<std::int64_t> collect(Capture& capture, double timeout_s = 20.0, bool exact_pixels = true) {
  std::vector<std::int64_t> sequences;
  std::int64_t delivered = 0;
  const PatternSource reference(1);
  EXPECT_EQ(drain(capture, timeout_s,
                  [&](const Frame& f) {
                    ++delivered;
                    EXPECT_EQ(f.grey().type(), CV_8UC1);
                    EXPECT_EQ(f.grey().cols, 64);
                    EXPECT_EQ(f.grey().rows, 48);
                    EXPECT_EQ(f.frames_lost(), f.sequence() + 1 - delivered);
                    if (exact_pixels) {
                      const std::int64_t index = PatternSource::index_of(f.grey());
                      EXPECT_EQ(f.grey().at<std::uint8_t>(20, 33), PatternSource::pixel(index, 33, 20));
                    }
                    sequences.push_back(f.sequence());
                  }),
            PopResult::ended);
  return sequences;
}

void wait_for_state(const Capture& capture, CaptureState state) {
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (capture.state() != state && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::vector<std::int64_t> iota(std::int64_t n) {
  std::vector<std::int64_t> v(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) v[static_cast<std::size_t>(i)] = i;
  return v;
}

TEST(Capture, GreyReplayAtMaxPacingDeliversEveryFrameInOrderWithItsTimestamp) {
  Rig s;
  s.frames = 300;
  PatternSource* source = nullptr;
  StateLog states;
  auto fc = start(s, nullptr, &states, &source);
  std::int64_t expected = 0;
  const PopResult end = drain(*fc.capture, 20.0, [&](const Frame& f) {
    EXPECT_EQ(f.sequence(), expected);
    EXPECT_EQ(PatternSource::index_of(f.grey()), expected);
    EXPECT_EQ(f.raw().timestamp_us, source->timestamp_us(expected));
    EXPECT_DOUBLE_EQ(f.timestamp_s(), static_cast<double>(source->timestamp_us(expected)) * 1e-6);
    EXPECT_EQ(f.frames_lost(), 0);
    EXPECT_EQ(f.raw().format.pixel_format, PixelFormat::grey);
    EXPECT_EQ(f.grey().data, f.raw().bytes.data());  // zero copy: a view of the driver's buffer
    ++expected;
  });
  EXPECT_EQ(end, PopResult::ended);
  EXPECT_EQ(expected, 300);
  const auto c = fc.capture->counters();
  EXPECT_EQ(c.delivered, 300);
  EXPECT_EQ(c.lost, 0);
  EXPECT_EQ(fc.capture->state(), CaptureState::ended);
  EXPECT_TRUE(states.saw(CaptureState::streaming));
  Frame after;
  EXPECT_EQ(fc.capture->pop(after, std::chrono::milliseconds(10)), PopResult::ended);
  const auto info = fc.capture->info();
  EXPECT_TRUE(info.valid);
  EXPECT_EQ(info.camera.driver, "gyrod-fake");
  EXPECT_EQ(info.granted.format.width_px, 64U);
  EXPECT_NEAR(info.granted.fps, 25.0, 1e-9);
}

TEST(Capture, YuyvIsDecodedToItsExactLuma) {
  Rig s;
  s.frames = 60;
  s.device.formats = {PixelFormat::mjpeg, PixelFormat::yuyv};
  s.settings.camera.format = PixelFormat::yuyv;
  auto fc = start(s);
  EXPECT_EQ(collect(*fc.capture), iota(60));
  EXPECT_EQ(fc.capture->info().granted.format.pixel_format, PixelFormat::yuyv);
}

TEST(Capture, MjpegIsDecodedToLumaCloseToTheOriginal) {
  Rig s;
  s.frames = 40;
  s.device.formats = {PixelFormat::mjpeg};
  s.device.mjpeg_quality = 95;
  auto fc = start(s);
  std::int64_t n = 0;
  EXPECT_EQ(drain(*fc.capture, 20.0,
                  [&](const Frame& f) {
                    EXPECT_EQ(f.sequence(), n);
                    double error = 0.0;
                    for (int y = 8; y < 40; ++y) {
                      for (int x = 8; x < 56; ++x) {
                        error += std::abs(f.grey().at<std::uint8_t>(y, x) - PatternSource::pixel(n, x, y));
                      }
                    }
                    EXPECT_LT(error / (32 * 48), 3.0) << "frame " << n;
                    ++n;
                  }),
            PopResult::ended);
  EXPECT_EQ(n, 40);
  EXPECT_EQ(fc.capture->counters().corrupt, 0);
}

TEST(Capture, FormatPreferenceIsGreyThenYuyvThenMjpeg) {
  Rig s;
  s.frames = 5;
  s.device.formats = {PixelFormat::mjpeg, PixelFormat::yuyv};
  auto fc = start(s);
  collect(*fc.capture);
  EXPECT_EQ(fc.capture->info().granted.format.pixel_format, PixelFormat::yuyv);
}

TEST(Capture, AFormatTheCameraLacksFailsWithTheConfigKeyNamed) {
  Rig s;
  s.settings.camera.format = PixelFormat::mjpeg;
  StateLog states;
  LogCollector log;
  auto fc = start(s, &log, &states);
  wait_for_state(*fc.capture, CaptureState::failed);
  EXPECT_EQ(fc.capture->state(), CaptureState::failed);
  EXPECT_TRUE(log.contains("[camera] format")) << log.dump();
  Frame f;
  EXPECT_EQ(fc.capture->pop(f, std::chrono::milliseconds(20)), PopResult::timeout);
}

TEST(Capture, AnInterlacedCameraIsRefusedNamingTheDeviceAndTheFix) {
  Rig s;
  s.device.field = V4L2_FIELD_INTERLACED;
  LogCollector log;
  auto fc = start(s, &log);
  wait_for_state(*fc.capture, CaptureState::failed);
  EXPECT_EQ(fc.capture->state(), CaptureState::failed);
  EXPECT_TRUE(log.contains("/dev/video0: the driver delivers interlaced frames")) << log.dump();
  EXPECT_TRUE(log.contains("--list-formats-ext")) << log.dump();
  EXPECT_EQ(fc.device->stats().stream_ons, 0);
}

TEST(Capture, AnyFieldIsTakenAsProgressive) {
  Rig s;
  s.frames = 5;
  s.device.field = V4L2_FIELD_ANY;
  auto fc = start(s);
  EXPECT_EQ(collect(*fc.capture), iota(5));
}

TEST(Capture, ADriverGrantingMoreBuffersThanTheCaptureHandlesIsClamped) {
  Rig s;
  s.frames = 80;
  s.device.min_buffers = 40;  // the driver raises the 6 asked for to 40
  s.device.max_buffers = 64;
  LogCollector log;
  auto fc = start(s, &log);
  EXPECT_EQ(collect(*fc.capture), iota(80));
  EXPECT_EQ(fc.capture->info().buffers, 32U);
  EXPECT_TRUE(log.contains("using 32 of the 40 buffers granted")) << log.dump();
  EXPECT_EQ(fc.capture->counters().stray_buffers, 0);
}

TEST(Capture, PollFailuresBackOffInsteadOfSpinning) {
  auto device = std::make_unique<FakeV4l2Device>(std::make_unique<PatternSource>(20), [] {
    FakeDeviceConfig c;
    c.pacing = Pacing::as_fast_as_possible();
    return c;
  }());
  FakeV4l2Device* fake = device.get();
  fake->fail_polls(0.3, ENOMEM);
  LogCollector log;
  CaptureSettings settings;
  settings.device_path = "/dev/video0";
  settings.tuning = fast_tuning();
  settings.overflow = OverflowPolicy::block;
  settings.log = log.sink();
  Capture capture(std::move(device), std::move(settings));
  EXPECT_EQ(collect(capture), iota(20)) << log.dump();
  // 0.3 s of failures with backoff from 10 ms doubling: a handful of polls (a slow
  // machine makes even fewer); a spin would be thousands.
  const auto failed = fake->stats().polls_failed;
  EXPECT_GE(failed, 1);
  EXPECT_LE(failed, 10);
  EXPECT_TRUE(log.contains("poll failed: Cannot allocate memory")) << log.dump();
}

TEST(Capture, WakeTicketsNeverTakeTheRoomOfFrames) {
  // While no frame comes (a stall) and the consumer does not look, a wake-up is due
  // every 0.5 s: only one may wait in the queue. Then all 32 buffers fill at once.
  Rig s;
  s.frames = 40;
  s.device.faults = parse_fault_plan("stall@0:1.8");
  s.settings.camera.buffer_count = 32;
  s.settings.tuning.stall_reopen_s = 30.0;
  auto fc = start(s);
  std::this_thread::sleep_for(std::chrono::milliseconds(1600));
  EXPECT_LE(fc.capture->queued(), 1U);
  EXPECT_EQ(collect(*fc.capture), iota(40));
  EXPECT_EQ(fc.capture->counters().queue_drops, 0);
}

TEST(Capture, PerFrameFaultsAreRejectedCountedAndShowAsLostFrames) {
  Rig s;
  s.frames = 40;
  s.device.faults = parse_fault_plan("gap@5:3,error@10,tiny@12,empty@13,stray@15");
  LogCollector log;
  auto fc = start(s, &log);
  const auto sequences = collect(*fc.capture);
  std::vector<std::int64_t> expected;
  for (std::int64_t i = 0; i < 40; ++i) {
    if ((i >= 5 && i < 8) || i == 10 || i == 12 || i == 13) continue;
    expected.push_back(i);
  }
  EXPECT_EQ(sequences, expected);
  const auto c = fc.capture->counters();
  EXPECT_EQ(c.sequence_gaps, 3);
  EXPECT_EQ(c.errors, 1);
  EXPECT_EQ(c.corrupt, 2);
  EXPECT_EQ(c.stray_buffers, 1);
  EXPECT_EQ(c.lost, 6);
  EXPECT_EQ(c.delivered, 34);
  EXPECT_TRUE(log.contains("was not queued")) << log.dump();
}

TEST(Capture, CorruptTruncatedAndTinyMjpegAreRejectedNeverDelivered) {
  Rig s;
  s.frames = 30;
  s.device.formats = {PixelFormat::mjpeg};
  s.device.faults = parse_fault_plan("corrupt@5,truncated@7,tiny@9,empty@11,corrupt@20");
  auto fc = start(s);
  std::vector<std::int64_t> sequences;
  drain(*fc.capture, 20.0, [&](const Frame& f) { sequences.push_back(f.sequence()); });
  for (const auto bad : {5, 7, 9, 11, 20}) {
    EXPECT_EQ(std::count(sequences.begin(), sequences.end(), bad), 0) << bad;
  }
  EXPECT_EQ(sequences.size(), 25U);
  const auto c = fc.capture->counters();
  EXPECT_EQ(c.corrupt, 5);
  EXPECT_EQ(c.lost, 5);
}

TEST(Capture, SequenceNumbersAreRebasedAcrossWrapAround) {
  Rig s;
  s.frames = 40;
  s.device.sequence_base = 0xFFFFFFF0U;  // drivers need not start at 0
  auto fc = start(s);
  EXPECT_EQ(collect(*fc.capture), iota(40));
  EXPECT_EQ(fc.capture->counters().lost, 0);
}

TEST(Capture, WithoutMonotonicTimestampsTheDequeueTimeIsUsedAndSaidSo) {
  Rig s;
  s.frames = 10;
  s.device.monotonic_timestamps = false;
  LogCollector log;
  timespec before{};
  clock_gettime(CLOCK_MONOTONIC, &before);  // before the capture starts: no frame can be older
  const double t0 = static_cast<double>(before.tv_sec) + static_cast<double>(before.tv_nsec) * 1e-9;
  auto fc = start(s, &log);
  double previous = 0.0;
  drain(*fc.capture, 10.0, [&](const Frame& f) {
    EXPECT_GE(f.timestamp_s(), t0 - 1e-6);
    EXPECT_GE(f.timestamp_s(), previous);
    EXPECT_EQ(f.raw().timestamp_source, TimestampSource::dequeue_time);
    previous = f.timestamp_s();
  });
  EXPECT_TRUE(log.contains("not MONOTONIC")) << log.dump();
  EXPECT_FALSE(fc.capture->info().driver_timestamps);
  EXPECT_EQ(fc.capture->info().timestamp_source, TimestampSource::dequeue_time);
  EXPECT_EQ(to_json(fc.capture->info())["format"]["timestamp_source"], "dequeue_time");
}

TEST(Capture, TheTimestampSourceIsWhatTheBufferFlagsSay) {
  struct Case {
    FakeTimestamps timestamps;
    TimestampSource expected;
  };
  for (const Case c : {Case{FakeTimestamps::source, TimestampSource::start_of_exposure},  // PatternSource: SOE
                       Case{FakeTimestamps::clock, TimestampSource::end_of_frame}}) {
    Rig s;
    s.frames = 5;
    s.device.timestamps = c.timestamps;
    LogCollector log;
    auto fc = start(s, &log);
    std::int64_t n = 0;
    drain(*fc.capture, 10.0, [&](const Frame& f) {
      ++n;
      EXPECT_EQ(f.raw().timestamp_source, c.expected);
    });
    EXPECT_EQ(n, 5);
    EXPECT_EQ(fc.capture->info().timestamp_source, c.expected);
    EXPECT_TRUE(log.contains(std::string(to_string(c.expected)))) << log.dump();
  }
}

TEST(Capture, RealtimePacingFollowsTheTimestampsAndTheSpeedFactor) {
  // The schedule is checked exactly from the device's own record; the wall clock only
  // from below (a loaded machine delivers late, never early), so slowness cannot fail it.
  for (const double speed : {0.5, 4.0}) {
    Rig s;
    s.frames = 21;
    s.fps = 100.0;  // 0.2 s of recording
    s.device.pacing = {Pacing::Mode::timestamps, speed};
    s.settings.overflow = OverflowPolicy::block;
    s.settings.camera.buffer_count = 24;  // more than frames: the device never finds its queue empty
    const auto t0 = Clock::now();
    auto fc = start(s);
    const auto sequences = collect(*fc.capture);
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_EQ(sequences, iota(21));
    const auto log = fc.device->pacing_log();
    ASSERT_EQ(log.size(), 21U) << speed;
    for (std::size_t n = 0; n < log.size(); ++n) {
      EXPECT_EQ(log[n].source_index, static_cast<std::int64_t>(n));
      EXPECT_NEAR(log[n].due_s, 0.01 * static_cast<double>(n) / speed, 1e-6) << speed << " frame " << n;
      EXPECT_GE(log[n].late_s, 0.0);
    }
    EXPECT_GE(elapsed, 0.2 / speed) << speed;
  }
}

// 60 frames at 200 fps, real time, four buffers, the newest dropped when the queue is full.
Rig fast_replay_rig() {
  Rig s;
  s.frames = 60;
  s.fps = 200.0;
  s.device.pacing = Pacing::realtime();
  s.settings.overflow = OverflowPolicy::drop_newest;
  s.settings.camera.buffer_count = 4;
  return s;
}

TEST(Capture, ASlowConsumerGetsDropsCountedAndHonestTimestamps) {
  Rig s = fast_replay_rig();
  PatternSource* source = nullptr;
  auto fc = start(s, nullptr, nullptr, &source);
  std::int64_t delivered = 0;
  std::int64_t previous = -1;
  drain(*fc.capture, 20.0, [&](const Frame& f) {
    ++delivered;
    EXPECT_GT(f.sequence(), previous);
    previous = f.sequence();
    // Whatever was dropped, each frame keeps its own time.
    EXPECT_EQ(f.raw().timestamp_us, source->timestamp_us(PatternSource::index_of(f.grey())));
    EXPECT_EQ(f.sequence(), PatternSource::index_of(f.grey()));
    EXPECT_EQ(f.frames_lost(), f.sequence() + 1 - delivered);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // 4 frame periods
  });
  const auto c = fc.capture->counters();
  EXPECT_GT(c.queue_drops + c.sequence_gaps, 20);
  EXPECT_GT(c.queue_drops, 0);
  EXPECT_EQ(c.delivered, delivered);
  EXPECT_GE(c.delivered + c.lost, previous + 1);  // frames lost after the last delivered one count too
  EXPECT_LE(c.delivered + c.lost, 60);
}

// At shutdown processing ends before the capture: the frames in between are given back,
// not counted as drops (ASlowConsumerGetsDropsCountedAndHonestTimestamps: the same rig
// with a consumer that stops taking frames does count them).
TEST(Capture, FramesAfterProcessingFinishedAreNotCountedAsDrops) {
  Rig s = fast_replay_rig();
  auto fc = start(s);
  fc.capture->stop_delivering();
  // 60 frames at 200 fps: the replay is over after 0.3 s; nobody takes a frame.
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  fc.capture->stop();
  EXPECT_EQ(fc.capture->counters().queue_drops, 0);
  EXPECT_EQ(fc.capture->counters().delivered, 0);
}

TEST(Capture, ADriverGrantingOnlyTwoBuffersStillDeliversUnderTheDropPolicy) {
  Rig s;
  s.frames = 30;
  s.fps = 200.0;
  s.device.pacing = Pacing::realtime();
  s.device.max_buffers = 2;
  s.settings.overflow = OverflowPolicy::drop_newest;
  s.settings.camera.buffer_count = 3;
  LogCollector log;
  auto fc = start(s, &log);
  const auto sequences = collect(*fc.capture);
  EXPECT_GT(sequences.size(), 10U);
  EXPECT_EQ(fc.capture->info().buffers, 2U);
  EXPECT_TRUE(log.contains("asked for 3 buffers, the driver granted 2")) << log.dump();
}

TEST(Capture, BlockPolicyWithMaxPacingNeverDropsWhateverTheConsumerDoes) {
  Rig s;
  s.frames = 150;
  s.settings.camera.buffer_count = 3;
  auto fc = start(s);
  std::mt19937 rng(7);
  std::vector<Frame> held;
  std::int64_t n = 0;
  Frame frame;
  while (fc.capture->pop(frame, std::chrono::seconds(5)) == PopResult::frame) {
    EXPECT_EQ(frame.sequence(), n++);
    if (rng() % 4 == 0) std::this_thread::sleep_for(std::chrono::microseconds(rng() % 3000));
    if (held.empty() && rng() % 3 == 0) {
      held.push_back(std::move(frame));  // hold one frame a little while
    } else if (!held.empty() && rng() % 2 == 0) {
      held.clear();
    }
  }
  EXPECT_EQ(n, 150);
  EXPECT_EQ(fc.capture->counters().lost, 0);
}

TEST(Capture, ControlsAreLockedReadBackAndLogged) {
  Rig s;
  s.frames = 5;
  s.device.controls = uvc_webcam_controls_with_autogain();
  s.settings.camera.controls.exposure_s = 0.01;
  s.settings.camera.controls.gain = 40;
  s.settings.camera.controls.white_balance_k = 5000;
  s.settings.camera.controls.focus = 52;  // step 5: the camera makes it 50
  s.settings.camera.controls.power_line_hz = 50;
  LogCollector log;
  auto fc = start(s, &log);
  collect(*fc.capture);
  const auto& d = *fc.device;
  EXPECT_EQ(d.control_value(V4L2_CID_EXPOSURE_AUTO), V4L2_EXPOSURE_MANUAL);
  EXPECT_EQ(d.control_value(V4L2_CID_EXPOSURE_AUTO_PRIORITY), 0);
  EXPECT_EQ(d.control_value(V4L2_CID_EXPOSURE_ABSOLUTE), 100);
  EXPECT_EQ(d.control_value(V4L2_CID_AUTOGAIN), 0);
  EXPECT_EQ(d.control_value(V4L2_CID_GAIN), 40);
  EXPECT_EQ(d.control_value(V4L2_CID_AUTO_WHITE_BALANCE), 0);
  EXPECT_EQ(d.control_value(V4L2_CID_WHITE_BALANCE_TEMPERATURE), 5000);
  EXPECT_EQ(d.control_value(V4L2_CID_FOCUS_AUTO), 0);
  EXPECT_EQ(d.control_value(V4L2_CID_FOCUS_ABSOLUTE), 50);
  EXPECT_EQ(d.control_value(V4L2_CID_POWER_LINE_FREQUENCY), V4L2_CID_POWER_LINE_FREQUENCY_50HZ);
  const auto report = fc.capture->info().controls;
  ASSERT_NE(report.find(V4L2_CID_EXPOSURE_AUTO), nullptr);
  EXPECT_EQ(report.find(V4L2_CID_EXPOSURE_AUTO)->before, 3);
  EXPECT_EQ(report.find(V4L2_CID_EXPOSURE_AUTO)->after, 1);
  ASSERT_EQ(report.problems.size(), 1U);  // only the focus value the camera rounded
  EXPECT_NE(report.problems[0].find("focus"), std::string::npos);
  EXPECT_TRUE(log.contains("'Auto Exposure'): was 3, set 1, reads back 1")) << log.dump();
  EXPECT_TRUE(log.contains("not present")) << log.dump();  // the white-balance preset menu
}

TEST(Capture, MissingControlsAreReportedNotFatal) {
  Rig s;
  s.frames = 5;
  s.device.controls.clear();
  for (const auto& c : uvc_webcam_controls()) {
    if (c.id != V4L2_CID_FOCUS_AUTO && c.id != V4L2_CID_FOCUS_ABSOLUTE) s.device.controls.push_back(c);
  }
  s.settings.camera.controls.focus = 10;
  auto fc = start(s);
  EXPECT_EQ(collect(*fc.capture), iota(5));
  const auto report = fc.capture->info().controls;
  ASSERT_NE(report.find(V4L2_CID_FOCUS_AUTO), nullptr);
  EXPECT_FALSE(report.find(V4L2_CID_FOCUS_AUTO)->present);
  ASSERT_EQ(report.problems.size(), 1U);
  EXPECT_NE(report.problems[0].find("no focus control"), std::string::npos);
}

TEST(Capture, UnplugMidStreamIsSurvivedAndStreamingResumesWithinTwoSeconds) {
  Rig s;
  s.frames = 400;
  s.fps = 200.0;
  s.device.pacing = Pacing::realtime();
  s.device.faults = parse_fault_plan("unplug@100:0.4");
  s.settings.overflow = OverflowPolicy::drop_newest;
  s.settings.tuning = CaptureTuning{};  // the daemon's defaults: backoff up to 1 s
  s.settings.camera.controls.exposure_s = 0.005;
  StateLog states;
  LogCollector log;
  auto fc = start(s, &log, &states);
  std::vector<std::int64_t> sequences;
  Clock::time_point lost_at{};
  Clock::time_point resumed_at{};
  std::int64_t last_before = -1;
  drain(*fc.capture, 20.0, [&](const Frame& f) {
    const auto now = Clock::now();
    if (lost_at == Clock::time_point{} && fc.capture->counters().device_losses > 0) lost_at = now;
    if (lost_at != Clock::time_point{} && resumed_at == Clock::time_point{} && f.sequence() > last_before + 10) {
      resumed_at = now;
    }
    if (resumed_at == Clock::time_point{}) last_before = f.sequence();
    sequences.push_back(f.sequence());
  });
  const auto c = fc.capture->counters();
  EXPECT_EQ(c.device_losses, 1);
  EXPECT_EQ(c.reopens, 1);
  ASSERT_NE(resumed_at, Clock::time_point{}) << log.dump();
  // The device is back 0.4 s after it went; frames flow again well within 2 s of that.
  EXPECT_LT(std::chrono::duration<double>(resumed_at - lost_at).count(), 0.4 + 2.0);
  EXPECT_TRUE(std::is_sorted(sequences.begin(), sequences.end()));
  EXPECT_EQ(std::adjacent_find(sequences.begin(), sequences.end()), sequences.end());
  // The frames that were due during the outage are counted as lost (estimated from time).
  const auto dropped = fc.device->stats().frames_dropped;
  EXPECT_GT(c.sequence_gaps, 40);
  EXPECT_NEAR(static_cast<double>(c.sequence_gaps), static_cast<double>(dropped), 8.0);
  const auto st = states.states();
  const auto lost = std::find(st.begin(), st.end(), CaptureState::device_lost);
  ASSERT_NE(lost, st.end());
  const auto reopening = std::find(lost, st.end(), CaptureState::reopening);
  ASSERT_NE(reopening, st.end());
  EXPECT_NE(std::find(reopening, st.end(), CaptureState::streaming), st.end());
  // The replugged camera came back with auto exposure on: the capture locked it again.
  EXPECT_EQ(fc.device->control_value(V4L2_CID_EXPOSURE_AUTO), V4L2_EXPOSURE_MANUAL);
  EXPECT_EQ(fc.device->control_value(V4L2_CID_EXPOSURE_ABSOLUTE), 50);
  EXPECT_EQ(fc.device->stats().stream_ons, 2);
}

TEST(Capture, AFrameHeldAcrossAnUnplugStaysReadable) {
  Rig s;
  s.frames = 200;
  s.device.faults = parse_fault_plan("unplug@20:0.1");
  auto fc = start(s);
  Frame held;
  ASSERT_EQ(fc.capture->pop(held, std::chrono::seconds(5)), PopResult::frame);
  const std::int64_t index = PatternSource::index_of(held.grey());
  std::vector<std::int64_t> rest;
  // pop() would release `held`: use another Frame for the rest of the stream.
  drain(*fc.capture, 20.0, [&](const Frame& f) { rest.push_back(f.sequence()); });
  EXPECT_EQ(fc.capture->counters().reopens, 1);
  EXPECT_EQ(PatternSource::index_of(held.grey()), index);  // the old mapping is still there
  EXPECT_EQ(held.grey().at<std::uint8_t>(30, 40), PatternSource::pixel(index, 40, 30));
  held.release();
  EXPECT_FALSE(rest.empty());
}

TEST(Capture, FramesThatOutliveTheirCaptureStayReadableAndReleaseQuietly) {
  for (const auto format : {PixelFormat::grey, PixelFormat::mjpeg}) {
    Rig s;
    s.frames = 50;
    s.settings.camera.buffer_count = 4;
    if (format == PixelFormat::mjpeg) {
      s.device.formats = {PixelFormat::mjpeg};
      s.device.mjpeg_quality = 100;
    }
    auto fc = start(s);
    Frame first;
    Frame second;
    ASSERT_EQ(fc.capture->pop(first, std::chrono::seconds(5)), PopResult::frame);
    Frame scratch;
    ASSERT_EQ(fc.capture->pop(scratch, std::chrono::seconds(5)), PopResult::frame);
    second = std::move(scratch);
    fc.capture.reset();  // stops the thread and closes the device; the frames keep their buffers
    for (const Frame* f : {&first, &second}) {
      ASSERT_TRUE(f->valid());
      const std::int64_t index = f->sequence();  // max pacing, no faults: the source's frame index
      if (format == PixelFormat::grey) {
        EXPECT_EQ(PatternSource::index_of(f->grey()), index);
      }
      int worst = 0;
      for (int y = 8; y < 48; y += 7) {
        for (int x = 0; x < 64; x += 5) {
          worst = std::max(worst, std::abs(f->grey().at<std::uint8_t>(y, x) - PatternSource::pixel(index, x, y)));
        }
      }
      EXPECT_LE(worst, format == PixelFormat::grey ? 0 : 8) << to_string(format);
      if (format == PixelFormat::grey) {
        EXPECT_EQ(f->raw().bytes[8 * 64 + 20], PatternSource::pixel(index, 20, 8));
      }
    }
    first.release();  // a late release: nothing to hand back to, the other frame still reads
    EXPECT_FALSE(first.valid());
    EXPECT_EQ(second.grey().at<std::uint8_t>(30, 40), PatternSource::pixel(second.sequence(), 40, 30));
  }  // the last frame unmaps the buffers
}

TEST(Capture, AQueueErrorIsTreatedAsALossAndRecovered) {
  Rig s;
  s.frames = 100;
  s.device.faults = parse_fault_plan("eio@30");
  StateLog states;
  auto fc = start(s, nullptr, &states);
  const auto sequences = collect(*fc.capture);
  EXPECT_TRUE(std::is_sorted(sequences.begin(), sequences.end()));
  EXPECT_GE(sequences.size(), 90U);
  const auto c = fc.capture->counters();
  EXPECT_EQ(c.device_losses, 1);
  EXPECT_EQ(c.reopens, 1);
  EXPECT_TRUE(states.saw(CaptureState::device_lost));
  EXPECT_EQ(c.delivered + c.lost, sequences.back() + 1);
}

TEST(Capture, AStallIsReportedAndStreamingResumes) {
  Rig s;
  s.frames = 60;
  s.device.faults = parse_fault_plan("stall@20:0.4");
  StateLog states;
  auto fc = start(s, nullptr, &states);
  EXPECT_EQ(collect(*fc.capture), iota(60));
  const auto c = fc.capture->counters();
  EXPECT_EQ(c.stalls, 1);
  EXPECT_EQ(c.device_losses, 0);
  const auto st = states.states();
  const auto stalled = std::find(st.begin(), st.end(), CaptureState::stalled);
  ASSERT_NE(stalled, st.end());
  EXPECT_NE(std::find(stalled, st.end(), CaptureState::streaming), st.end());
}

TEST(Capture, ALongStallMakesTheCaptureReopenTheDevice) {
  Rig s;
  s.frames = 60;
  s.device.faults = parse_fault_plan("stall@20:0.8");
  s.settings.tuning.stall_reopen_s = 0.5;  // gives up on the stalled session once
  auto fc = start(s);
  const auto sequences = collect(*fc.capture);
  EXPECT_FALSE(sequences.empty());
  const auto c = fc.capture->counters();
  EXPECT_EQ(c.device_losses, 1);
  EXPECT_EQ(c.reopens, 1);
  EXPECT_GE(c.stalls, 1);
}

TEST(Capture, ACameraPluggedInLaterIsPickedUp) {
  auto source = std::make_unique<PatternSource>(30);
  FakeDeviceConfig config;
  config.pacing = Pacing::as_fast_as_possible();
  auto device = std::make_unique<FakeV4l2Device>(std::move(source), config);
  FakeV4l2Device* fake = device.get();
  fake->unplug();
  CaptureSettings settings;
  settings.device_path = "/dev/v4l/by-id/usb-gyrod_Fake_Camera_0001-video-index0";  // the stable name
  settings.tuning = fast_tuning();
  settings.overflow = OverflowPolicy::block;
  Capture capture(std::move(device), std::move(settings));
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_EQ(capture.state(), CaptureState::opening);
  fake->replug();
  EXPECT_EQ(collect(capture), iota(30));
}

TEST(Capture, TheSimulatorRunsLiveThroughTheFakeDevice) {
  CaptureOptions options;
  options.simulation.timing.duration_s = 2.0;
  options.simulation.timing.drop_probability = 0.1;
  auto& scene = options.simulation.scene;  // a small display keeps this quick under sanitizers
  scene.width_px = 320;
  scene.height_px = 240;
  scene.scale.zero_px = 160.0;
  scene.digit_top_px = 30;
  scene.digit_height_px = 20;
  scene.long_tick_top_px = 60;
  scene.short_tick_top_px = 75;
  scene.tick_bottom_px = 100;
  scene.pointer_top_px = 120;
  scene.pointer_bottom_px = 180;
  options.pacing = Pacing::as_fast_as_possible();
  auto capture = open_capture("sim", options);
  sim::MeasurementSimulator truth(options.simulation);
  cv::Mat expected;
  std::int64_t n = 0;
  std::int64_t last = -1;
  drain(*capture, 20.0, [&](const Frame& f) {
    last = f.sequence();
    const auto t = truth.next();
    ASSERT_TRUE(t.has_value());
    EXPECT_EQ(f.sequence(), t->sequence);
    EXPECT_EQ(f.raw().timestamp_us, std::llround(t->t_s * 1e6));
    if (n++ % 8 == 0) {
      truth.render(*t, expected);
      EXPECT_EQ(cv::norm(f.grey(), expected, cv::NORM_INF), 0.0);
    }
  });
  EXPECT_FALSE(truth.next().has_value());
  const auto c = capture->counters();
  EXPECT_EQ(c.delivered, n);
  EXPECT_EQ(c.delivered + c.lost, last + 1);
  EXPECT_GT(c.sequence_gaps, 0);  // the simulator's own lost frames
}

}  // namespace
}  // namespace gyrod::capture
