#include "daemon/request.hpp"

#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gyrod::daemon {
namespace {

using ::testing::HasSubstr;

template <typename T>
T parse_as(std::string_view line) {
  auto parsed = parse_request(line);
  if (auto* e = std::get_if<RequestError>(&parsed)) {
    ADD_FAILURE() << line << ": " << e->message;
    return T{};
  }
  auto& body = std::get<Request>(parsed).body;
  if (!std::holds_alternative<T>(body)) {
    ADD_FAILURE() << line << ": parsed as another request";
    return T{};
  }
  return std::get<T>(body);
}

std::string error_of(std::string_view line) {
  auto parsed = parse_request(line);
  if (auto* e = std::get_if<RequestError>(&parsed)) return e->message;
  return "";
}

TEST(Request, EveryClass) {
  (void)parse_as<VersionRequest>(R"({"class":"VERSION"})");
  (void)parse_as<StatusRequest>(R"({"class":"STATUS"})");
  const auto watch = parse_as<WatchRequest>(R"({"class":"WATCH","enable":true,"decimate":25})");
  EXPECT_EQ(watch.enable, true);
  EXPECT_EQ(watch.decimate, 25);
  EXPECT_FALSE(parse_as<WatchRequest>(R"({"class":"WATCH"})").enable.has_value());
  const auto start = parse_as<StartRequest>(R"({"class":"START","kind":"tape-zero","alpha_s":307.2,"note":"shaft 2"})");
  EXPECT_EQ(start.kind, MeasurementKind::tape_zero);
  EXPECT_EQ(start.metadata.alpha_s_gon->value, 307.2);
  EXPECT_FALSE(start.metadata.alpha_s_gon->sigma.has_value());
  ASSERT_EQ(start.metadata.notes.size(), 1u);
  EXPECT_EQ(start.metadata.notes[0].text, "shaft 2");
  EXPECT_EQ(start.metadata.notes[0].utc, "");  // gyrod stamps it when it takes the request
  const auto stop = parse_as<StopRequest>(R"({"class":"STOP","z":12.5,"z_sigma":0.0005})");
  EXPECT_EQ(stop.metadata.z_gon, (Reading{12.5, 0.0005}));
  const auto annotate = parse_as<AnnotateRequest>(R"({"class":"ANNOTATE","id":"m1","w1k":0.0133,"w1k_sigma":1e-7})");
  EXPECT_EQ(annotate.id, "m1");
  EXPECT_EQ(annotate.metadata.w1k_rad_s, (Reading{0.0133, 1e-7}));
  const auto results = parse_as<ResultsRequest>(R"({"class":"RESULTS","last":3})");
  EXPECT_EQ(results.last, 3);
  const auto exp = parse_as<ExportRequest>(R"({"class":"EXPORT","gyro1":"a","tape_zero":"b"})");
  EXPECT_EQ(exp.selection.gyro1, "a");
  EXPECT_EQ(exp.selection.tape_zero, "b");
  EXPECT_FALSE(exp.selection.gyro2.has_value());
}

TEST(Request, TagIsEchoedEvenInErrors) {
  auto parsed = parse_request(R"({"class":"STAUTS","tag":"q7"})");
  ASSERT_TRUE(std::holds_alternative<RequestError>(parsed));
  EXPECT_EQ(std::get<RequestError>(parsed).tag, "q7");
  auto ok = parse_request(R"({"class":"STATUS","tag":"q8"})");
  EXPECT_EQ(std::get<Request>(ok).tag, "q8");
}

TEST(Request, ErrorsSayWhatToSend) {
  EXPECT_THAT(error_of("STATUS"), HasSubstr("not a JSON object"));
  EXPECT_THAT(error_of("[1,2]"), HasSubstr("a request is a JSON object"));
  EXPECT_THAT(error_of(R"({"kind":"gyro"})"), HasSubstr("needs a \"class\""));
  EXPECT_THAT(error_of(R"({"class":"FLY"})"), HasSubstr("requests are VERSION, WATCH, STATUS, START"));
  EXPECT_THAT(error_of(R"({"class":"STATUS","verbose":true})"), HasSubstr("STATUS: unknown field \"verbose\""));
  EXPECT_THAT(error_of(R"({"class":"START"})"), HasSubstr("\"kind\" must be \"tape-zero\", \"gyro\" or \"tracking\""));
  EXPECT_THAT(error_of(R"({"class":"START","kind":"gyro","alpha":1})"),
              HasSubstr("unknown field \"alpha\"; it takes alpha_s"));
  EXPECT_THAT(error_of(R"({"class":"START","kind":"gyro","alpha_s":400})"), HasSubstr("below 400 gon"));
  EXPECT_THAT(error_of(R"({"class":"START","kind":"gyro","alpha_s":-1})"), HasSubstr("from 0 to 400 gon"));
  EXPECT_THAT(error_of(R"({"class":"START","kind":"gyro","alpha_s_sigma":0.001})"), HasSubstr("needs \"alpha_s\""));
  EXPECT_THAT(error_of(R"({"class":"STOP","w1k":0.0133})"), HasSubstr("needs its sigma \"w1k_sigma\""));
  EXPECT_THAT(error_of(R"({"class":"STOP","note":")" + std::string(2000, 'n') + "\"}"), HasSubstr("at most 1024"));
  EXPECT_THAT(error_of(R"({"class":"WATCH","decimate":0})"), HasSubstr("\"decimate\" must be an integer from 1"));
  EXPECT_THAT(error_of(R"({"class":"WATCH","enable":"yes"})"), HasSubstr("true or false"));
  EXPECT_THAT(error_of(R"({"class":"ANNOTATE"})"), HasSubstr("\"id\" is required"));
  EXPECT_THAT(error_of(R"({"class":"EXPORT","gyro1":7})"), HasSubstr("must be a result id"));
  EXPECT_THAT(error_of(R"({"class":"RESULTS","last":0})"), HasSubstr("positive integer"));
  EXPECT_THAT(error_of(R"({"class":"STATUS","tag":5})"), HasSubstr("\"tag\" must be a string"));
  EXPECT_THAT(error_of("{\"class\":\"STATUS\",\"tag\":\"\xff\"}"), HasSubstr("not a JSON object"));  // invalid UTF-8
}

