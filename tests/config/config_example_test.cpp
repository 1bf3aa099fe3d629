// The example config file is the reference users copy: it must list every key the
// loader knows, in the right section, and its values must be exactly the defaults.
#include <fstream>
#include <map>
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

// std::regex is avoided: GCC 12 warns inside it under the sanitizers.
bool is_key_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

// "[section]" -> "section"; empty if the line is not a section header.
std::string header_of(const std::string& line) {
  if (line.size() < 3 || line.front() != '[' || line.back() != ']') return "";
  const std::string name = line.substr(1, line.size() - 2);
  for (const char c : name) {
    if (!is_key_char(c) && c != '.') return "";
  }
  return name;
}

// "key = ..." -> "key" (with commented = true also "# key = ..."); empty otherwise.
std::string key_of(const std::string& line, bool commented) {
  std::size_t at = 0;
  if (commented && line.rfind("# ", 0) == 0) at = 2;
  std::size_t end = at;
  while (end < line.size() && is_key_char(line[end])) ++end;
  if (end == at || line.compare(end, 3, " = ") != 0) return "";
  return line.substr(at, end - at);
}

// "section.key" for every line `key = ...` or `# key = ...` under a [section] header.
std::set<std::string> keys_in_example(const std::string& text) {
  std::set<std::string> keys;
  std::istringstream lines(text);
  std::string section;
  for (std::string line; std::getline(lines, line);) {
    if (const std::string h = header_of(line); !h.empty()) {
      section = h;
      keys.insert(section);
    } else if (const std::string k = key_of(line, true); !k.empty()) {
      keys.insert(section.empty() ? k : section + "." + k);
    }
  }
  return keys;
}

// ... but one: the installed example films the first camera (the simulator only when
// asked), with autostart left to its default, which is off for a camera.
TEST(ConfigExample, ValuesAreTheDefaultsButTheFirstCamera) {
  Config example = load_config_file(kExample);
  EXPECT_EQ(example.source.kind, SourceConfig::Kind::v4l2);
  EXPECT_EQ(example.source.path, "auto");
  EXPECT_FALSE(example.measurement.autostart_for(example.source.kind));
  example.source.kind = Config{}.source.kind;
  example.source.path = Config{}.source.path;
  EXPECT_EQ(example, Config{});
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
  std::istringstream lines(read_example());
  std::string text;
  for (std::string line; std::getline(lines, line);) {
    if (!key_of(line, true).empty() && key_of(line, false).empty()) line = line.substr(2);  // uncomment
    if (line.rfind("chip = \"\"", 0) == 0) line = "chip = \"gpiochip0\"";
    if (line.rfind("uri = ", 0) == 0) line = "uri = \"sim\"";  // source.faults is for sim and replay only
    text += line + "\n";
  }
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
  std::istringstream lines(text);
  std::vector<std::string> all;
  for (std::string line; std::getline(lines, line);) all.push_back(line);
  std::string section;
  int checked = 0;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (const std::string h = header_of(all[i]); !h.empty()) section = h;
    const std::string name = key_of(all[i], false);
    if (name.empty()) continue;
    const std::string key = section + "." + name;
    auto mutated = all;
    mutated[i] = name + " = { wrong = 1 }";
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
