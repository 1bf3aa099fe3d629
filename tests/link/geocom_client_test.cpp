// The GeoCOM client against the simulated total station on a real pty: angles, who the
// instrument is, latency, return codes as named errors, timeouts, garbage, late replies,
// an unplug and the reconnect, a port that is absent or does not speak GeoCOM. The
// station answers within a few milliseconds here (the realistic 50-150 ms only where the
// latency itself is tested) so that the whole test takes seconds.

#include "link/geocom_client.hpp"

#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "core/north/angle_gon.hpp"
#include "link/alidade.hpp"
#include "link/geocom_return_codes.hpp"
#include "link/geocom_rpc.hpp"
#include "link/kernel_serial_io.hpp"
#include "link/simulated_station.hpp"
#include "link/total_station.hpp"
#include "link/tracking_controller.hpp"
#include "sim/physical_gyro.hpp"
#include "tests/link/pty_peer.hpp"

namespace gyrod::link {
namespace {

using namespace std::chrono_literals;
using testing::PtyPeer;
using testing::TempDir;

constexpr double kTrueHzGon = 123.4567;

StationSimSettings quick_station(const std::string& directory, std::uint64_t seed = 7) {
  StationSimSettings s;
  s.directory = directory;
  s.latency_min_s = 0.002;
  s.latency_max_s = 0.010;
  s.late_delay_s = 0.25;
  s.noise_gon = 0.0002;
  s.seed = seed;
  return s;
}

LinkSettings quick_link(const std::string& device) {
  LinkSettings l;
  l.device = device;
  l.reply_timeout = 150ms;
  l.retries = 2;
  l.busy_wait = 10ms;
  l.reconnect_first = 50ms;
  l.reconnect_max = 200ms;
  return l;
}

/// Connects within `limit` (the client's backoff decides when it tries).
bool connect_within(GeocomClient& client, std::chrono::milliseconds limit) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (client.connect_if_due() == LinkState::connected) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

struct Bench {
  explicit Bench(StationSimSettings (*make)(const std::string&, std::uint64_t) = quick_station, std::uint64_t seed = 7)
      : alidade(kTrueHzGon),
        station(make(dir.path(), seed), alidade),
        client(kernel, quick_link(station.path())),
        tps(client) {}
  /// Connected, then the station injects `faults` from the next request on.
  void connect_then(const StationFaults& faults) {
    ASSERT_EQ(client.connect_if_due(), LinkState::connected) << client.last_problem();
    station.set_faults(faults);
  }
  TempDir dir;
  FixedAlidade alidade;
  SimulatedStation station;
  KernelSerialIo kernel;
  GeocomClient client;
  TotalStation tps;
};

TEST(GeocomClient, ReadsTheAlidadesAngles) {
  Bench b;
  ASSERT_EQ(b.client.connect_if_due(), LinkState::connected) << b.client.last_problem();
  double sum_gon = 0.0;
  constexpr int kReadings = 20;
  for (int i = 0; i < kReadings; ++i) {
    const AngleResult r = b.tps.read_angles();
    ASSERT_TRUE(r.reading) << r.call.fault;
    EXPECT_NEAR(r.reading->hz_gon, kTrueHzGon, 6 * 0.0002);
    EXPECT_NEAR(r.reading->v_gon, 100.0, 1e-9);
    EXPECT_LE(r.call.sent_at, r.reading->taken_at);
    EXPECT_LE(r.reading->taken_at, r.call.replied_at);
    sum_gon += r.reading->hz_gon;
  }
  // The mean of 20 readings is within 5 sigma / sqrt(20) of the truth: the noise is white.
  EXPECT_NEAR(sum_gon / kReadings, kTrueHzGon, 5 * 0.0002 / std::sqrt(kReadings));
  b.alidade.set(399.99999);  // across the circle's end: still in [0, 400)
  const AngleResult r = b.tps.read_angles();
  ASSERT_TRUE(r.reading) << r.call.fault;
  EXPECT_GE(r.reading->hz_gon, 0.0);
  EXPECT_LT(r.reading->hz_gon, 400.0);
  EXPECT_EQ(b.station.stats().angle_readings, static_cast<std::uint64_t>(kReadings + 1));
  EXPECT_EQ(b.client.counters().timeouts, 0U);
  EXPECT_EQ(b.client.counters().garbage, 0U);
}

TEST(GeocomClient, IdentifiesTheInstrumentAndItsSpec) {
  Bench b;
  const InstrumentInfo info = b.tps.identify();
  EXPECT_EQ(info.name, "TS30");
  EXPECT_EQ(info.serial, 364100);
  EXPECT_EQ(info.precision_class, 300);
  ASSERT_TRUE(info.accuracy_arcsec);
  EXPECT_DOUBLE_EQ(*info.accuracy_arcsec, 0.5);
  EXPECT_EQ(info.motorised, false);
}

StationSimSettings realistic_station(const std::string& directory, std::uint64_t seed) {
  StationSimSettings s;  // the defaults: 50-150 ms
  s.directory = directory;
  s.seed = seed;
  return s;
}

TEST(GeocomClient, LatencyIsTheInstrumentsAndTheStampIsMidway) {
  Bench b(realistic_station, 11);
  ASSERT_TRUE(connect_within(b.client, 2000ms)) << b.client.last_problem();
  double shortest_s = 1e9;
  double longest_s = 0.0;
  for (int i = 0; i < 8; ++i) {
    const AngleResult r = b.tps.read_angles(CallOptions{1000ms, 0});
    ASSERT_TRUE(r.reading) << r.call.fault;
    shortest_s = std::min(shortest_s, r.reading->latency_s);
    longest_s = std::max(longest_s, r.reading->latency_s);
    const auto before = r.reading->taken_at - r.call.sent_at;
    const auto after = r.call.replied_at - r.reading->taken_at;
    EXPECT_LE(std::chrono::abs(before - after), 1ms);
  }
  EXPECT_GE(shortest_s, 0.05);
  EXPECT_LT(longest_s, 0.15 + 0.05);  // the pty and the scheduler add a little
}

TEST(GeocomClient, AnErrorReturnCodeIsNamedAndNotRetried) {
  Bench b;
  StationFaults f;
  f.error = 1.0;
  b.connect_then(f);
  const AngleResult r = b.tps.read_angles();
  EXPECT_FALSE(r.reading);
  EXPECT_EQ(r.call.status, CallStatus::instrument_error);
  EXPECT_EQ(r.call.rc, geocom::kGrcTmcAngleError);
  EXPECT_EQ(r.call.attempts, 1);
  EXPECT_NE(r.call.fault.find("GRC_TMC_ANGLE_ERROR (1290)"), std::string::npos) << r.call.fault;
  EXPECT_NE(r.call.fault.find("TMC_GetAngle5"), std::string::npos) << r.call.fault;
  EXPECT_EQ(b.client.counters().instrument_errors, 1U);
  EXPECT_EQ(b.client.state(), LinkState::connected);  // an answer is a working link
}

TEST(GeocomClient, ABusyInstrumentIsRetriedThenNamed) {
  Bench b;
  StationFaults f;
  f.busy = 1.0;
  b.connect_then(f);
  const AngleResult r = b.tps.read_angles();
  EXPECT_EQ(r.call.status, CallStatus::instrument_error);
  EXPECT_EQ(r.call.attempts, 3);  // retries = 2
  EXPECT_NE(r.call.fault.find("GRC_TMC_BUSY (1293)"), std::string::npos) << r.call.fault;
  EXPECT_NE(r.call.fault.find("3 attempts"), std::string::npos) << r.call.fault;
  EXPECT_EQ(b.client.counters().busy, 3U);
  EXPECT_EQ(b.station.stats().busy, 3U);
  // Busy for a while, then free: a retry gets the angles.
  f.busy = 0.5;
  b.station.set_faults(f);
  int read = 0;
  for (int i = 0; i < 10; ++i) read += b.tps.read_angles().reading ? 1 : 0;
  EXPECT_GE(read, 6);  // 1 - 0.5^3 of the calls succeed on average
}

TEST(GeocomClient, AWarningStillGivesTheAnglesAndSaysWhy) {
  Bench b;
  StationFaults f;
  f.warning = 1.0;
  b.connect_then(f);
  const AngleResult r = b.tps.read_angles();
  ASSERT_TRUE(r.reading) << r.call.fault;
  EXPECT_EQ(r.reading->rc, geocom::kGrcTmcAccuracyGuarantee);
  EXPECT_NE(r.call.fault.find("GRC_TMC_ACCURACY_GUARANTEE"), std::string::npos) << r.call.fault;
  EXPECT_EQ(b.client.counters().warnings, 1U);
}

TEST(GeocomClient, AnUnknownProcedureIsNamed) {
  Bench b;
  const CallResult r = b.client.call(9999, {}, CallOptions{0ms, 0});
  EXPECT_EQ(r.status, CallStatus::instrument_error);
  EXPECT_EQ(r.com_rc, 3081U);
  EXPECT_NE(r.fault.find("GRC_COM_PROC_UNAVAIL"), std::string::npos) << r.fault;
}

TEST(GeocomClient, ATimeoutEndsTheCallWithinItsBound) {
  Bench b;
  StationFaults f;
  f.timeout = 1.0;
  b.connect_then(f);
  const auto start = Clock::now();
  const AngleResult r = b.tps.read_angles(CallOptions{100ms, 1});
  const auto took = Clock::now() - start;
  EXPECT_EQ(r.call.status, CallStatus::timeout);
  EXPECT_EQ(r.call.attempts, 2);
  EXPECT_NE(r.call.fault.find("no reply within 0.1 s"), std::string::npos) << r.call.fault;
  EXPECT_GE(took, 200ms);
  EXPECT_LT(took, 1000ms);  // (retries + 1) x timeout, and some slack for a loaded machine
  EXPECT_EQ(b.client.counters().timeouts, 2U);
  EXPECT_EQ(b.station.stats().timeouts, 2U);
  // The instrument answers again: so does the client, without a reconnect.
  b.station.set_faults({});
  EXPECT_TRUE(b.tps.read_angles().reading);
  EXPECT_EQ(b.client.counters().connects, 1U);
}

TEST(GeocomClient, GarbageIsNamedAndTheNextCallRecovers) {
  Bench b;
  StationFaults f;
  f.garbage = 1.0;
  b.connect_then(f);
  int garbage_calls = 0;
  for (int i = 0; i < 6; ++i) {  // the station's four kinds of garbage, drawn at random
    const AngleResult r = b.tps.read_angles(CallOptions{100ms, 0});
    EXPECT_FALSE(r.reading);
    if (r.call.status == CallStatus::garbage) {
      ++garbage_calls;
      EXPECT_NE(r.call.fault.find("garbage: "), std::string::npos) << r.call.fault;
    }
  }
  EXPECT_EQ(garbage_calls, 6);
  EXPECT_GE(b.client.counters().garbage, 6U);
  b.station.set_faults({});
  const AngleResult r = b.tps.read_angles();
  ASSERT_TRUE(r.reading) << r.call.fault;
  EXPECT_NEAR(r.reading->hz_gon, kTrueHzGon, 0.002);
}

TEST(GeocomClient, ALateReplyIsNotTakenForTheNextOnesAnswer) {
  Bench b;
  StationFaults f;
  f.late = 1.0;
  b.connect_then(f);
  const AngleResult late = b.tps.read_angles(CallOptions{60ms, 0});
  EXPECT_EQ(late.call.status, CallStatus::timeout);
  b.station.set_faults({});
  // The late reply arrives while the next request waits: dropped by its transaction id
  // (or drained before the next request goes out), never returned as this call's answer.
  b.alidade.set(200.0);
  std::this_thread::sleep_for(200ms);
  const AngleResult r = b.tps.read_angles(CallOptions{500ms, 0});
  ASSERT_TRUE(r.reading) << r.call.fault;
  EXPECT_NEAR(r.reading->hz_gon, 200.0, 0.002);
  std::this_thread::sleep_for(100ms);
  const AngleResult next = b.tps.read_angles();
  ASSERT_TRUE(next.reading) << next.call.fault;
  EXPECT_NEAR(next.reading->hz_gon, 200.0, 0.002);
  EXPECT_GE(b.client.counters().stale, 1U);
}

TEST(GeocomClient, AnUnplugIsNamedAndTheClientReconnects) {
  Bench b;
  ASSERT_EQ(b.client.connect_if_due(), LinkState::connected);
  ASSERT_TRUE(b.tps.read_angles().reading);
  b.station.unplug(0.3);
  // The station's thread closes the pty within its poll period.
  const auto unplugged_by = Clock::now() + 1000ms;
  while (b.station.plugged() && Clock::now() < unplugged_by) std::this_thread::sleep_for(5ms);
  ASSERT_FALSE(b.station.plugged());
  const auto lost_at = Clock::now();
  const AngleResult r = b.tps.read_angles();
  EXPECT_FALSE(r.reading);
  EXPECT_EQ(r.call.status, CallStatus::port_lost) << r.call.fault;
  EXPECT_NE(r.call.fault.find("port lost during TMC_GetAngle5"), std::string::npos) << r.call.fault;
  EXPECT_EQ(b.client.state(), LinkState::lost);
  EXPECT_EQ(b.client.counters().port_losses, 1U);
  // While it is away: calls end at once with the reason, nothing hangs.
  const auto call_start = Clock::now();
  const AngleResult away = b.tps.read_angles();
  EXPECT_LT(Clock::now() - call_start, 500ms);
  EXPECT_FALSE(away.reading);
  // Back after 0.3 s under a new /dev/pts name: reopened by its stable name within 2 s.
  ASSERT_TRUE(connect_within(b.client, 2000ms)) << b.client.last_problem();
  EXPECT_LT(Clock::now() - lost_at, 2000ms);
  EXPECT_EQ(b.client.counters().connects, 2U);
  const AngleResult back = b.tps.read_angles();
  ASSERT_TRUE(back.reading) << back.call.fault;
  EXPECT_NEAR(back.reading->hz_gon, kTrueHzGon, 0.002);
}

TEST(GeocomClient, AnUnplugDuringTheRequestsIsSurvived) {
  TempDir dir;
  FixedAlidade alidade(kTrueHzGon);
  StationSimSettings s = quick_station(dir.path());
  s.faults.unplugs.push_back({5, 0.2});  // the 5th request (NullProc is the 1st) gets no reply
  SimulatedStation station(s, alidade);
  KernelSerialIo kernel;
  GeocomClient client(kernel, quick_link(station.path()));
  TotalStation tps(client);
  int readings = 0;
  int failures = 0;
  const auto end = Clock::now() + 3000ms;
  while (readings < 10 && Clock::now() < end) {
    if (tps.read_angles(CallOptions{100ms, 0}).reading) {
      ++readings;
    } else {
      ++failures;
      std::this_thread::sleep_for(20ms);
    }
  }
  EXPECT_EQ(readings, 10);
  EXPECT_GE(failures, 1);
  EXPECT_EQ(station.stats().unplugs, 1U);
  EXPECT_EQ(client.counters().connects, 2U);
}

TEST(GeocomClient, AnAbsentPortIsAStateWithTheFix) {
  TempDir dir;
  KernelSerialIo kernel;
  GeocomClient client(kernel, quick_link(dir.path() + "/ttyUSB9"));
  EXPECT_EQ(client.connect_if_due(), LinkState::opening);
  EXPECT_NE(client.last_problem().find("not plugged in"), std::string::npos) << client.last_problem();
  const CallResult r = client.call(geocom::rpc::kComNullProc);
  EXPECT_EQ(r.status, CallStatus::not_connected);
  EXPECT_NE(r.fault.find("not connected: "), std::string::npos) << r.fault;
  EXPECT_GT(client.next_connect_at(), Clock::now() - 1s);
}

TEST(GeocomClient, APortThatDoesNotSpeakGeocomIsNotConnected) {
  TempDir dir;
  const std::string path = dir.path() + "/ttyUSB0";
  PtyPeer silent(path);  // e.g. an instrument in its GSI mode, or a GPS receiver
  KernelSerialIo kernel;
  GeocomClient client(kernel, quick_link(path));
  EXPECT_EQ(client.connect_if_due(), LinkState::opening);
  EXPECT_NE(client.last_problem().find("no answer to COM_NullProc"), std::string::npos) << client.last_problem();
  EXPECT_NE(client.last_problem().find("GeoCOM at 19200 baud"), std::string::npos) << client.last_problem();
  EXPECT_EQ(client.counters().open_failures, 1U);
}

TEST(GeocomClient, TheDriveOfAMotorisedInstrument) {
  TempDir dir;
  DrivenAlidade alidade(100.0, Clock::now());
  SimulatedStation station(quick_station(dir.path()), alidade);
  KernelSerialIo kernel;
  GeocomClient client(kernel, quick_link(station.path()));
  TotalStation tps(client);
  EXPECT_EQ(tps.identify().motorised, true);
  EXPECT_EQ(tps.set_hz_velocity(0.1).status, CallStatus::instrument_error);  // controller not started
  ASSERT_TRUE(tps.start_velocity_mode().ok());
  ASSERT_TRUE(tps.set_hz_velocity(0.1).ok());
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(tps.stop_drive().ok());
  const AngleResult r = tps.read_angles();
  ASSERT_TRUE(r.reading);
  EXPECT_GT(r.reading->hz_gon, 100.0 + 0.05 * 0.1 / core::north::kRadPerGon);  // it turned
}

TEST(GeocomClient, AutomaticTrackingThroughTheSimulatedInstrument) {
  // The tracking controller's commands go out as MOT_SetVelocity through the real client
  // and pty to the simulated instrument, whose drive the physical gyro (sim/) follows in
  // real time: the pointer, 1 incr off zero at the start, is brought to zero and kept
  // there; a stop request brings the drive to rest (MOT_SetVelocity 0, MOT_StopController).
  TempDir dir;
  sim::PhysicalGyroParams params;
  const double c_gon = params.instrument.c_gon_per_incr;
  const double start_gon = params.instrument.north_gon + 0.4;
  const auto t0 = Clock::now();
  DrivenAlidade alidade(start_gon, t0);
  sim::PhysicalGyro gyro(params, sim::InitialSwing{6.0, 1.0, 0.0, 0.0}, start_gon);
  SimulatedStation station(quick_station(dir.path()), alidade);
  KernelSerialIo kernel;
  GeocomClient client(kernel, quick_link(station.path()));
  TotalStation tps(client);
  ASSERT_EQ(tps.identify().motorised, true);
  ASSERT_TRUE(tps.start_velocity_mode().ok());
  TrackingControllerConfig config;
  config.c_gon_per_incr = c_gon;
  config.command_latency_s = 0.003;  // the quick station's half round trip
  TrackingController controller(config);
  controller.start(0.0);
  const auto seconds = [&](Clock::time_point at) { return std::chrono::duration<double>(at - t0).count(); };
  // Start 1 incr off: the alidade turned from the gyro's direction.
  double worst_late = 0.0;
  double initial = 0.0;
  int commands = 0;
  while (seconds(Clock::now()) < 5.0) {
    const auto now = Clock::now();
    gyro.advance_to(seconds(now), alidade.hz_gon(now));
    if (commands == 0) initial = gyro.pointer_incr();
    controller.on_frame(seconds(now), gyro.pointer_incr());
    if (seconds(now) > 3.0) worst_late = std::max(worst_late, std::abs(gyro.pointer_incr()));
    ASSERT_TRUE(tps.set_hz_velocity(controller.command(seconds(Clock::now())).velocity_rad_s).ok());
    ++commands;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GT(std::abs(initial), 0.5);  // the swing started well off zero
  EXPECT_LT(worst_late, 0.05);
  EXPECT_GT(commands, 50);
  controller.stop(StopReason::stop_requested, seconds(Clock::now()));
  const auto stop_at = Clock::now();
  ASSERT_TRUE(tps.set_hz_velocity(controller.command(seconds(stop_at)).velocity_rad_s).ok());
  ASSERT_TRUE(tps.stop_drive().ok());
  EXPECT_TRUE(controller.at_rest());
  EXPECT_EQ(alidade.velocity_rad_s(Clock::now() + 10ms), 0.0);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - stop_at).count(), 0.5);
}

}  // namespace
}  // namespace gyrod::link
