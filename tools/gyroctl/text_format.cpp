#include "tools/gyroctl/text_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <nlohmann/json.hpp>

namespace gyrod::tools::gyroctl {

std::string fixed(double x, int decimals, bool plus) {
  if (!std::isfinite(x)) return "-";
  char text[64];
  std::snprintf(text, sizeof text, plus ? "%+.*f" : "%.*f", std::clamp(decimals, 0, 15), x);
  return text;
}

int decimals_for_sigma(double sigma) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) return 4;
  // Two significant digits of sigma: 0.00021 -> 5 decimals, 1.3 -> 1, 25 -> 0.
  return std::clamp(1 - static_cast<int>(std::floor(std::log10(sigma))), 0, 12);
}

std::string value_sigma(double value, std::optional<double> sigma, int fallback_decimals, bool plus) {
  if (!sigma) return fixed(value, fallback_decimals, plus);
  const int d = decimals_for_sigma(*sigma);
  if (*sigma > 0.0 && *sigma < 1e-12 * std::max(1.0, std::abs(value))) return fixed(value, 12, plus);
  if (d >= 9 || (std::abs(value) > 0 && std::abs(value) < 1e-3 && d > 6)) {
    char text[96];
    std::snprintf(text, sizeof text, plus ? "%+.*g ± %.2g" : "%.*g ± %.2g", 9, value, *sigma);
    return text;
  }
  return fixed(value, d, plus) + " ± " + fixed(*sigma, d);
}

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "-";
  if (seconds < 0) seconds = 0;
  char text[64];
  if (seconds < 10) {
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  } else if (seconds < 60) {
    std::snprintf(text, sizeof text, "%.0f s", std::floor(seconds));
  } else if (seconds < 3600) {
    const auto s = static_cast<long>(std::floor(seconds));
    std::snprintf(text, sizeof text, "%ld min %02ld s", s / 60, s % 60);
  } else {
    const auto m = static_cast<long>(std::floor(seconds / 60));
    std::snprintf(text, sizeof text, "%ld h %02ld min", m / 60, m % 60);
  }
  return text;
}

double period_s(double omega_rad_s) {
  return 2.0 * std::numbers::pi / omega_rad_s;
}

std::string state_words(std::string_view state) {
  if (state == "converged") return "converged: you may stop";
  if (state == "estimating") return "estimating: keep going";
  if (state == "acquiring") return "acquiring: not enough of the swing yet";
  if (state == "suspect") return "suspect: the fit does not describe the data";
  if (state == "idle") return "idle: no measurement running";
  return std::string(state);
}

std::string short_source(const std::string& source) {
  const auto open = source.find(" (");
  if (open == std::string::npos || source.back() != ')') return source;
  std::string out = source.substr(0, open);
  const nlohmann::json info =
      nlohmann::json::parse(source.substr(open + 2, source.size() - open - 3), nullptr, /*allow_exceptions=*/false);
  if (!info.is_object() || !info.contains("format") || !info.at("format").is_object()) return out;
  const nlohmann::json& f = info.at("format");
  if (f.contains("width") && f.contains("height") && f.at("width").is_number() && f.at("height").is_number()) {
    out += " " + std::to_string(f.at("width").get<long>()) + "x" + std::to_string(f.at("height").get<long>());
  }
  if (f.contains("pixelformat") && f.at("pixelformat").is_string()) {
    out += " " + f.at("pixelformat").get<std::string>();
  }
  if (f.contains("fps") && f.at("fps").is_number()) {
    char text[32];
    std::snprintf(text, sizeof text, " %g fps", f.at("fps").get<double>());
    out += text;
  }
  return out;
}

}  // namespace gyrod::tools::gyroctl
