#include <gtest/gtest.h>

#include "core/error.hpp"
#include "daemon/gpiod_led_backend.hpp"
#include "daemon/led_controller.hpp"
#include "daemon/led_status.hpp"
#include "tests/daemon/fake_led_backend.hpp"

namespace gyrod::daemon {
namespace {

using std::chrono::milliseconds;
using testing::FakeLedBackend;

TEST(BlinkPattern, HeartbeatIsTheKernelTrigger) {
  const auto& hb = patterns::kHeartbeat;
  EXPECT_EQ(hb.period(), milliseconds(1260));
  EXPECT_TRUE(hb.level_at(milliseconds(0)));
  EXPECT_TRUE(hb.level_at(milliseconds(69)));
  EXPECT_FALSE(hb.level_at(milliseconds(70)));
  EXPECT_TRUE(hb.level_at(milliseconds(315)));
  EXPECT_FALSE(hb.level_at(milliseconds(385)));
  EXPECT_FALSE(hb.level_at(milliseconds(1259)));
  EXPECT_TRUE(hb.level_at(milliseconds(1260 * 7 + 10)));
  EXPECT_EQ(hb.until_change(milliseconds(0)), milliseconds(70));
  EXPECT_EQ(hb.until_change(milliseconds(100)), milliseconds(215));
  EXPECT_EQ(patterns::kOn.until_change(milliseconds(5)), milliseconds::max());
  EXPECT_TRUE(patterns::kOn.level_at(milliseconds(123456)));
  EXPECT_FALSE(patterns::kOff.level_at(milliseconds(0)));
}

TEST(LedController, FollowsTheScheduleItAnnounces) {
  FakeLedBackend backend;
  LedController leds(backend);
  leds.set_pattern(Led::heartbeat, patterns::kHeartbeat, milliseconds(1000));
  std::vector<std::pair<long, bool>> seen;
  milliseconds now(1000);
  for (int i = 0; i < 9; ++i) {
    backend.writes.clear();
    const milliseconds next = leds.update(now);
    for (const auto& w : backend.writes) {
      if (w.led == Led::heartbeat) seen.emplace_back(static_cast<long>((now - milliseconds(1000)).count()), w.lit);
    }
    now = next;
  }
  const std::vector<std::pair<long, bool>> expected{{0, true},    {70, false},   {315, true},
                                                    {385, false}, {1260, true},  {1330, false},
                                                    {1575, true}, {1645, false}, {2520, true}};
  EXPECT_EQ(seen, expected);
}

TEST(LedController, WritesOnlyChangesAndKeepsThePhaseOfAnUnchangedPattern) {
  FakeLedBackend backend;
  LedController leds(backend);
  leds.set_pattern(Led::converged, patterns::kSlowBlink, milliseconds(0));
  (void)leds.update(milliseconds(0));
  const auto first = backend.writes.size();  // every LED written once (state unknown before)
  EXPECT_EQ(first, kLedCount);
  (void)leds.update(milliseconds(100));
  EXPECT_EQ(backend.writes.size(), first) << "wrote a level that did not change";
  leds.set_pattern(Led::converged, patterns::kSlowBlink, milliseconds(400));  // same: no restart
  (void)leds.update(milliseconds(600));
  EXPECT_FALSE(backend.lit(Led::converged)) << "the phase restarted";
  leds.set_pattern(Led::converged, patterns::kFastBlink, milliseconds(600));  // changed: restarts
  (void)leds.update(milliseconds(600));
  EXPECT_TRUE(backend.lit(Led::converged));
}

TEST(LedStatus, EachLedShowsItsState) {
  FakeLedBackend backend;
  LedController leds(backend);
  LedInputs in;
  show_status(leds, in, milliseconds(0));
  EXPECT_EQ(leds.pattern(Led::heartbeat), patterns::kHeartbeat);
  EXPECT_EQ(leds.pattern(Led::pointer), patterns::kOff);
  EXPECT_EQ(leds.pattern(Led::converged), patterns::kOff);
  EXPECT_EQ(leds.pattern(Led::fault), patterns::kOff);

  in.pointer_seen = true;
  in.measuring = true;
  in.fit_state = FitState::estimating;
  in.source_state = SourceState::streaming;
  show_status(leds, in, milliseconds(10));
  EXPECT_EQ(leds.pattern(Led::pointer), patterns::kOn);
  EXPECT_EQ(leds.pattern(Led::converged), patterns::kSlowBlink);

  in.fit_state = FitState::converged;
  show_status(leds, in, milliseconds(20));
  EXPECT_EQ(leds.pattern(Led::converged), patterns::kOn);
  EXPECT_TRUE(backend.lit(Led::converged));

  in.source_state = SourceState::waiting;  // camera unplugged
  show_status(leds, in, milliseconds(30));
  EXPECT_EQ(leds.pattern(Led::fault), patterns::kFastBlink);
  in.journal_failing = true;
  show_status(leds, in, milliseconds(40));
  EXPECT_EQ(leds.pattern(Led::fault), patterns::kOn);
}

TEST(LedStatus, ExitStates) {
  FakeLedBackend backend;
  LedController leds(backend);
  LedInputs in{true, true, FitState::converged, SourceState::streaming, false};
  show_status(leds, in, milliseconds(0));
  show_exit(leds, /*clean=*/true, milliseconds(50));
  for (std::size_t i = 0; i < kLedCount; ++i) EXPECT_FALSE(backend.levels[i]) << to_string(static_cast<Led>(i));
  show_status(leds, in, milliseconds(60));
  show_exit(leds, /*clean=*/false, milliseconds(70));
  EXPECT_TRUE(backend.lit(Led::fault));
  EXPECT_FALSE(backend.lit(Led::heartbeat));
  EXPECT_FALSE(backend.lit(Led::converged));
}

// The real backend on a chip that is not there: a SystemError that names the chip and
// the fix (no gpiochip exists on a build machine; the box has one).
TEST(GpiodLedBackend, AMissingChipIsNamed) {
  config::LedConfig c;
  c.chip = "gpiochip-gyrod-test-missing";
  c.heartbeat = 3;
  try {
    GpiodLedBackend backend(c);
    FAIL() << "opened a chip that does not exist";
  } catch (const SystemError& e) {
    EXPECT_NE(std::string(e.what()).find("gpiochip-gyrod-test-missing"), std::string::npos) << e.what();
    EXPECT_NE(e.error_number(), 0);
  }
}

}  // namespace
}  // namespace gyrod::daemon
