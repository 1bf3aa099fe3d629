#include "tools/gyroctl/results_table.hpp"

#include <algorithm>
#include <array>
#include <optional>
#include <vector>

#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using nlohmann::json;

std::size_t width_of(const std::string& s) {
  return static_cast<std::size_t>(
      std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

}  // namespace

std::array<std::string, kResultColumns> result_columns_header() {
  return {"id",          "kind",       "end",           "duration", "frames (lost)",
          "mean [incr]", "period [s]", "alpha_s [gon]", "z [gon]",  "note"};
}

std::array<std::string, kResultColumns> result_columns(const json& r) {
  std::array<std::string, kResultColumns> row;
  row[0] = text(r, "id");
  row[1] = text(r, "kind");
  row[2] = text(r, "end");
  row[3] = number(r, "t") ? duration_text(*number(r, "t")) : "-";
  row[4] = fixed(number(r, "frames").value_or(0), 0) + " (" + fixed(number(r, "frames_lost").value_or(0), 0) + ")";
  row[5] = number(r, "mean") ? value_sigma(*number(r, "mean"), number(r, "mean_sigma"), 5, true) : "-";
  const auto omega = number(r, "omega");
  row[6] = omega && *omega > 0 ? fixed(period_s(*omega), 2) : "-";
  row[7] = number(r, "alpha_s") ? fixed(*number(r, "alpha_s"), 5) : "-";
  row[8] = number(r, "z") ? fixed(*number(r, "z"), 5) : "-";
  row[9] = text(r, "note");
  return row;
}

std::string results_table(const json& results) {
  if (!results.is_array() || results.empty()) {
    return "no finished measurements yet (gyroctl start KIND, then gyroctl stop)\n";
  }
  constexpr std::size_t kColumns = kResultColumns;
  std::vector<std::array<std::string, kColumns>> rows;
  rows.push_back(result_columns_header());
  for (const json& r : results) rows.push_back(result_columns(r));
  std::array<std::size_t, kColumns> widths{};
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < kColumns; ++c) widths[c] = std::max(widths[c], width_of(row[c]));
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < kColumns; ++c) {
      line += row[c];
      if (c + 1 < kColumns) line += std::string(widths[c] - width_of(row[c]) + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + "\n";
  }
  return out;
}

}  // namespace gyrod::tools::gyroctl
