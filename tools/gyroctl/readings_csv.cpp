#include "tools/gyroctl/readings_csv.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace gyrod::tools::gyroctl {

namespace {

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool to_number(std::string_view text, double& out) {
  text = trimmed(text);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  return error == std::errc() && end == text.data() + text.size() && !text.empty();
}

}  // namespace

std::vector<core::fit::CircleReading> parse_readings_csv(std::string_view text, std::string_view name) {
  std::vector<core::fit::CircleReading> out;
  bool header = false;
  std::size_t line_number = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = trimmed(text.substr(0, end));
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++line_number;
    if (line.empty() || line.front() == '#') continue;
    const std::string where = std::string(name) + ":" + std::to_string(line_number) + ": ";
    if (!header) {
      if (line != "t_s,hz_gon") {
        throw InputError(where +
                         "the first line must be the header t_s,hz_gon (time in s since the measurement's "
                         "start, circle reading in gon), not \"" +
                         std::string(line) + "\"");
      }
      header = true;
      continue;
    }
    const std::size_t comma = line.find(',');
    double t_s = 0.0;
    double hz_gon = 0.0;
    if (comma == std::string_view::npos || !to_number(line.substr(0, comma), t_s) ||
        !to_number(line.substr(comma + 1), hz_gon)) {
      throw InputError(where + "expected two numbers t_s,hz_gon (e.g. 35.9,308.9911), not \"" + std::string(line) +
                       "\"");
    }
    if (!(hz_gon >= 0.0 && hz_gon < 400.0)) {
      throw InputError(where + "hz_gon " + std::string(trimmed(line.substr(comma + 1))) +
                       " is not a circle reading in [0, 400) gon");
    }
    if (!out.empty() && !(t_s > out.back().t_s)) {
      throw InputError(where + "t_s must increase from line to line (readings in the order they were taken)");
    }
    out.push_back({t_s, hz_gon});
  }
  if (!header) throw InputError(std::string(name) + ": empty; a readings file starts with the header t_s,hz_gon");
  return out;
}

std::vector<core::fit::CircleReading> read_readings_csv(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError("cannot read the readings file " + file.string() + "; check the path");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_readings_csv(text.str(), file.string());
}

}  // namespace gyrod::tools::gyroctl
