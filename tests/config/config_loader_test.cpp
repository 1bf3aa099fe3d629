#include "config/config_loader.hpp"

#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.hpp"

namespace gyrod::config {
namespace {

using ::testing::HasSubstr;

// The InputError message for `text`, or "" if it was accepted.
std::string error_of(const std::string& text) {
  try {
    (void)parse_config(text, "test.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigLoader, EmptyFileGivesTheDefaults) {
  EXPECT_EQ(parse_config("", "empty.toml"), Config{});
}

TEST(ConfigLoader, ReadsEverySection) {
  const Config c = parse_config(R"(
[source]
uri = "replay:/data/run1"
speed = "max"
[sim]
preset = "tape-zero"
scene = "hard"
seed = 7
speed = 2.5
[scale]
zero_px = 301.5
px_per_incr = 16
sign = -1
[pointer]
rows = [200, 300]
polarity = "bright"
[fit]
target_sigma_incr = 0.0005
[fit.gyro]
omega_rad_s = 0.0138
omega_sigma_rad_s = 1e-6
[socket]
path = "/tmp/g.sock"
mode = 0o640
group = "surveyors"
overflow = "disconnect"
[leds]
chip = "gpiochip1"
active_low = true
heartbeat = 4
fault = 5
[journal]
directory = "/srv/gyrod"
fsync_interval_s = 0.25
[camera]
format = "GREY"
exposure_ms = 8
white_balance_k = 4600
focus = 12
[measurement]
autostart = false
kind = "tracking"
[site]
latitude_deg = -33.9
)",
                                "full.toml");
  EXPECT_EQ(c.source.kind, SourceConfig::Kind::replay);
  EXPECT_EQ(c.source.path, "/data/run1");
  EXPECT_EQ(c.source.speed.mode, Pacing::Mode::max);
  EXPECT_EQ(c.sim.preset, "tape-zero");
  EXPECT_EQ(c.sim.scene, "hard");
  EXPECT_EQ(c.sim.seed, 7u);
  EXPECT_EQ(c.sim.speed, (Pacing{Pacing::Mode::factor, 2.5}));
  EXPECT_EQ(c.scale.zero_px, 301.5);
  EXPECT_EQ(c.scale.px_per_incr, 16.0);  // an integer is a number too
  EXPECT_EQ(c.scale.sign, -1);
  EXPECT_EQ(c.pointer.rows, (std::array<int, 2>{200, 300}));
  EXPECT_EQ(c.pointer.polarity, PointerConfig::Polarity::bright);
  EXPECT_EQ(c.fit.target_sigma_incr, 0.0005);
  ASSERT_TRUE(c.fit.gyro.omega_rad_s.has_value());
  EXPECT_EQ(c.fit.gyro.omega_rad_s->value, 0.0138);
  EXPECT_EQ(c.fit.gyro.omega_rad_s->sigma, 1e-6);
  EXPECT_FALSE(c.fit.gyro.damping_per_s.has_value());
  EXPECT_TRUE(c.fit.tape_zero.drift);  // untouched kind keeps its defaults
  EXPECT_EQ(c.socket.path, "/tmp/g.sock");
  EXPECT_EQ(c.socket.mode, 0640u);
  EXPECT_EQ(c.socket.group, "surveyors");
  EXPECT_EQ(c.socket.overflow, SocketConfig::Overflow::disconnect);
  EXPECT_EQ(c.leds.chip, "gpiochip1");
  EXPECT_TRUE(c.leds.active_low);
  EXPECT_EQ(c.leds.heartbeat, 4u);
  EXPECT_EQ(c.leds.fault, 5u);
  EXPECT_FALSE(c.leds.pointer.has_value());
  EXPECT_EQ(c.journal.directory, "/srv/gyrod");
  EXPECT_EQ(c.journal.fsync_interval_s, 0.25);
  EXPECT_EQ(c.camera.format, "GREY");
  EXPECT_EQ(c.camera.exposure_ms, 8.0);
  EXPECT_EQ(c.camera.white_balance_k, 4600);
  EXPECT_EQ(c.camera.focus, 12);
  EXPECT_EQ(c.measurement.autostart, false);
  EXPECT_EQ(c.measurement.kind, MeasurementKind::tracking);
  EXPECT_EQ(c.site.latitude_deg, -33.9);
}

TEST(ConfigLoader, OutOfRangeNamesFileLineColumnKeyAndFix) {
  const std::string e = error_of("[scale]\nzero_px = 3\npx_per_incr = -3\n");
  EXPECT_THAT(e, HasSubstr("test.toml:3:15: scale.px_per_incr = -3: out of range; expected a number > 0"));
  EXPECT_THAT(e, HasSubstr("pixels per scale increment"));
}

// Hardening: --check-config accepted values gyrod then refused at start without file or
// line; tracking_half_width_px 201..10000 was refused naming a key that does not exist.
// The loader now applies the readout's own checks to the readout's own mapping.
TEST(ConfigLoader, WhatTheReadoutRefusesIsRefusedHereWithItsPosition) {
  EXPECT_THAT(error_of("[scale]\npx_per_incr = 1000.5\n"),
              HasSubstr("test.toml:2:15: scale.px_per_incr: must be in [2, 1000]"));
  EXPECT_THAT(error_of("[scale]\npx_per_incr = 4\n"),
              HasSubstr("test.toml:2:15: scale.px_per_incr: too small for the readout's tick mask"));
  EXPECT_THAT(error_of("[scale]\nzero_px = -1e5\n"),
              HasSubstr("test.toml:2:11: scale.zero_px: must be a finite image column"));
  EXPECT_THAT(error_of("[pointer]\nrows = [10, 4200]\n"),
              HasSubstr("test.toml:2:8: pointer.rows: spans more than 4096 rows"));
  EXPECT_THAT(error_of("[pointer]\nmin_contrast_dn = 255\n"),
              HasSubstr("test.toml:2:19: pointer.min_contrast_dn: must be in (0, 255)"));
  const std::string wide = error_of("[pointer]\ntracking_half_width_px = 201\n");
  EXPECT_THAT(wide, HasSubstr("test.toml:2:26: pointer.tracking_half_width_px: must be in [2, 200] px"));
  EXPECT_THAT(wide, ::testing::Not(HasSubstr("track_half_width_px must")));
  // For a camera the rows must fit its configured height.
  EXPECT_THAT(
      error_of("[source]\nuri = \"v4l2:/dev/video0\"\n[camera]\nheight_px = 240\n[pointer]\nrows = [200, 300]\n"),
      HasSubstr("test.toml:6:8: pointer.rows: must lie inside the image (y1 <= image height)"));
  EXPECT_EQ(error_of("[source]\nuri = \"v4l2:/dev/video0\"\n[camera]\nheight_px = 480\n[pointer]\nrows = [200, 300]\n"),
            "");
  // One message per problem: the loader's own range check is not repeated.
  const std::string negative = error_of("[scale]\npx_per_incr = -3\n");
  EXPECT_EQ(negative.find("px_per_incr", negative.find("px_per_incr") + 12), std::string::npos) << negative;
}

TEST(ConfigLoader, NewSocketLimitsAndRanges) {
  const Config c = parse_config("[socket]\nidle_timeout_s = 0\nmax_requests_per_s = 5\nmax_line_bytes = 65536\n", "t");
  EXPECT_EQ(c.socket.idle_timeout_s, 0.0);
  EXPECT_EQ(c.socket.max_requests_per_s, 5.0);
  EXPECT_THAT(error_of("[socket]\nmax_line_bytes = 1048576\n"), HasSubstr("socket.max_line_bytes"));
  EXPECT_THAT(error_of("[socket]\nmax_requests_per_s = 0\n"), HasSubstr("socket.max_requests_per_s"));
  EXPECT_THAT(error_of("[sim]\nfps = 0.05\n"), HasSubstr("sim.fps"));
  EXPECT_EQ(error_of("[sim]\nfps = 1000\n"), "");
}

TEST(ConfigLoader, WrongTypeNamesTheExpectedType) {
  EXPECT_THAT(error_of("[pointer]\npolarity = 1\n"), HasSubstr("test.toml:2:12: pointer.polarity = 1: is an integer; "
                                                               "expected one of \"dark\", \"bright\""));
  EXPECT_THAT(error_of("[fit]\nrobust = \"yes\"\n"),
              HasSubstr("fit.robust = \"yes\": is a string; expected true or false"));
  EXPECT_THAT(error_of("[camera]\nwidth_px = 640.5\n"),
              HasSubstr("camera.width_px = 640.5: is a floating-point number"));
  EXPECT_THAT(error_of("scale = 3\n"), HasSubstr("test.toml:1:9: scale = 3: is an integer; expected a table"));
  EXPECT_THAT(error_of("[pointer]\nrows = [1.5, 3]\n"), HasSubstr("pointer.rows: [ 1.5, 3 ] is not a row range"));
  EXPECT_THAT(error_of("[pointer]\nrows = [300, 200]\n"), HasSubstr("expected 0 <= y0 < y1"));
}

TEST(ConfigLoader, UnknownKeysAreRejectedWithTheClosestKnownKey) {
  EXPECT_THAT(error_of("[scale]\npx_per_inc = 15\n"),
              HasSubstr("test.toml:2:1: scale.px_per_inc: unknown key; did you mean 'px_per_incr'?"));
  const std::string far = error_of("[leds]\ncolour = \"red\"\n");
  EXPECT_THAT(far, HasSubstr("leds.colour: unknown key; remove it. Keys of [leds]: chip, active_low"));
  EXPECT_THAT(error_of("[sockets]\npath = \"/x\"\n"), HasSubstr("sockets: unknown key; did you mean 'socket'?"));
  EXPECT_THAT(error_of("[fit.gyr]\ndrift = true\n"), HasSubstr("fit.gyr: unknown key; did you mean 'gyro'?"));
}

TEST(ConfigLoader, ReportsEveryProblemAtOnce) {
  const std::string e = error_of("[scale]\nsign = 0\n[journal]\nfsync_interval_s = 5\n[bogus]\n");
  EXPECT_THAT(e, HasSubstr("scale.sign"));
  EXPECT_THAT(e, HasSubstr("journal.fsync_interval_s = 5: out of range; expected a number > 0 and <= 1"));
  EXPECT_THAT(e, HasSubstr("bogus: unknown key"));
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 2) << e;
}

TEST(ConfigLoader, SyntaxErrorsCarryThePosition) {
  const std::string e = error_of("[scale]\nzero_px = = 3\n");
  EXPECT_THAT(e, HasSubstr("test.toml:2:"));
  EXPECT_THAT(e, HasSubstr("TOML syntax error"));
}

TEST(ConfigLoader, SourceAndSpeed) {
  EXPECT_THAT(error_of("[source]\nuri = \"webcam\"\n"),
              HasSubstr("source.uri = \"webcam\": source 'webcam' is not a source"));
  EXPECT_THAT(error_of("[source]\nspeed = \"fast\"\n"), HasSubstr("source.speed: speed 'fast' is not a pacing"));
  EXPECT_THAT(error_of("[source]\nspeed = 0\n"), HasSubstr("source.speed: speed factor"));
  EXPECT_THAT(error_of("[source]\nspeed = true\n"), HasSubstr("source.speed: true is not a speed"));
  EXPECT_EQ(parse_config("[source]\nuri = \"/dev/video3\"\n", "t").source.path, "/dev/video3");
  EXPECT_EQ(parse_config("[source]\nspeed = 4\n", "t").source.speed, (Pacing{Pacing::Mode::factor, 4.0}));
}

TEST(ConfigLoader, PriorsNeedValueAndSigma) {
  EXPECT_THAT(error_of("[fit.gyro]\nomega_rad_s = 0.0138\n"),
              HasSubstr("fit.gyro.omega_rad_s: a prior needs its sigma too; add fit.gyro.omega_sigma_rad_s"));
  EXPECT_THAT(error_of("[fit.tape_zero]\ndamping_sigma_per_s = 1e-5\n"), HasSubstr("add fit.tape_zero.damping_per_s"));
  EXPECT_THAT(error_of("[fit.gyro]\nomega_rad_s = 0.0138\nomega_sigma_rad_s = 0\n"),
              HasSubstr("fit.gyro.omega_sigma_rad_s = 0: out of range"));
}

TEST(ConfigLoader, LedLinesNeedAChipAndDistinctOffsets) {
  EXPECT_THAT(error_of("[leds]\nheartbeat = 3\n"), HasSubstr("leds.heartbeat: an LED line needs a chip"));
  EXPECT_THAT(error_of("[leds]\nchip = \"gpiochip0\"\nheartbeat = 3\nfault = 3\n"),
              HasSubstr("leds.fault: line 3 is already leds.heartbeat"));
  EXPECT_THAT(error_of("[leds]\nchip = \"gpiochip0\"\npointer = 5000\n"),
              HasSubstr("leds.pointer = 5000: out of range"));
}

TEST(ConfigLoader, SocketIsNeverWorldWritable) {
  EXPECT_THAT(error_of("[socket]\nmode = 0o666\n"), HasSubstr("socket.mode: lets every local user control gyrod"));
  EXPECT_THAT(error_of("[socket]\npath = \"gyrod.sock\"\n"), HasSubstr("not an absolute path"));
  EXPECT_THAT(error_of("[socket]\npath = \"/" + std::string(120, 'x') + "\"\n"),
              HasSubstr("too long for a Unix socket"));
  EXPECT_THAT(error_of("[socket]\ngroup = \"bad group\"\n"), HasSubstr("not a group name"));
}

TEST(ConfigLoader, CameraControls) {
  EXPECT_THAT(error_of("[camera]\npower_line_hz = 55\n"), HasSubstr("55 is not a mains frequency"));
  EXPECT_THAT(error_of("[camera]\nwhite_balance_k = 20\n"), HasSubstr("camera.white_balance_k"));
  EXPECT_THAT(error_of("[camera]\nfocus = -3\n"), HasSubstr("camera.focus"));
  EXPECT_THAT(error_of("[camera]\nlock = [\"auto_exposure\"]\n"), HasSubstr("unknown key"));
  EXPECT_THAT(error_of("[camera]\nformat = \"H264\"\n"), HasSubstr("expected one of \"GREY\", \"YUYV\", \"MJPG\""));
  EXPECT_THAT(error_of("[pointer]\ntick_masking = \"sometimes\"\n"), HasSubstr("pointer.tick_masking"));
  EXPECT_EQ(parse_config("[pointer]\ntick_masking = \"off\"\n", "t").pointer.tick_masking, "off");
  EXPECT_TRUE(parse_config("[scale]\ncompensate_camera_shift = true\n", "t").scale.compensate_camera_shift);
}

TEST(ConfigLoader, AutostartDependsOnTheSourceUnlessSet) {
  MeasurementConfig m;
  EXPECT_TRUE(m.autostart_for(SourceConfig::Kind::sim));
  EXPECT_TRUE(m.autostart_for(SourceConfig::Kind::replay));
  EXPECT_FALSE(m.autostart_for(SourceConfig::Kind::v4l2));
  m.autostart = true;
  EXPECT_TRUE(m.autostart_for(SourceConfig::Kind::v4l2));
}

TEST(ConfigLoader, UnreadableFileNamesThePath) {
  try {
    (void)load_config_file("/nonexistent/gyrod.toml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/gyrod.toml"));
  }
}

TEST(ConfigLoader, LoadsFromAFile) {
  const auto path =
      std::filesystem::temp_directory_path() / ("gyrod-config-test-" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream out(path);
    out << "[scale]\nzero_px = 12\nsign = 2\n";
  }
  try {
    (void)load_config_file(path);
    ADD_FAILURE() << "accepted sign = 2";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string() + ":3:8: scale.sign = 2: out of range"));
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace gyrod::config

namespace gyrod::config {
namespace {

// [total_station] is off unless enabled; its mistakes are named with file and line.
TEST(ConfigLoader, TotalStationIsOffByDefaultAndReadsItsKeys) {
  const Config defaults = parse_config("", "test.toml");
  EXPECT_FALSE(defaults.total_station.enabled);
  EXPECT_EQ(defaults.total_station.protocol, "geocom");
  EXPECT_FALSE(defaults.total_station.reading_sigma_gon);  // the instrument's spec
  const Config c = parse_config(R"([total_station]
enabled = true
device = "/dev/rfcomm0"
baud = 115200
protocol = "geocom"
reading_sigma_gon = 0.0003
setting_readings = 8
tracking_rate_hz = 2.5
reply_timeout_s = 0.5
)",
                                "test.toml");
  EXPECT_TRUE(c.total_station.enabled);
  EXPECT_EQ(c.total_station.device, "/dev/rfcomm0");
  EXPECT_EQ(c.total_station.baud, 115200);
  EXPECT_EQ(c.total_station.reading_sigma_gon, 0.0003);
  EXPECT_EQ(c.total_station.setting_readings, 8);
  EXPECT_DOUBLE_EQ(c.total_station.tracking_rate_hz, 2.5);
  EXPECT_DOUBLE_EQ(c.total_station.reply_timeout_s, 0.5);
  EXPECT_EQ(parse_config("[total_station]\ndevice = \"sim\"\n", "test.toml").total_station.device, "sim");
}

TEST(ConfigLoader, TotalStationMistakesNameFileLineAndFix) {
  EXPECT_THAT(error_of("[total_station]\nbaud = 19000\n"),
              HasSubstr("test.toml:2:8: total_station.baud: 19000 is not a serial baud rate; write 1200"));
  EXPECT_THAT(error_of("[total_station]\n\ndevice = \"ttyUSB0\"\n"),
              HasSubstr("test.toml:3:10: total_station.device = \"ttyUSB0\": not a device path"));
  EXPECT_THAT(error_of("[total_station]\nprotocol = \"gsi\"\n"), HasSubstr("test.toml:2:12: total_station.protocol"));
  EXPECT_THAT(error_of("[total_station]\ntracking_rate_hz = 0.5\n"),
              HasSubstr("test.toml:2:20: total_station.tracking_rate_hz = 0.5: out of range"));
  EXPECT_THAT(error_of("[total_station]\nsetting_readings = 1\n"), HasSubstr("total_station.setting_readings = 1"));
  EXPECT_THAT(error_of("[total_station]\nreading_sigma_gon = 0\n"), HasSubstr("total_station.reading_sigma_gon = 0"));
  EXPECT_THAT(error_of("[total_station]\nenable = true\n"), HasSubstr("enabled"));  // did you mean
}

}  // namespace
}  // namespace gyrod::config
