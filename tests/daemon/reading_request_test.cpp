// READING and the EXPORT selection: what the parser takes and what it refuses.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "daemon/request.hpp"

namespace gyrod::daemon {
namespace {

using ::testing::HasSubstr;

Request parsed(std::string_view line) {
  auto result = parse_request(line);
  if (auto* e = std::get_if<RequestError>(&result)) throw std::runtime_error(e->message);
  return std::get<Request>(std::move(result));
}

std::string refused(std::string_view line) {
  auto result = parse_request(line);
  if (auto* e = std::get_if<RequestError>(&result)) return e->message;
  return "accepted";
}

TEST(ReadingRequest, OneReadingNowOrAtATime) {
  auto r = std::get<ReadingRequest>(parsed(R"({"class":"READING","hz":307.1234})").body);
  EXPECT_EQ(r.hz_gon, 307.1234);
  EXPECT_FALSE(r.t_s);
  EXPECT_FALSE(r.id);
  r = std::get<ReadingRequest>(parsed(R"({"class":"READING","hz":0,"t":12.5,"id":"m1"})").body);
  EXPECT_EQ(r.t_s, 12.5);
  EXPECT_EQ(r.id, "m1");
}

TEST(ReadingRequest, AnImport) {
  const auto r =
      std::get<ReadingRequest>(parsed(R"({"class":"READING","id":"m1","readings":[[0,307.1],[30.5,306.2]]})").body);
  ASSERT_EQ(r.readings.size(), 2u);
  EXPECT_EQ(r.readings[1], (CircleReading{30.5, 306.2}));
}

TEST(ReadingRequest, RefusalsSayWhatToSend) {
  EXPECT_THAT(refused(R"({"class":"READING"})"), HasSubstr("\"hz\" (the circle reading, gon in [0, 400)) is required"));
  EXPECT_THAT(refused(R"({"class":"READING","hz":400})"), HasSubstr("\"hz\""));
  EXPECT_THAT(refused(R"({"class":"READING","hz":"307.1"})"), HasSubstr("must be a number"));
  EXPECT_THAT(refused(R"({"class":"READING","hz":307,"readings":[[0,1]]})"), HasSubstr("not both"));
  EXPECT_THAT(refused(R"({"class":"READING","readings":[]})"), HasSubstr("1 to 500 pairs"));
  EXPECT_THAT(refused(R"({"class":"READING","readings":[[0]]})"), HasSubstr("[t_s, hz_gon]"));
  EXPECT_THAT(refused(R"({"class":"READING","readings":[[0,-1]]})"), HasSubstr("[t_s, hz_gon]"));
  EXPECT_THAT(refused(R"({"class":"READING","hz":1,"w1k":2})"), HasSubstr("unknown field \"w1k\""));
  EXPECT_THAT(refused(R"({"class":"READING","hz":1,"id":""})"), HasSubstr("result id"));
}

TEST(ExportRequest, IdsAndRoles) {
  const auto e = std::get<ExportRequest>(
      parsed(R"({"class":"EXPORT","ids":["a","b"],"gyro1":"c","allow_mixed_scale":true})").body);
  EXPECT_EQ(e.selection.ids, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(e.selection.gyro1, "c");
  EXPECT_TRUE(e.selection.allow_mixed_scale);
  EXPECT_THAT(refused(R"({"class":"EXPORT","ids":"a"})"), HasSubstr("\"ids\" must be an array"));
  EXPECT_THAT(refused(R"({"class":"EXPORT","ids":[1]})"), HasSubstr("result ids"));
  EXPECT_THAT(refused(R"({"class":"EXPORT","allow_mixed_scale":1})"), HasSubstr("true or false"));
}

TEST(AnnotateRequest, ANoteIsStampedByGyrodNotTheClient) {
  const auto a = std::get<AnnotateRequest>(parsed(R"({"class":"ANNOTATE","id":"m1","note":"wind"})").body);
  ASSERT_EQ(a.metadata.notes.size(), 1u);
  EXPECT_EQ(a.metadata.notes[0].text, "wind");
  EXPECT_TRUE(a.metadata.notes[0].utc.empty());
  EXPECT_THAT(refused(R"({"class":"ANNOTATE","id":"m1","notes":[]})"), HasSubstr("unknown field \"notes\""));
}

}  // namespace
}  // namespace gyrod::daemon
