// gyroctl evaluate: a recording in each format through gyrod's own pipeline,
// no frame lost to start-up, the same frames giving the same result bit for bit; the set
// file and the readings CSV read strictly.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "capture/image_sequence_writer.hpp"
#include "capture/recording_writer.hpp"
#include "core/error.hpp"
#include "sim/measurement_simulator.hpp"
#include "sim/set_up.hpp"
#include "tools/gyroctl/offline_evaluation.hpp"
#include "tools/gyroctl/readings_csv.hpp"
#include "tools/gyroctl/setup_file.hpp"

namespace gyrod::tools::gyroctl {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "gyroctl-evaluate.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file) << text;
}

// A tape-zero swing (period 84 s) on the paper's display at 320x120, 10 fps, 100 s: a
// converged mean in ~1000 frames.
sim::SimulationParams small_tape_zero() {
  sim::SimulationParams p;
  sim::apply_signal_preset(p, "tape-zero");
  p.scene = sim::scaled_scene(320, 120);
  p.timing.fps = 10.0;
  p.timing.duration_s = 100.0;
  p.timing.exposure_s = 0.02;
  p.seed = 7;
  return p;
}

// The same frames as an image-sequence directory and as a native recording (GREY).
struct Recordings {
  fs::path sequence;
  fs::path native;
  std::int64_t frames = 0;
};

Recordings render_both(const fs::path& dir, const sim::SimulationParams& p) {
  Recordings r{dir / "sequence", dir / "native.gyrodrec", 0};
  sim::MeasurementSimulator simulator(p);
  capture::image_sequence::Writer sequence(r.sequence, capture::image_sequence::ImageFormat::pgm);
  nlohmann::json header = {
      {"config",
       {{"scale",
         {{"zero_px", p.scene.scale.zero_px},
          {"px_per_incr", p.scene.scale.px_per_incr},
          {"sign", p.scene.scale.sign}}},
        {"pointer", {{"rows", {p.scene.pointer_top_px, p.scene.pointer_bottom_px}}, {"polarity", "dark"}}}}}};
  capture::recording::Writer native(r.native, header, 0.0);
  cv::Mat image;
  while (auto frame = simulator.next()) {
    simulator.render(*frame, image);
    (void)sequence.write(image, frame->sequence, frame->t_s);
    capture::RawBuffer b;
    b.format = capture::packed_format(capture::PixelFormat::grey, image.cols, image.rows);
    b.bytes = std::span<const std::uint8_t>(image.data, image.total());
    b.sequence = frame->sequence;
    b.device_sequence = static_cast<std::uint32_t>(frame->sequence);
    // As the image sequence will read it back: its frames.csv has microseconds.
    b.timestamp_us = std::llround(std::round(frame->t_s * 1e6));
    native.append(b);
    ++r.frames;
  }
  return r;
}

config::Config config_for(const sim::SimulationParams& p) {
  config::Config c;
  c.scale.zero_px = p.scene.scale.zero_px;
  c.scale.px_per_incr = p.scene.scale.px_per_incr;
  c.pointer.rows = {p.scene.pointer_top_px, p.scene.pointer_bottom_px};
  c.measurement.kind = config::MeasurementKind::tape_zero;
  c.journal.fsync_interval_s = 0.2;
  return c;
}

