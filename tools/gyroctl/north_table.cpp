#include "tools/gyroctl/north_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string_view>

#include "tools/gyroctl/north_sources.hpp"

namespace gyrod::tools::gyroctl {

using core::north::InputId;
using core::north::NorthInputs;
using core::north::NorthResult;
using core::north::OutputEstimate;
using core::north::OutputId;

namespace {

struct Label {
  OutputId id;
  std::string_view text;
  std::string_view unit;
  std::string_view equation;
};

constexpr std::array kConstants{
    Label{OutputId::one_plus_kt_kk, "1 + kT/kK", "", ""},
    Label{OutputId::kt_kk, "kT/kK  tape / gyro torque", "", ""},
    Label{OutputId::c_gon_per_incr, "C  scale factor", "gon/incr", "(38)"},
    Label{OutputId::c_star_gon_per_incr, "C* = (1 + kT/kK) C", "gon/incr", "(64)"},
    Label{OutputId::dwe0_gon_per_incr, "dW_E^0 = (kT/kK) C cos(lat)", "gon/incr", "(60)"},
    Label{OutputId::one_plus_kt_kk_torsion, "1 + kT/kK cross-check", "", "(33)"},
};
constexpr std::array kParameters{
    Label{OutputId::c1_per_s, "c1 = L_K / J_Y", "1/s", "(32)"},
    Label{OutputId::c2_per_s2, "c2 = G a / J_Y", "1/s^2", "(26),(27)"},
    Label{OutputId::c3_per_s, "c3 = L_K / J_Z", "1/s", "(30)"},
    Label{OutputId::c4_per_s2, "c4", "1/s^2", "(28),(33)"},
    Label{OutputId::c4t_per_s2, "c4T = kT / J_Z = w1t^2", "1/s^2", "(25)"},
};
constexpr std::array kDirections{
    Label{OutputId::alpha_k_gon, "alpha_K  gyro north on the circle", "gon", "(15)"},
    Label{OutputId::w_gon, "W = Z - alpha_K  gyro azimuth", "gon", ""},
    Label{OutputId::e_gon, "E  instrument constant", "gon", ""},
    Label{OutputId::azimuth_gon, "A = W + E  azimuth", "gon", ""},
    Label{OutputId::grid_bearing_gon, "t = A - gamma  grid bearing", "gon", ""},
};
constexpr std::array kTracking{
    Label{OutputId::alpha_k_tracking_gon, "alpha_K from tracking", "gon", "(15) on alpha_s_k, u_k"},
    Label{OutputId::alpha_k_difference_gon, "alpha_K (15) - alpha_K tracking", "gon", ""},
};

template <class... Args>
std::string format(const char* pattern, Args... args) {
  std::array<char, 256> buffer{};
  std::snprintf(buffer.data(), buffer.size(), pattern, args...);
  return buffer.data();
}

std::string unit_text(std::string_view unit) {
  return unit.empty() ? std::string("1") : std::string(unit);
}

// The equation a constant came from depends on the plan.
std::string equation_text(const NorthResult& result, const Label& label) {
  using core::north::CSource;
  using core::north::KtKkSource;
  const auto& plan = result.plan;
  switch (label.id) {
    case OutputId::one_plus_kt_kk:
    case OutputId::kt_kk:
      return plan.kt_kk == KtKkSource::tracking ? "(37)" : plan.kt_kk == KtKkSource::torsion ? "(33)" : "given";
    case OutputId::c_gon_per_incr:
      return plan.c == CSource::settings ? "(38)" : "given";
    case OutputId::c_star_gon_per_incr:
      return plan.c == CSource::settings ? "(24)" : "(64)";
    case OutputId::e_gon:
      return plan.e == core::north::ESource::entered ? "given" : "known line";
    case OutputId::alpha_k_difference_gon:
      if (const OutputEstimate* o = result.find(label.id); o != nullptr && o->sigma > 0.0) {
        return format("%+.2f sigma", o->value / o->sigma);
      }
      return "";
    default:
      return std::string(label.equation);
  }
}

void add_rows(std::string& out, const NorthResult& result, const auto& labels) {
  for (const Label& label : labels) {
    const OutputEstimate* o = result.find(label.id);
    if (o == nullptr) continue;
    const std::string mc = o->monte_carlo ? north_sigma_text(o->monte_carlo->sigma) : std::string("-");
    std::string row = format("  %-34s %-9s %16s  %9s  %9s  %s", std::string(label.text).c_str(),
                             unit_text(label.unit).c_str(), north_value_text(o->value, o->sigma).c_str(),
                             north_sigma_text(o->sigma).c_str(), mc.c_str(), equation_text(result, label).c_str());
    row.erase(row.find_last_not_of(' ') + 1);
    out += row + "\n";
  }
}

void add_budget(std::string& out, const NorthResult& result, const NorthInputs& inputs, const Label& label) {
  const OutputEstimate* o = result.find(label.id);
  if (o == nullptr) return;
  const std::string symbol(label.text.substr(0, label.text.find(' ')));
  out += "\nBudget of s_" + symbol + " = " + north_sigma_text(o->sigma) + " " + unit_text(label.unit) +
         ", largest first (share of s_" + symbol + "^2)\n";
  out += format("  %-24s %-30s %12s  %-18s %7s\n", "input", "value +- sigma", "derivative", "contribution", "share");
  for (const auto& c : o->budget) {
    const auto& q = inputs.at(c.input);
    const std::string_view unit = core::north::input_unit(c.input);
    const std::string given = north_value_text(q.value, q.sigma) + " +- " + format("%.2g", q.sigma) +
                              (unit.empty() ? "" : " ") + std::string(unit);
    out += format("  %-24s %-30s %+12.4g  %9.2e %-8s %7s\n", std::string(core::north::input_name(c.input)).c_str(),
                  given.c_str(), c.derivative, c.contribution, unit_text(label.unit).c_str(),
                  north_share_text(c.contribution, o->sigma).c_str());
  }
}

}  // namespace

// Enough decimals that the last digit is about a hundredth of the sigma.
std::string north_value_text(double value, double sigma) {
  if (!(sigma > 0.0)) return format("%.10g", value);
  const int decimals = std::clamp(2 - static_cast<int>(std::floor(std::log10(sigma))), 0, 12);
  return format("%.*f", decimals, value);
}

std::string north_sigma_text(double sigma) {
  return format("%.2e", sigma);
}

std::string north_share_text(double contribution, double sigma) {
  if (!(sigma > 0.0)) return "-";
  const double share = 100.0 * contribution * contribution / (sigma * sigma);
  if (share == 0.0) return "0 %";
  return share < 0.1 ? std::string("<0.1 %") : format("%.1f %%", share);
}

std::string north_result_table(const NorthResult& result, const NorthInputs& inputs) {
  std::string out;
  const auto& lat = inputs.at(InputId::latitude_deg);
  out +=
      format("latitude %s deg, scale sign %+d\n", north_value_text(lat.value, lat.sigma).c_str(), *inputs.scale_sign);
  out += "1 + kT/kK: " + kt_kk_source_text(result.plan) + "\n";
  out += "C:         " + c_source_text(result.plan) + "\n";
  if (const auto text = parameter_set_source_text(result.plan); !text.empty()) out += "c1..c4:    " + text + "\n";
  if (const auto text = e_source_text(result.plan); !text.empty()) out += "E:         " + text + "\n";
  const std::string mc_head = result.monte_carlo_samples > 0 ? "MC sigma" : "";
  out += format("\n  %-34s %-9s %16s  %9s  %9s  %s\n", "Calibration constants", "unit", "value", "sigma",
                mc_head.c_str(), "eq.");
  add_rows(out, result, kConstants);
  if (result.find(OutputId::c1_per_s) != nullptr) {
    out += "\n  Parameter set\n";
    add_rows(out, result, kParameters);
  }
  if (result.find(OutputId::alpha_k_gon) != nullptr) {
    out += "\n  Gyro north and azimuth\n";
    add_rows(out, result, kDirections);
  }
  if (result.find(OutputId::alpha_k_tracking_gon) != nullptr) {
    out += "\n  Tracking north (the circle readings' mean; independent of the azimuth measurement)\n";
    add_rows(out, result, kTracking);
  }

  if (result.find(OutputId::w_gon) != nullptr) {
    add_budget(out, result, inputs, kDirections[1]);
    // The surveyor's end result, when there is one beyond W.
    for (const Label& label : {kDirections[4], kDirections[3]}) {
      if (result.find(label.id) != nullptr) {
        add_budget(out, result, inputs, label);
        break;
      }
    }
  } else if (result.plan.c == core::north::CSource::settings) {
    add_budget(out, result, inputs, kConstants[2]);
  }

  if (result.monte_carlo_samples > 0) {
    out += format("\nMonte Carlo cross-check: %zu samples, seed %llu", result.monte_carlo_samples,
                  static_cast<unsigned long long>(result.monte_carlo_options.seed));
    if (result.monte_carlo_rejected > 0) out += format(" (%zu rejected)", result.monte_carlo_rejected);
    out += "\n";
  }
  if (!result.notes.empty()) {
    out += "\nNotes\n";
    for (const auto& n : result.notes) out += "  - " + n + "\n";
  }
  return out;
}

}  // namespace gyrod::tools::gyroctl
