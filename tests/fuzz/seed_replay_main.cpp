// Runs every registered harness over its seed corpus: fuzz_seed_replay CORPUS_DIR
// reads CORPUS_DIR/<harness>/* and prints how many inputs each took. Exit 1 if a
// harness has no seeds (a corpus went missing); a broken invariant aborts.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_target.hpp"

namespace gyrod::fuzz {

namespace {
std::map<std::string, Target>& registry() {
  static std::map<std::string, Target> targets;
  return targets;
}
}  // namespace

Registration::Registration(const char* name, Target target) {
  registry()[name] = target;
}

}  // namespace gyrod::fuzz

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc != 2) {
    std::cerr << "usage: fuzz_seed_replay CORPUS_DIR\n";
    return 2;
  }
  int failures = 0;
  for (const auto& [name, target] : gyrod::fuzz::registry()) {
    const fs::path dir = fs::path(argv[1]) / name;
    std::vector<fs::path> seeds;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      if (entry.is_regular_file()) seeds.push_back(entry.path());
    }
    std::sort(seeds.begin(), seeds.end());
    if (seeds.empty()) {
      std::cerr << name << ": no seeds in " << dir << '\n';
      ++failures;
      continue;
    }
    for (const auto& seed : seeds) {
      std::ifstream in(seed, std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      (void)target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    }
    std::cout << name << ": " << seeds.size() << " seeds replayed\n";
  }
  return failures == 0 ? 0 : 1;
}
