// gyrod's total-station thread (daemon/total_station_link.hpp) with the simulated
// instrument (device "sim", a real pty): it connects and says so in STATUS, averages
// alpha_s at START and at STOP (STOP's value covers both), reads z, reads the circle at
// the tracking rate, and without a port it says why in STATUS and in the outcome.

#include "daemon/total_station_link.hpp"

#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "link/setting_average.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

config::Config sim_config() {
  config::Config c;
  c.total_station.enabled = true;
  c.total_station.device = "sim";
  c.total_station.setting_readings = 4;
  c.total_station.tracking_rate_hz = 4.0;
  return c;
}

bool wait_for_state(const TotalStationStatusBoard& board, const std::string& state, std::chrono::milliseconds limit) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (board.get().state == state) return true;
    std::this_thread::sleep_for(10ms);
  }
  return false;
}

std::optional<LinkOutcome> next_outcome(TotalStationLink& link, std::chrono::milliseconds limit) {
  const auto end = Clock::now() + limit;
  LinkOutcome out;
  while (Clock::now() < end) {
    if (link.poll(out)) return out;
    std::this_thread::sleep_for(5ms);
  }
  return std::nullopt;
}

TEST(TotalStationLink, ConnectsToTheSimulatedInstrumentAndSaysSo) {
  TotalStationStatusBoard board;
  TotalStationLink link(sim_config(), board);
  ASSERT_TRUE(wait_for_state(board, "connected", 3000ms)) << board.get().reason;
  const TotalStationStatus s = board.get();
  EXPECT_EQ(s.instrument, "TS30 364100");
  EXPECT_NEAR(s.reading_sigma_gon, 0.5 * 400.0 / 1296000.0, 1e-12);  // the TS30's 0.5" spec
  EXPECT_TRUE(s.reason.empty());
  EXPECT_TRUE(link.connected());
}

TEST(TotalStationLink, AlphaSAtStartAndStopAndZ) {
  TotalStationStatusBoard board;
  TotalStationLink link(sim_config(), board);
  const MeasurementId id("20261218-000000-gyro");
  link.submit(LinkJob{LinkJobKind::setting, id, "START", 0, {}});
  const auto start = next_outcome(link, 5000ms);
  ASSERT_TRUE(start);
  ASSERT_TRUE(start->value_gon) << start->problem;
  EXPECT_EQ(start->id, id);
  EXPECT_EQ(start->readings, 4);
  ASSERT_TRUE(start->value_gon->sigma);
  // sigma: the spec (0.154 mgon) and the spread of four readings with 0.15 mgon noise.
  EXPECT_GE(*start->value_gon->sigma, 0.5 * 400.0 / 1296000.0);
  EXPECT_LT(*start->value_gon->sigma, 0.0005);
  EXPECT_LT(std::abs(start->value_gon->value - kSimulatedSettingGon), 4.0 * *start->value_gon->sigma);

  link.submit(LinkJob{LinkJobKind::setting, id, "STOP", 0, {}});
  const auto stop = next_outcome(link, 5000ms);
  ASSERT_TRUE(stop && stop->value_gon) << (stop ? stop->problem : "no outcome");
  EXPECT_EQ(stop->readings, 8);                   // START's four and STOP's four
  EXPECT_TRUE(stop->note.empty()) << stop->note;  // the alidade did not turn
  EXPECT_LT(std::abs(stop->value_gon->value - kSimulatedSettingGon), 4.0 * *stop->value_gon->sigma);

  link.submit(LinkJob{LinkJobKind::target, id, "TARGET", 42, "t"});
  const auto z = next_outcome(link, 5000ms);
  ASSERT_TRUE(z && z->value_gon) << (z ? z->problem : "no outcome");
  EXPECT_EQ(z->kind, LinkJobKind::target);
  EXPECT_EQ(z->client, 42U);
  EXPECT_EQ(z->tag, "t");
  EXPECT_EQ(z->readings, 4);
}