TEST(Evaluate, EachFormatNoFrameLostAndTheSameFramesGiveTheSameResult) {
  TempDir dir;
  const sim::SimulationParams p = small_tape_zero();
  const Recordings r = render_both(dir.path(), p);
  daemon::MeasurementMetadata metadata;
  metadata.notes = {{"", "tape zero"}};
  const config::Config c = config_for(p);
  const daemon::SummaryRecord from_sequence = evaluate_recording(c, r.sequence, metadata, dir.path() / "store");
  const daemon::SummaryRecord from_native = evaluate_recording(c, r.native, metadata, dir.path() / "store");
  // No frame lost to start-up: the measurement holds every frame of the recording.
  EXPECT_EQ(from_sequence.frames, r.frames);
  EXPECT_EQ(from_native.frames, r.frames);
  EXPECT_EQ(from_native.frames_lost, 0);
  EXPECT_EQ(from_sequence.end, daemon::EndReason::end_of_stream);
  // The same frames: the same fit, bit for bit.
  EXPECT_EQ(from_sequence.fit, from_native.fit);
  EXPECT_EQ(from_sequence.t_s, from_native.t_s);
  ASSERT_TRUE(from_native.fit.mean_incr);
  EXPECT_NEAR(*from_native.fit.mean_incr, p.signal.mean_incr, 5 * *from_native.fit.mean_sigma_incr + 2e-3);
  // Stored with its context and note, into the store's journal.
  EXPECT_EQ(from_native.info.metadata.notes.at(0).text, "tape zero");
  EXPECT_FALSE(from_native.info.metadata.notes.at(0).utc.empty());
  ASSERT_TRUE(from_native.info.context.scale);
  EXPECT_EQ(from_native.info.context.scale->px_per_incr, p.scene.scale.px_per_incr);
  EXPECT_THAT(from_native.info.context.source, HasSubstr("native.gyrodrec"));
  EXPECT_NE(from_native.info.id, from_sequence.info.id);
  EXPECT_TRUE(fs::exists(dir.path() / "store" / "journal" / (std::string(from_native.info.id.view()) + ".ndjson")));

  // A video file (MJPG in AVI, as OpenCV writes it): the same swing, frames from the container.
  const fs::path video = dir.path() / "phone.avi";
  {
    cv::VideoWriter writer(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), p.timing.fps,
                           cv::Size(p.scene.width_px, p.scene.height_px), true);
    ASSERT_TRUE(writer.isOpened());
    sim::MeasurementSimulator simulator(p);
    cv::Mat image;
    cv::Mat colour;
    while (auto frame = simulator.next()) {
      simulator.render(*frame, image);
      cv::cvtColor(image, colour, cv::COLOR_GRAY2BGR);
      writer.write(colour);
    }
  }
  const daemon::SummaryRecord from_video = evaluate_recording(c, video, metadata, dir.path() / "store");
  EXPECT_EQ(from_video.frames, r.frames);
  ASSERT_TRUE(from_video.fit.mean_incr);
  EXPECT_NEAR(*from_video.fit.mean_incr, *from_native.fit.mean_incr, 0.01);
}

TEST(Evaluate, ANonRecordingIsBadInput) {
  TempDir dir;
  write(dir.path() / "notes.txt", "not a recording");
  const config::Config c;
  EXPECT_THROW((void)evaluate_recording(c, dir.path() / "notes.txt", {}, dir.path() / "store"), InputError);
}

TEST(SetupFile, EntriesTakeTheirSettingsFromEntrySetRecordingThenConfig) {
  TempDir dir;
  const sim::SimulationParams p = small_tape_zero();
  (void)render_both(dir.path(), p);
  write(dir.path() / "readings.csv", "t_s,hz_gon\n# from the field book\n5.0,307.5\n40.0,307.9\n");
  write(dir.path() / "setup.toml", R"(latitude_deg = 47.1
[scale]
px_per_incr = 7.5
[[measurement]]
source = "native.gyrodrec"
kind = "tape-zero"
[[measurement]]
source = "sequence"
kind = "tracking"
readings = "readings.csv"
note = "tracking"
role = "tracking"
[measurement.scale]
zero_px = 150.5
[[measurement]]
source = "sequence"
kind = "gyro"
alpha_s = 307.2
alpha_s_sigma = 0.0005
z = 42.3456
)");
  config::Config base;
  base.scale.zero_px = 111.0;
  base.pointer.rows = {1, 2};
  const auto setup = read_setup_file(dir.path() / "setup.toml", base);
  ASSERT_EQ(setup.entries.size(), 3u);
  const SetupEntry& native = setup.entries[0];
  EXPECT_EQ(native.config.site.latitude_deg, 47.1);
  EXPECT_EQ(native.config.scale.px_per_incr, 7.5);                   // the set file's
  EXPECT_EQ(native.config.scale.zero_px, p.scene.scale.zero_px);     // the recording's own
  EXPECT_EQ(native.config.pointer.rows[0], p.scene.pointer_top_px);  // the recording's own
  const SetupEntry& tracking = setup.entries[1];
  EXPECT_EQ(tracking.config.scale.zero_px, 150.5);  // the entry's
  EXPECT_EQ(tracking.config.pointer.rows[0], 1);    // the config's: an image sequence has no header
  EXPECT_EQ(tracking.config.measurement.kind, config::MeasurementKind::tracking);
  EXPECT_EQ(tracking.metadata.readings.size(), 2u);
  EXPECT_EQ(tracking.metadata.notes.at(0).text, "tracking");
  EXPECT_EQ(tracking.role, "tracking");
  const SetupEntry& gyro = setup.entries[2];
  EXPECT_EQ(gyro.metadata.alpha_s_gon, (daemon::Reading{307.2, 0.0005}));
  EXPECT_EQ(gyro.metadata.z_gon->value, 42.3456);
  EXPECT_EQ(gyro.source, dir.path() / "sequence");
}

