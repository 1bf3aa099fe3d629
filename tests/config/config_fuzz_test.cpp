// Random mutations of the example config file: the loader either accepts the result or
// throws an InputError that names the file (and a position for syntax errors); it never
// crashes and never throws anything else. Deterministic seeds, so a failure reproduces.
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "config/config_loader.hpp"
#include "core/error.hpp"

namespace gyrod::config {
namespace {

std::string example_text() {
  std::ifstream in(std::string(GYROD_SOURCE_DIR) + "/config/gyrod.toml");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string mutate(std::string text, std::mt19937_64& rng) {
  static constexpr std::string_view kAlphabet = "[]{}=\"'#.,\n\t 0123456789-+e_xo:truefalsinf\\\x7f\xc3\xa9\x00";
  auto pick = [&rng](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  const int edits = 1 + static_cast<int>(pick(4));
  for (int e = 0; e < edits && !text.empty(); ++e) {
    const std::size_t at = pick(text.size());
    switch (pick(6)) {
      case 0:  // replace a byte by anything
        text[at] = static_cast<char>(pick(256));
        break;
      case 1:  // replace a byte by TOML punctuation
        text[at] = kAlphabet[pick(kAlphabet.size())];
        break;
      case 2:  // delete a run
        text.erase(at, 1 + pick(40));
        break;
      case 3:  // insert punctuation
        text.insert(at, 1 + pick(3), kAlphabet[pick(kAlphabet.size())]);
        break;
      case 4: {  // duplicate a line elsewhere (duplicate keys, sections)
        const std::size_t begin = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
        const std::size_t end = text.find('\n', at);
        const std::string line = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin + 1);
        text.insert(pick(text.size()), line);
        break;
      }
      default:  // truncate
        text.resize(at);
        break;
    }
  }
  return text;
}

TEST(ConfigFuzz, MutationsAreAcceptedOrRejectedCleanly) {
  const std::string example = example_text();
  ASSERT_FALSE(example.empty());
  int accepted = 0;
  int rejected = 0;
  for (std::uint64_t seed = 1; seed <= 4000; ++seed) {
    std::mt19937_64 rng(seed);
    const std::string text = mutate(example, rng);
    try {
      (void)parse_config(text, "fuzz.toml");
      ++accepted;
    } catch (const InputError& e) {
      const std::string what = e.what();
      ASSERT_EQ(what.rfind("fuzz.toml", 0), 0u) << "seed " << seed << ": " << what;
      if (what.find("TOML syntax error") != std::string::npos) {
        ASSERT_EQ(what.rfind("fuzz.toml:", 0), 0u) << "seed " << seed << ": syntax error without a position: " << what;
      }
      ++rejected;
    }
  }
  // Both outcomes must occur, or the mutations are not exercising the loader.
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 1000);
  std::cout << "config fuzz: " << accepted << " accepted, " << rejected << " rejected\n";
}

}  // namespace
}  // namespace gyrod::config
