#include "daemon/json_writer.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace gyrod::daemon {
namespace {

using nlohmann::json;

TEST(JsonWriter, NestedObjectsAndArrays) {
  JsonWriter w;
  w.begin_object().field("a", 1).key("b").begin_array().value(1.5).value("x").begin_object().end_object().end_array();
  w.key("c").begin_object().field("d", true).end_object().end_object();
  EXPECT_EQ(w.view(), R"({"a":1,"b":[1.5,"x",{}],"c":{"d":true}})");
}

TEST(JsonWriter, OmitsFieldsWithoutAValue) {
  JsonWriter w;
  w.begin_object();
  w.field("absent", std::optional<double>());
  w.field("nan", std::numeric_limits<double>::quiet_NaN());
  w.field("inf", std::optional<double>(std::numeric_limits<double>::infinity()));
  w.field("present", std::optional<double>(2.0));
  w.end_object();
  EXPECT_EQ(w.view(), R"({"present":2})");
}

TEST(JsonWriter, NumbersReadBackExactly) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> exponent(-300, 300);
  for (int i = 0; i < 2000; ++i) {
    const double x = std::pow(10.0, exponent(rng)) * (i % 2 ? -1 : 1);
    JsonWriter w;
    w.begin_array().value(x).value(static_cast<std::int64_t>(rng())).end_array();
    const json j = json::parse(w.view());
    ASSERT_EQ(j[0].get<double>(), x) << w.view();
  }
  JsonWriter w;
  w.value(std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(json::parse(w.view()).get<std::int64_t>(), std::numeric_limits<std::int64_t>::min());
}

TEST(JsonWriter, EscapesAndRepairsStrings) {
  const std::string nasty = std::string("q\"b\\s\n\t\r\x01\x7f") + "\xc3\xa9" + "\xff" + "\xe2\x82" + "\xed\xa0\x80" +
                            std::string(1, '\0') + "\xf0\x9f\x98\x80";
  JsonWriter w;
  w.begin_object().field(nasty, nasty).end_object();
  const json j = json::parse(w.view());  // throws on invalid JSON or UTF-8
  const std::string expected = std::string("q\"b\\s\n\t\r\x01\x7f") + "\xc3\xa9" + "\xef\xbf\xbd" + "\xef\xbf\xbd" +
                               "\xef\xbf\xbd" + "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd" + std::string(1, '\0') +
                               "\xf0\x9f\x98\x80";
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.begin().key(), j.begin().value().get<std::string>());
  EXPECT_EQ(j.begin().value().get<std::string>(), expected);
}

TEST(JsonWriter, RandomBytesAlwaysGiveValidJson) {
  std::mt19937_64 rng(9);
  for (int i = 0; i < 3000; ++i) {
    std::string s(rng() % 40, '\0');
    for (auto& ch : s) ch = static_cast<char>(rng());
    JsonWriter w;
    w.begin_object().field("s", s).end_object();
    ASSERT_TRUE(json::accept(w.view())) << i;
  }
}

TEST(JsonWriter, ClearKeepsCapacity) {
  JsonWriter w(16);
  w.begin_object().field("k", std::string(100, 'x')).end_object();
  const auto* before = w.view().data();
  w.clear();
  w.begin_object().field("k", std::string(90, 'y')).end_object();
  EXPECT_EQ(w.view().data(), before);
}

}  // namespace
}  // namespace gyrod::daemon
