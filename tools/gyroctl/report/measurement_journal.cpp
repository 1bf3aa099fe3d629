#include "tools/gyroctl/report/measurement_journal.hpp"

#include <cmath>

#include "core/error.hpp"
#include "tools/gyroctl/record_fields.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {

using nlohmann::json;

// A META line's fields into the header (or summary): everything but its class and id.
void merge_metadata(json& into, const json& meta) {
  for (const auto& [key, value] : meta.items()) {
    if (key == "class" || key == "id") continue;
    into[key] = value;
  }
}

}  // namespace

MeasurementJournal parse_measurement_journal(std::string_view contents, const std::string& origin) {
  MeasurementJournal m;
  m.origin = origin;
  std::size_t begin = 0;
  while (begin < contents.size()) {
    const std::size_t newline = contents.find('\n', begin);
    if (newline == std::string_view::npos) {
      m.torn = true;
      break;
    }
    const std::string_view line = contents.substr(begin, newline - begin);
    json j = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) {
      if (m.lines == 0) throw InputError(origin + ": not a gyrod journal (its first line is not JSON)");
      m.torn = true;
      break;
    }
    const std::string cls = text(j, "class");
    if (m.lines == 0) {
      if (cls != "JOURNAL") {
        throw InputError(origin + ": not a gyrod journal (its first line is class \"" + cls +
                         "\", not \"JOURNAL\"; docs/journal.md)");
      }
      m.header = std::move(j);
      m.id = text(m.header, "id");
    } else if (cls == "SAMPLE") {
      JournalSample s;
      s.seq = static_cast<std::int64_t>(number(j, "seq").value_or(0));
      s.t_s = number(j, "t").value_or(std::nan(""));
      s.position_incr = number(j, "position");
      s.position_sigma_incr = number(j, "position_sigma");
      s.camera_shift_px = number(j, "camera_shift_px");
      if (!s.position_incr) {
        s.reason = text(j, "reason");
        if (s.reason.empty()) s.reason = "no reading";
      }
      m.samples.push_back(std::move(s));
    } else if (cls == "FIT") {
      const auto t = number(j, "t");
      if (t) m.fits.push_back({*t, std::move(j)});
    } else if (cls == "SUMMARY") {
      m.summary = std::move(j);
    } else {
      if (cls == "META") {
        merge_metadata(m.header, j);
        if (m.summary.is_object()) merge_metadata(m.summary, j);
      }
      m.events.push_back({cls, std::move(j)});
    }
    ++m.lines;
    begin = newline + 1;
    m.valid_bytes = begin;
  }
  if (m.lines == 0) throw InputError(origin + ": empty: not a gyrod journal");
  return m;
}

}  // namespace gyrod::tools::gyroctl::report