TEST(SetupFile, MistakesNameTheFileTheEntryAndTheKey) {
  TempDir dir;
  fs::create_directories(dir.path() / "rec");
  const auto error_of = [&](const std::string& text) {
    write(dir.path() / "s.toml", text);
    try {
      (void)read_setup_file(dir.path() / "s.toml", config::Config{});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(error_of("[[measurement]]\nsource = \"rec\"\nkind = \"gyro\"\nalpha = 307.2\n"),
              HasSubstr("measurement[1]: unknown key 'alpha' (did you mean 'alpha_s'?)"));
  EXPECT_THAT(error_of("latitude = 50\n[[measurement]]\nsource = \"rec\"\nkind = \"gyro\"\n"),
              HasSubstr("unknown key 'latitude' (did you mean 'latitude_deg'?)"));
  EXPECT_THAT(error_of("[[measurement]]\nkind = \"gyro\"\n"), HasSubstr("needs source"));
  EXPECT_THAT(error_of("[[measurement]]\nsource = \"rec\"\nkind = \"spinning\"\n"),
              HasSubstr("kind 'spinning' is not tape-zero, gyro or tracking"));
  EXPECT_THAT(error_of("[[measurement]]\nsource = \"nope\"\nkind = \"gyro\"\n"), HasSubstr("no such file"));
  EXPECT_THAT(error_of("[[measurement]]\nsource = \"rec\"\nkind = \"gyro\"\nreadings = \"r.csv\"\n"),
              HasSubstr("belong to a tracking measurement"));
  EXPECT_THAT(error_of("[[measurement]]\nsource = \"rec\"\nkind = \"gyro\"\nrole = \"gyro3\"\n"),
              HasSubstr("role 'gyro3'"));
  EXPECT_THAT(error_of("[[measurement]]\nsource = \"rec\"\nkind = \"gyro\"\nalpha_s = 400\n"),
              HasSubstr("below 400 gon"));
  EXPECT_THAT(error_of("[[measurement]]\nsource = \"rec\"\nkind = \"gyro\"\nw1k = 0.0133\n"),
              HasSubstr("w1k needs its sigma"));
  EXPECT_THAT(error_of("[[measurement]]\nsource = \"rec\"\nkind = \"gyro\"\n[measurement.scale]\npx_per_incr = -1\n"),
              HasSubstr("measurement[1].scale.px_per_incr"));
  EXPECT_THAT(error_of("latitude_deg = 50\n"), HasSubstr("no measurements"));
  EXPECT_THAT(error_of("[[measurement]\n"), HasSubstr("TOML syntax error"));
}

TEST(ReadingsCsv, HeaderNumbersAndOrder) {
  const auto readings = parse_readings_csv("t_s,hz_gon\n\n0,399.9\n30.5, 0.1 \n", "r.csv");
  ASSERT_EQ(readings.size(), 2u);
  EXPECT_EQ(readings[1], (core::fit::CircleReading{30.5, 0.1}));
  const auto error_of = [](std::string_view text) {
    try {
      (void)parse_readings_csv(text, "r.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(error_of("t,hz\n1,2\n"), HasSubstr("r.csv:1: the first line must be the header t_s,hz_gon"));
  EXPECT_THAT(error_of("t_s,hz_gon\n1;2\n"), HasSubstr("r.csv:2: expected two numbers"));
  EXPECT_THAT(error_of("t_s,hz_gon\n1,400\n"), HasSubstr("not a circle reading"));
  EXPECT_THAT(error_of("t_s,hz_gon\n2,1\n1,1\n"), HasSubstr("r.csv:3: t_s must increase"));
  EXPECT_THAT(error_of(""), HasSubstr("empty"));
}

}  // namespace
}  // namespace gyrod::tools::gyroctl
