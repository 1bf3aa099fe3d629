#include "config/source_uri.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace gyrod::config {
namespace {

TEST(SourceUri, AcceptsEveryForm) {
  EXPECT_EQ(parse_source_uri("sim").kind, SourceConfig::Kind::sim);
  const auto v4l2 = parse_source_uri("v4l2:/dev/video2");
  EXPECT_EQ(v4l2.kind, SourceConfig::Kind::v4l2);
  EXPECT_EQ(v4l2.path, "/dev/video2");
  const auto by_id = parse_source_uri("/dev/v4l/by-id/usb-Cam-video-index0");
  EXPECT_EQ(by_id.kind, SourceConfig::Kind::v4l2);
  EXPECT_EQ(by_id.path, "/dev/v4l/by-id/usb-Cam-video-index0");
  const auto replay = parse_source_uri("replay:/tmp/run 1/seq");
  EXPECT_EQ(replay.kind, SourceConfig::Kind::replay);
  EXPECT_EQ(replay.path, "/tmp/run 1/seq");
  const auto first = parse_source_uri("v4l2:auto");
  EXPECT_EQ(first.kind, SourceConfig::Kind::v4l2);
  EXPECT_EQ(first.path, "auto");
  for (const char* text : {"sim", "v4l2:auto", "v4l2:/dev/video0", "replay:rel/dir"}) {
    EXPECT_EQ(to_uri(parse_source_uri(text)), text);
  }
}

TEST(SourceUri, RejectsWithTheAcceptedForms) {
  for (const char* bad : {"", "camera", "v4l2:video0", "v4l2:Auto", "replay:", "SIM", "dev/video0"}) {
    try {
      (void)parse_source_uri(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("v4l2:") != std::string::npos || what.find("replay:PATH") != std::string::npos) << what;
    }
  }
}

TEST(Pacing, ParsesNamesAndFactors) {
  EXPECT_EQ(parse_pacing("max").mode, Pacing::Mode::max);
  EXPECT_EQ(parse_pacing("realtime").mode, Pacing::Mode::realtime);
  EXPECT_EQ(parse_pacing("10"), (Pacing{Pacing::Mode::factor, 10.0}));
  EXPECT_EQ(parse_pacing("2.5x"), (Pacing{Pacing::Mode::factor, 2.5}));
  EXPECT_EQ(to_string(parse_pacing("2.5")), "2.5x");
  for (const char* bad : {"", "fast", "0", "-3", "1e9", "nan", "10xx", "x"}) {
    EXPECT_THROW((void)parse_pacing(bad), InputError) << bad;
  }
}

}  // namespace
}  // namespace gyrod::config
