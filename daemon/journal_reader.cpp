#include "daemon/journal_reader.hpp"

#include <cerrno>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "daemon/journal_format.hpp"
#include "daemon/measurement_annotation.hpp"
#include "daemon/record_reader.hpp"

namespace gyrod::daemon {

namespace {

using nlohmann::json;

std::optional<double> number(const json& j, const char* name) {
  const auto it = j.find(name);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

// Applies one line; false if it is not a journal line we can trust.
bool apply(JournalContents& c, const json& j, bool with_samples) {
  if (!j.is_object() || !j.contains("class") || !j.at("class").is_string()) return false;
  const std::string& cls = j.at("class").get_ref<const std::string&>();
  if (!c.info) {
    // The first line must be the header.
    if (cls != "JOURNAL" || j.value("format", 0) != journal::kFormatVersion) return false;
    c.info = info_from_json(j);
    c.info->readings_fit = readings_fit_of(*c.info);
    return true;
  }
  if (cls == "SAMPLE") {
    if (!j.contains("seq") || !j.at("seq").is_number_integer()) return false;
    JournalSample s{j.at("seq").get<std::int64_t>(), number(j, "t"), number(j, "position"), number(j, "position_px")};
    ++c.samples;
    if (!c.first_sample) c.first_sample = s;
    c.last_sample = s;
    if (with_samples) c.sample_list.push_back(s);
  } else if (cls == "FIT") {
    c.last_fit = fit_fields_from_json(j);
  } else if (cls == "META") {
    annotate(*c.info, metadata_from_json(j));
    ++c.annotations;
  } else if (cls == "RECOVERED") {
    c.recovered = true;
  } else if (cls == "SUMMARY") {
    c.summary = summary_from_json(j);
  }
  // Unknown classes from a newer gyrod are skipped, not fatal.
  return true;
}

// One line: applied if it is a valid record; false if not.
bool apply_line(JournalContents& c, std::string_view line, bool with_samples) {
  const json j = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return false;
  try {
    return apply(c, j, with_samples);
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace

JournalContents read_journal_file(const std::string& path, bool with_samples) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SystemError("reading journal " + path, errno);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string data = text.str();
  JournalContents c;
  c.file_bytes = data.size();
  std::size_t begin = 0;
  std::int64_t damaged_since_good = 0;
  while (begin < data.size()) {
    const std::size_t newline = data.find('\n', begin);
    if (newline == std::string::npos) break;  // torn last line
    const std::string_view line(data.data() + begin, newline - begin);
    begin = newline + 1;
    const bool header_known = c.info.has_value();
    if (!apply_line(c, line, with_samples)) {
      if (!header_known) break;  // no header: nothing here can be trusted
      ++damaged_since_good;
      // A torn record with the next one glued to it: that one is still whole.
      const std::size_t glued = line.rfind(R"({"class":")");
      if (glued == std::string_view::npos || glued == 0 || !apply_line(c, line.substr(glued), with_samples)) continue;
    }
    c.damaged_lines += damaged_since_good;
    damaged_since_good = 0;
    c.valid_bytes = begin;
  }
  // META lines may follow the summary (a result annotated later): they count.
  if (c.summary) {
    c.summary->info.metadata = c.info->metadata;
    c.summary->info.readings_fit = c.info->readings_fit;
  }
  return c;
}

}  // namespace gyrod::daemon
