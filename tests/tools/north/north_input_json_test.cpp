// The measurement-set file, read strictly: every malformed file is an InputError that
// names the key, and the writer's output reads back to the same inputs.
#include "tools/gyroctl/north_input_json.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.hpp"

#ifndef GYROD_SOURCE_DIR
#error "GYROD_SOURCE_DIR must point at the source tree (docs/examples)"
#endif

namespace gyrod::tools::gyroctl {
namespace {

using core::north::InputId;
using core::north::NorthInputs;

const std::filesystem::path kExample = std::filesystem::path(GYROD_SOURCE_DIR) / "docs/examples/north-table3.json";

std::string minimal(const std::string& extra) {
  return R"({"scale_sign": 1, "latitude_deg": 50.92, "w1": {"value": 0.01384753, "sigma": 1.3e-7})" + extra + "}";
}

void expect_error(const std::string& text, std::initializer_list<std::string> words) {
  try {
    (void)parse_north_inputs(text);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& w : words) EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
  }
}

TEST(NorthInputJson, ReadsTheTable3Example) {
  const NorthInputs in = read_north_inputs(kExample);
  EXPECT_EQ(in.scale_sign, 1);
  EXPECT_EQ(in.at(InputId::w1).value, 0.01384753);
  EXPECT_EQ(in.at(InputId::w1).sigma, 13e-8);
  EXPECT_EQ(in.at(InputId::u2).value, 0.58512);
  EXPECT_EQ(in.at(InputId::latitude_deg).value, 50.92);
  EXPECT_EQ(in.at(InputId::latitude_deg).sigma, 0.0);
  EXPECT_FALSE(in.has(InputId::one_plus_kt_kk));
}

TEST(NorthInputJson, WriterRoundTrips) {
  const NorthInputs in = read_north_inputs(kExample);
  const auto text = north_inputs_to_json(in, {{"station", "P1"}}).dump();
  const NorthInputs again = parse_north_inputs(text);
  EXPECT_EQ(again.scale_sign, in.scale_sign);
  for (std::size_t i = 0; i < core::north::kInputCount; ++i) {
    ASSERT_EQ(again.quantities[i].has_value(), in.quantities[i].has_value());
    if (!in.quantities[i]) continue;
    EXPECT_EQ(again.quantities[i]->value, in.quantities[i]->value);
    EXPECT_EQ(again.quantities[i]->sigma, in.quantities[i]->sigma);
  }
}

TEST(NorthInputJson, LatitudeAndScaleSignForms) {
  NorthInputs in = parse_north_inputs(R"({"latitude_deg": {"value": -33.9, "sigma": 0.01}, "scale_sign": -1.0})");
  EXPECT_EQ(in.at(InputId::latitude_deg).sigma, 0.01);
  EXPECT_EQ(in.scale_sign, -1);
  in = parse_north_inputs(R"({"scale_sign": {"value": 1, "sigma": 0}})");
  EXPECT_EQ(in.scale_sign, 1);
  expect_error(R"({"scale_sign": "+1"})", {"scale_sign", "+1", "-1"});
  expect_error(R"({"scale_sign": 0})", {"scale_sign"});
  expect_error(R"({"scale_sign": 0.5})", {"scale_sign"});
  expect_error(R"({"scale_sign": {"value": 1, "sigma": 0.1}})", {"scale_sign.sigma"});
  expect_error(R"({"latitude_deg": "50.92"})", {"latitude_deg", "object"});
}

TEST(NorthInputJson, MetaIsFreeForm) {
  EXPECT_NO_THROW((void)parse_north_inputs(minimal(R"(, "meta": {"station": "P1", "runs": [1, 2]})")));
}

TEST(NorthInputJson, UnknownKeysAreRejectedWithASuggestion) {
  expect_error(minimal(R"(, "w3": {"value": 1, "sigma": 0})"), {"unknown key 'w3'"});
  expect_error(minimal(R"(, "W1K": {"value": 1, "sigma": 0})"), {"unknown key 'W1K'", "did you mean 'w1k'"});
  expect_error(minimal(R"(, "alpha_S1": {"value": 1, "sigma": 0})"), {"'alpha_S1'", "'alpha_s1'"});
  expect_error(minimal(R"(, "latitude": 50.9)"), {"'latitude'", "'latitude_deg'"});
  expect_error(minimal(R"(, "u": {"value": 0.08, "sigma": 1e-4, "unit": "incr"})"), {"u.unit"});
}

TEST(NorthInputJson, WrongTypesNameTheKey) {
  expect_error(minimal(R"(, "w2": 9.63)"), {"w2 must be an object", "value", "sigma"});
  expect_error(minimal(R"(, "w2": [9.63, 1e-7])"), {"w2 must be an object"});
  expect_error(minimal(R"(, "w2": null)"), {"w2 must be an object"});
  expect_error(minimal(R"(, "w2": {"value": "9.63", "sigma": 1e-7})"), {"w2.value must be a number"});
  expect_error(minimal(R"(, "w2": {"value": 9.63, "sigma": true})"), {"w2.sigma must be a number"});
  expect_error(minimal(R"(, "w2": {"value": "NaN", "sigma": 1e-7})"), {"w2.value must be a number"});
  expect_error("[1, 2]", {"JSON object"});
  expect_error("42", {"JSON object"});
}

TEST(NorthInputJson, MissingPartsOfAQuantity) {
  expect_error(minimal(R"(, "w2": {"value": 9.63})"), {"w2.sigma is missing", "0 for an exact value"});
  expect_error(minimal(R"(, "w2": {"sigma": 1e-7})"), {"w2.value is missing"});
  expect_error(minimal(R"(, "w2": {})"), {"w2.value is missing"});
}

TEST(NorthInputJson, DuplicateKeys) {
  expect_error(minimal(R"(, "w1": {"value": 0.0139, "sigma": 1.3e-7})"), {"duplicate key 'w1'"});
  expect_error(minimal(R"(, "w2": {"value": 9.63, "sigma": 1e-7, "sigma": 2e-7})"), {"duplicate key 'w2.sigma'"});
}

TEST(NorthInputJson, NotJson) {
  expect_error(minimal(R"(, "w2": {"value": NaN, "sigma": 1e-7})"), {"not valid JSON", "line 1"});
  expect_error(minimal(R"(, "w2": {"value": Infinity, "sigma": 1e-7})"), {"not valid JSON"});
  expect_error(minimal(R"(, "w2": {"value": 1e999, "sigma": 1e-7})"), {"not valid JSON", "1e999"});
  expect_error("", {"not valid JSON"});
  expect_error(R"({"w1": {"value": 1, "sigma": 0},})", {"not valid JSON"});
}

TEST(NorthInputJson, UnreadableFiles) {
  const auto dir = std::filesystem::temp_directory_path() / ("gyrod-north-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  EXPECT_THROW((void)read_north_inputs(dir / "no-such-file.json"), SystemError);
  try {
    (void)read_north_inputs(dir / "no-such-file.json");
  } catch (const SystemError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-file.json"), std::string::npos) << e.what();
    EXPECT_EQ(e.error_number(), ENOENT);
  }
  EXPECT_THROW((void)read_north_inputs(dir), SystemError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gyrod::tools::gyroctl
