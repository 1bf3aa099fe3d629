// The example config file is the reference users copy: it must list every key the
// loader knows, in the right section, and its values must be exactly the defaults.
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "config/config_loader.hpp"
#include "core/error.hpp"

namespace gyrod::config {
namespace {

const std::string kExample = std::string(GYROD_SOURCE_DIR) + "/config/gyrod.toml";

std::string read_example() {
  std::ifstream in(kExample);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// "section.key" for every line `key = ...` or `# key = ...` under a [section] header.
std::set<std::string> keys_in_example(const std::string& text) {
  static const std::regex header(R"(^\[([a-z_.]+)\]\s*$)");
  static const std::regex key_line(R"(^(# )?([a-z_0-9]+) = .*$)");
  std::set<std::string> keys;
  std::istringstream lines(text);
  std::string section;
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_match(line, m, header)) {
      section = m[1];
      keys.insert(section);
    } else if (std::regex_match(line, m, key_line)) {
      keys.insert(section.empty() ? std::string(m[2]) : section + "." + std::string(m[2]));
    }
  }
  return keys;
}

TEST(ConfigExample, ValuesAreTheDefaults) {
  EXPECT_EQ(load_config_file(kExample), Config{});
}

TEST(ConfigExample, ListsEveryKnownKey) {
  const auto listed = keys_in_example(read_example());
  const auto known = known_keys();
  ASSERT_GT(known.size(), 40u);
  for (const auto& key : known) EXPECT_TRUE(listed.count(key)) << "config/gyrod.toml does not list " << key;
  for (const auto& key : listed) {
    const bool is_section = std::any_of(known.begin(), known.end(), [&key](const std::string& k) {
      return k.compare(0, key.size() + 1, key + ".") == 0;
    });
    EXPECT_TRUE(is_section || std::find(known.begin(), known.end(), key) != known.end())
        << "config/gyrod.toml lists " << key << ", which the loader does not know";
  }
}

TEST(ConfigExample, TheReferenceDocumentsEveryKey) {
  std::ifstream in(std::string(GYROD_SOURCE_DIR) + "/docs/config.md");
  std::ostringstream text;
  text << in.rdbuf();
  ASSERT_FALSE(text.str().empty());
  for (const auto& key : known_keys()) {
    EXPECT_NE(text.str().find("`" + key + "`"), std::string::npos) << "docs/config.md does not document " << key;
  }
}

TEST(ConfigExample, UncommentingEveryOptionalKeyStillLoads) {
  // The commented-out keys are examples a user uncomments: they must be valid as shown.
  std::string text = std::regex_replace(read_example(), std::regex(R"((^|\n)# ([a-z_0-9]+ = ))"), "$1$2");
  text = std::regex_replace(text, std::regex(R"(\nchip = "")"), "\nchip = \"gpiochip0\"");
  const Config c = parse_config(text, "uncommented.toml");
  EXPECT_TRUE(c.fit.gyro.omega_rad_s.has_value());
  EXPECT_TRUE(c.fit.tracking.damping_per_s.has_value());
  EXPECT_TRUE(c.camera.gain.has_value());
  EXPECT_TRUE(c.site.latitude_deg.has_value());
  EXPECT_EQ(c.measurement.autostart, true);
  EXPECT_EQ(c.leds.fault, 23u);
}

// Replacing any value of the example by one of the wrong type is rejected with the
// key's line and dotted name: every key is type-checked.
TEST(ConfigExample, EveryKeyIsTypeChecked) {
  const std::string text = read_example();
  static const std::regex header(R"(^\[([a-z_.]+)\]\s*$)");
  static const std::regex key_line(R"(^([a-z_0-9]+) = .*$)");
  std::istringstream lines(text);
  std::vector<std::string> all;
  for (std::string line; std::getline(lines, line);) all.push_back(line);
  std::string section;
  int checked = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    std::smatch m;
    if (std::regex_match(all[i], m, header)) section = m[1];
    if (!std::regex_match(all[i], m, key_line)) continue;
    const std::string key = section + "." + std::string(m[1]);
    auto mutated = all;
    mutated[i] = std::string(m[1]) + " = { wrong = 1 }";
    std::string joined;
    for (const auto& l : mutated) joined += l + "\n";
    try {
      (void)parse_config(joined, "typed.toml");
      ADD_FAILURE() << key << " accepted an inline table";
    } catch (const InputError& e) {
      const std::string where = "typed.toml:" + std::to_string(i + 1) + ":";
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
    ++checked;
  }
  EXPECT_GT(checked, 35);
}

}  // namespace
}  // namespace gyrod::config