TEST(TotalStationLink, ReadsTheCircleAtTheTrackingRateUntilStopped) {
  TotalStationStatusBoard board;
  TotalStationLink link(sim_config(), board);
  ASSERT_TRUE(wait_for_state(board, "connected", 3000ms));
  const MeasurementId id("20261218-000000-tracking");
  link.submit(LinkJob{LinkJobKind::tracking_start, id, "START", 0, {}});
  std::vector<LinkOutcome> readings;
  const auto end = Clock::now() + 1500ms;
  while (Clock::now() < end) {
    if (auto o = next_outcome(link, 100ms)) readings.push_back(*o);
  }
  link.submit(LinkJob{LinkJobKind::tracking_stop, id, "STOP", 0, {}});
  // 4 Hz for 1.5 s: about 6 (a reading takes 50-150 ms, within the 250 ms period).
  ASSERT_GE(readings.size(), 4U);
  EXPECT_LE(readings.size(), 8U);
  for (std::size_t i = 0; i < readings.size(); ++i) {
    EXPECT_EQ(readings[i].kind, LinkJobKind::tracking_start);
    EXPECT_EQ(readings[i].id, id);
    EXPECT_NEAR(readings[i].hz_gon, kSimulatedSettingGon, 0.002);
    if (i > 0) {
      const double dt_s = std::chrono::duration<double>(readings[i].taken_at - readings[i - 1].taken_at).count();
      EXPECT_GT(dt_s, 0.1);
      EXPECT_LT(dt_s, 0.5);
    }
  }
  std::this_thread::sleep_for(400ms);  // one that was on its way when the stop came
  LinkOutcome out;
  while (link.poll(out)) {
  }
  EXPECT_FALSE(next_outcome(link, 600ms)) << "readings after tracking_stop";
}

TEST(TotalStationLink, WithoutThePortItSaysWhyAndReadsNothing) {
  config::Config c = sim_config();
  c.total_station.device = "/nonexistent/ttyUSB0";
  TotalStationStatusBoard board;
  TotalStationLink link(c, board);
  ASSERT_TRUE(wait_for_state(board, "disconnected", 2000ms));
  const auto end = Clock::now() + 2000ms;
  while (board.get().reason.find("not plugged in") == std::string::npos && Clock::now() < end) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_NE(board.get().reason.find("/nonexistent/ttyUSB0"), std::string::npos) << board.get().reason;
  EXPECT_NE(board.get().reason.find("not plugged in"), std::string::npos) << board.get().reason;
  link.submit(LinkJob{LinkJobKind::setting, MeasurementId("x"), "START", 0, {}});
  const auto o = next_outcome(link, 3000ms);
  ASSERT_TRUE(o);
  EXPECT_FALSE(o->value_gon);
  EXPECT_NE(o->problem.find("alpha_s not read at START"), std::string::npos) << o->problem;
  EXPECT_NE(o->problem.find("disconnected"), std::string::npos) << o->problem;
}

TEST(SettingAverage, MeanAcrossZeroSpreadAndSigma) {
  const std::vector<double> hz{399.9990, 0.0010, 399.9995, 0.0005};
  const auto a = link::average_setting(hz, 0.0002);
  ASSERT_TRUE(a);
  EXPECT_NEAR(std::fmod(a->mean_gon + 200.0, 400.0) - 200.0, 0.0, 1e-9);  // 0, not 200
  EXPECT_NEAR(a->spread_gon, std::sqrt((2 * 1e-6 + 2 * 0.25e-6) / 3.0), 1e-9);
  EXPECT_NEAR(a->sigma_gon, std::sqrt(0.0002 * 0.0002 + a->spread_gon * a->spread_gon / 4.0), 1e-12);
  EXPECT_EQ(a->count, 4);
  EXPECT_FALSE(link::average_setting({}, 0.0002));
  const std::vector<double> one{123.0};
  EXPECT_DOUBLE_EQ(link::average_setting(one, 0.0002)->sigma_gon, 0.0002);
}

}  // namespace
}  // namespace gyrod::daemon
