#include "tools/gyroctl/report/journal_source.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "tools/gyroctl/gyrod_client.hpp"
#include "tools/gyroctl/record_fields.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kExtension = ".ndjson";

bool is_journal_directory(const fs::path& dir) {
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().extension() == kExtension) return true;
  }
  return false;
}

class DirectorySource final : public JournalSource {
 public:
  explicit DirectorySource(fs::path directory) : directory_(std::move(directory)) {}

  MeasurementJournal load(const std::string& id) override {
    fs::path path;
    std::error_code error;
    if (id.find('/') != std::string::npos || fs::path(id).extension() == kExtension) {
      path = id;  // a file named directly
    } else {
      path = directory_ / (id + kExtension);
    }
    if (!fs::is_regular_file(path, error)) {
      throw InputError("no journal of " + id + " in " + directory_.string() + " (looked for " + path.string() +
                       "); the ids there: ls " + directory_.string());
    }
    return parse_measurement_journal(read_text_file(path.string()), path.string());
  }

  std::vector<std::string> last_ids(std::size_t count) override {
    std::vector<std::string> ids;
    std::error_code error;
    for (const auto& entry : fs::directory_iterator(directory_, error)) {
      if (entry.path().extension() == kExtension) ids.push_back(entry.path().stem().string());
    }
    // Ids begin with the UTC start time: sorted by name is oldest first.
    std::sort(ids.begin(), ids.end());
    if (ids.size() > count) ids.erase(ids.begin(), ids.end() - static_cast<std::ptrdiff_t>(count));
    return ids;
  }

  std::string description() const override { return "journal " + directory_.string(); }

 private:
  fs::path directory_;
};

class GyrodSource final : public JournalSource {
 public:
  explicit GyrodSource(GyrodClient& client) : client_(client) {}

  MeasurementJournal load(const std::string& id) override {
    std::string contents;
    std::uint64_t offset = 0;
    for (;;) {
      json part;
      try {
        part = client_.request({{"class", "JOURNAL"}, {"id", id}, {"offset", offset}}, "JOURNAL",
                               std::chrono::seconds(20));
      } catch (const GyrodError& e) {
        const std::string what = e.what();
        if (what.find("unknown class") != std::string::npos) {
          throw GyrodError(what + " (a gyrod older than protocol 1.2 cannot send its journal: copy " +
                           "journal.directory and use --journal DIR)");
        }
        if (what.find("no measurement with id") != std::string::npos) throw InputError(what);  // a bad id: exit 2
        throw;
      }
      contents += text(part, "data");
      const auto next = number(part, "next_offset");
      const auto size = number(part, "size");
      if (!next || !size || *next <= static_cast<double>(offset)) break;  // nothing more to read now
      offset = static_cast<std::uint64_t>(*next);
      if (offset >= static_cast<std::uint64_t>(*size)) break;
    }
    return parse_measurement_journal(contents, "gyrod at " + client_.path() + ", result " + id);
  }

  std::vector<std::string> last_ids(std::size_t count) override {
    const json reply = client_.request({{"class", "RESULTS"}, {"last", count}}, "RESULTS");
    std::vector<std::string> ids;
    for (const json& r : reply.at("results")) ids.push_back(text(r, "id"));
    return ids;
  }

  std::string description() const override {
    return "gyrod " + client_.version().value("release", std::string("?")) + " at " + client_.path();
  }

 private:
  GyrodClient& client_;
};

}  // namespace

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SystemError("cannot read " + path + ": " + std::strerror(errno), errno);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::unique_ptr<JournalSource> directory_source(const std::string& directory) {
  const fs::path dir(directory);
  std::error_code error;
  if (!fs::is_directory(dir, error)) {
    throw InputError("--journal " + directory +
                     ": not a directory; give gyrod's state directory (journal.directory, /var/lib/gyrod) or a "
                     "copy of it");
  }
  if (fs::is_directory(dir / "journal", error)) return std::make_unique<DirectorySource>(dir / "journal");
  if (is_journal_directory(dir)) return std::make_unique<DirectorySource>(dir);
  throw InputError("--journal " + directory + ": no journal there (neither " + (dir / "journal").string() +
                   " nor *.ndjson files); give gyrod's state directory (journal.directory) or a copy of it");
}

std::unique_ptr<JournalSource> gyrod_source(GyrodClient& client) {
  return std::make_unique<GyrodSource>(client);
}

}  // namespace gyrod::tools::gyroctl::report