// Hardening: a deep value used to be echoed into the ERROR through json::dump(), which
// recurses once per level (SIGSEGV at 50,000 levels); an ERROR also used to grow with
// what was sent. Now the depth is refused before parsing and messages quote at most a
// few dozen bytes.
TEST(Request, DeepValuesAreRefusedBeforeTheyAreParsedOrEchoed) {
  const std::string deep = std::string(30000, '[') + "1" + std::string(30000, ']');
  for (const std::string& line :
       {R"({"class":"START","kind":"gyro","alpha_s":)" + deep + "}", R"({"class":"RESULTS","last":)" + deep + "}",
        R"({"class":"EXPORT","gyro1":)" + deep + "}"}) {
    const std::string message = error_of(line);
    EXPECT_THAT(message, HasSubstr("nested more than 4 levels")) << line.substr(0, 60);
    EXPECT_LT(message.size(), 200u);
  }
  // Within the depth limit, a nested value is named, not dumped.
  const std::string shallow = error_of(R"({"class":"START","kind":"gyro","alpha_s":[[1,2,3]]})");
  EXPECT_THAT(shallow, HasSubstr("not an array"));
  EXPECT_THAT(error_of(R"({"class":"RESULTS","last":{"a":[1]}})"), HasSubstr("not an object"));
}

TEST(Request, MessagesNeverGrowWithTheInput) {
  const std::string huge(60000, 'k');
  for (const std::string& line :
       {R"({"class":"STATUS",")" + huge + R"(":1})", R"({"class":")" + huge + R"("})",
        R"({"class":"EXPORT","gyro1":")" + huge + R"("})", R"({"class":"RECORD","file":")" + huge + R"("})",
        R"({"class":"RECORD","enable":false,")" + huge + R"(":1})"}) {
    const std::string message = error_of(line);
    EXPECT_FALSE(message.empty());
    EXPECT_LT(message.size(), 400u) << message.substr(0, 100);
  }
  // A cut never splits a UTF-8 character: the quoted part stays valid text.
  const std::string message = error_of(R"({"class":"STATUS",")" + std::string(39, 'a') + "\xc3\xa9" + "xyz\":1}");
  EXPECT_THAT(message, HasSubstr(std::string(39, 'a') + "...\""));
  EXPECT_THAT(error_of(R"({"class":"STATUS","x":1})" + std::string(kMaxRequestBytes, ' ')),
              HasSubstr("a request is at most 65536 bytes"));
}

