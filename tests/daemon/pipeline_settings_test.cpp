// The mapping of [source] faults (the drill facility) from the config file to the fake
// device's fault plan: parsed, kept across the source override, refused for a camera.
#include "daemon/pipeline_settings.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/config_loader.hpp"
#include "config/source_uri.hpp"
#include "core/error.hpp"

namespace gyrod::daemon {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PipelineSettingsFaults, TheDrillBecomesTheFakeDevicesFaultPlan) {
  // The key before and after uri: the loader keeps it either way.
  for (const char* text : {"[source]\nfaults = \"unplug@100:0.5,gap@300:5\"\nuri = \"replay:/data/run\"\n",
                           "[source]\nuri = \"replay:/data/run\"\nfaults = \"unplug@100:0.5,gap@300:5\"\n"}) {
    const config::Config c = config::parse_config(text, "test.toml");
    EXPECT_EQ(c.source.faults, "unplug@100:0.5,gap@300:5");
    const capture::CaptureOptions options = capture_options(c);
    ASSERT_EQ(options.faults.size(), 2u);
    EXPECT_EQ(options.faults[0].kind, capture::FaultKind::unplug);
    EXPECT_EQ(options.faults[0].frame, 100);
    EXPECT_DOUBLE_EQ(options.faults[0].seconds, 0.5);
    EXPECT_EQ(options.faults[1].kind, capture::FaultKind::sequence_gap);
    EXPECT_EQ(options.faults[1].frame, 300);
    EXPECT_EQ(options.faults[1].count, 5);
  }
  const config::Config sim = config::parse_config("[source]\nfaults = \"stall@10:2\"\n", "test.toml");
  EXPECT_EQ(capture_options(sim).faults.size(), 1u);
}

TEST(PipelineSettingsFaults, NoDrillNoFaults) {
  EXPECT_TRUE(capture_options(config::Config{}).faults.empty());
  EXPECT_TRUE(config::Config{}.source.faults.empty());
}

TEST(PipelineSettingsFaults, ABadPlanNamesTheKeyAndTheItem) {
  config::Config c;
  c.source.faults = "unplug@100:0.5,jam@3";
  const std::string message = error_of([&] { (void)capture_options(c); });
  EXPECT_THAT(message, HasSubstr("source.faults"));
  EXPECT_THAT(message, HasSubstr("jam@3"));
}

TEST(PipelineSettingsFaults, ACameraCannotBeFaulted) {
  const std::string loaded = error_of(
      [] { (void)config::parse_config("[source]\nuri = \"v4l2:/dev/video0\"\nfaults = \"eio@5\"\n", "t.toml"); });
  EXPECT_THAT(loaded, HasSubstr("t.toml:3"));
  EXPECT_THAT(loaded, HasSubstr("source.faults"));
  // A source turned into a camera after loading (as an override could) is refused too.
  config::Config c;
  c.source = config::parse_source_uri("v4l2:/dev/video0");
  c.source.faults = "eio@5";
  EXPECT_THAT(error_of([&] { (void)capture_options(c); }), HasSubstr("source.faults"));
}

TEST(PipelineSettingsFaults, ANonStringIsRefusedByTheLoader) {
  EXPECT_THAT(error_of([] { (void)config::parse_config("[source]\nfaults = 5\n", "t.toml"); }),
              HasSubstr("source.faults"));
}

}  // namespace
}  // namespace gyrod::daemon