// nlohmann's lexer takes a NUL byte for the end of the input: the rest of the line
// used to be dropped without a word ({"class":"STATUS"}\0 anything read as STATUS).
TEST(Request, ANulByteIsAnError) {
  using namespace std::string_literals;
  EXPECT_THAT(error_of("{\"class\":\"STATUS\"}\0{\"class\":\"STOP\"}"s), HasSubstr("NUL byte"));
  EXPECT_THAT(error_of("{\"class\":\"STATUS\"}\0"s), HasSubstr("NUL byte"));
  EXPECT_THAT(error_of("{\"class\":\"STOP\",\"note\":\"a\0b\"}"s), HasSubstr("NUL byte"));
  // The escaped form is ordinary JSON text (and a note may hold it).
  EXPECT_EQ(parse_as<StopRequest>(R"({"class":"STOP","note":"a\u0000b"})").metadata.note_text(),
            std::string("a\0b", 3));
}

// Random lines built from request fragments and noise: every one is parsed to a
// request or an error with a message; nothing throws or crashes.
TEST(RequestFuzz, NeverThrowsAndAlwaysExplains) {
  static const char* kFragments[] = {"{",
                                     "}",
                                     "[",
                                     "]",
                                     "\"class\"",
                                     ":",
                                     ",",
                                     "\"START\"",
                                     "\"STOP\"",
                                     "\"WATCH\"",
                                     "\"kind\"",
                                     "\"gyro\"",
                                     "\"alpha_s\"",
                                     "1e308",
                                     "-0",
                                     "null",
                                     "true",
                                     "\"tag\"",
                                     "\"note\"",
                                     "\"\\u0000\"",
                                     "\"\\ud800\"",
                                     "\xff",
                                     "\"decimate\"",
                                     "99999999999999999999",
                                     "\"EXPORT\"",
                                     "\"gyro1\"",
                                     "\"RESULTS\"",
                                     "\"last\"",
                                     " ",
                                     "\\",
                                     "\"id\""};
  static const char* kClasses[] = {"VERSION", "WATCH", "STATUS", "START", "STOP", "ANNOTATE", "RESULTS", "EXPORT", "x"};
  static const char* kFields[] = {"kind",      "alpha_s",   "alpha_s_sigma", "z",        "z_sigma", "w1k",
                                  "w1k_sigma", "note",      "enable",        "decimate", "id",      "last",
                                  "gyro1",     "tape_zero", "tag",           "bogus"};
  static const char* kValues[] = {"\"gyro\"", "\"tape-zero\"", "1",    "0",  "-1", "399.9",
                                  "400",      "1e-7",          "true", "[]", "{}", "null",
                                  "\"m1\"",   "\"\"",          "1.5",  "25"};
  std::mt19937_64 rng(11);
  int parsed_ok = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string line;
    if (i % 2 == 0) {
      // A well-formed object with a random class and random fields.
      line = std::string("{\"class\":\"") + kClasses[rng() % std::size(kClasses)] + "\"";
      const int fields = static_cast<int>(rng() % 4);
      for (int k = 0; k < fields; ++k) {
        line += std::string(",\"") + kFields[rng() % std::size(kFields)] + "\":" + kValues[rng() % std::size(kValues)];
      }
      line += "}";
    } else {
      const int n = static_cast<int>(rng() % 16);
      for (int k = 0; k < n; ++k) {
        if (rng() % 8 == 0) {
          line += static_cast<char>(rng());
        } else {
          line += kFragments[rng() % std::size(kFragments)];
        }
      }
    }
    std::variant<Request, RequestError> result;
    ASSERT_NO_THROW(result = parse_request(line)) << line;
    if (auto* e = std::get_if<RequestError>(&result)) {
      ASSERT_FALSE(e->message.empty()) << line;
    } else {
      ++parsed_ok;
    }
  }
  // Deeply nested input must not exhaust the stack either.
  ASSERT_NO_THROW((void)parse_request(std::string(100000, '[') + std::string(100000, ']')));
  ASSERT_NO_THROW((void)parse_request(R"({"class":"START","kind":"gyro","note":)" + std::string(50000, '[')));
  EXPECT_GT(parsed_ok, 1000);  // the structured half must reach the request handlers
  std::cout << "request fuzz: " << parsed_ok << " of 20000 random lines were valid requests\n";
}

}  // namespace
}  // namespace gyrod::daemon
