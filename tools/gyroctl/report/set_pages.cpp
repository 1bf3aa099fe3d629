#include "tools/gyroctl/report/set_pages.hpp"

#include <array>
#include <filesystem>

#include "core/north/north_model.hpp"
#include "tools/gyroctl/north_sources.hpp"
#include "tools/gyroctl/north_table.hpp"
#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/report/measurement_facts.hpp"
#include "tools/gyroctl/report/page_style.hpp"
#include "tools/gyroctl/report/plots.hpp"
#include "tools/gyroctl/report/table_drawing.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {

using core::north::InputId;
using core::north::OutputId;
using nlohmann::json;
using style::kMarginPt;

struct OutputLabel {
  OutputId id;
  const char* text;
  const char* unit;
  const char* symbol;  ///< for "s_W"
};

constexpr std::array kOutputs{
    OutputLabel{OutputId::one_plus_kt_kk, "1 + kT/kK", "1", "(1 + kT/kK)"},
    OutputLabel{OutputId::c_gon_per_incr, "C  scale factor", "gon/incr", "C"},
    OutputLabel{OutputId::c_star_gon_per_incr, "C* = (1 + kT/kK) C", "gon/incr", "C*"},
    OutputLabel{OutputId::dwe0_gon_per_incr, "dW_E^0 = (kT/kK) C cos(lat)", "gon/incr", "dW_E^0"},
    OutputLabel{OutputId::one_plus_kt_kk_torsion, "1 + kT/kK from torsion (33), cross-check", "1", "(1 + kT/kK)"},
    OutputLabel{OutputId::alpha_k_gon, "alpha_K  gyro north on the circle (15)", "gon", "alpha_K"},
    OutputLabel{OutputId::w_gon, "W = Z - alpha_K  gyro azimuth", "gon", "W"},
    OutputLabel{OutputId::e_gon, "E  instrument constant", "gon", "E"},
    OutputLabel{OutputId::azimuth_gon, "A = W + E  azimuth", "gon", "A"},
    OutputLabel{OutputId::grid_bearing_gon, "t = A - gamma  grid bearing", "gon", "t"},
};

std::string id_of(const SetReport& s, const std::string& role) {
  const json meta = s.set.value("meta", json::object());
  const json sources = meta.value("sources", json::object());
  return sources.is_object() ? text(sources, role.c_str()) : std::string();
}

std::string set_name(const SetReport& s) {
  return std::filesystem::path(s.file).stem().string();
}

std::vector<TableRow> output_rows(const SetReport& s) {
  std::vector<TableRow> rows;
  for (const OutputLabel& label : kOutputs) {
    const auto* o = s.result.find(label.id);
    if (o == nullptr) continue;
    rows.push_back({label.text, north_value_text(o->value, o->sigma), north_sigma_text(o->sigma),
                    o->monte_carlo ? north_sigma_text(o->monte_carlo->sigma) : "-", label.unit});
  }
  return rows;
}

// The budget of the surveyor's end result: t, else A, else W, else C.
std::pair<OutputLabel, const core::north::OutputEstimate*> budget_target(const SetReport& s) {
  for (const OutputId id :
       {OutputId::grid_bearing_gon, OutputId::azimuth_gon, OutputId::w_gon, OutputId::c_gon_per_incr}) {
    if (const auto* o = s.result.find(id)) {
      for (const OutputLabel& label : kOutputs) {
        if (label.id == id) return {label, o};
      }
    }
  }
  return {kOutputs[0], nullptr};
}

std::vector<TableRow> budget_rows(const SetReport& s, const core::north::OutputEstimate& o, const char* unit) {
  std::vector<TableRow> rows;
  for (const auto& c : o.budget) {
    const auto& q = s.inputs.at(c.input);
    char derivative[32];
    std::snprintf(derivative, sizeof derivative, "%+.4g", c.derivative);
    const std::string input_unit(core::north::input_unit(c.input));
    char sigma[32];
    std::snprintf(sigma, sizeof sigma, "%.2g", q.sigma);
    rows.push_back({std::string(core::north::input_name(c.input)),
                    north_value_text(q.value, q.sigma) + " ± " + sigma + (input_unit.empty() ? "" : " " + input_unit),
                    derivative, north_sigma_text(c.contribution) + " " + unit,
                    north_share_text(c.contribution, o.sigma)});
  }
  return rows;
}

std::vector<TableRow> input_rows(const SetReport& s) {
  std::vector<TableRow> rows;
  for (std::size_t i = 0; i < core::north::kInputCount; ++i) {
    const auto id = static_cast<InputId>(i);
    if (!s.inputs.has(id)) continue;
    const auto& q = s.inputs.at(id);
    char value[40];
    char sigma[40];
    std::snprintf(value, sizeof value, "%.12g", q.value);
    std::snprintf(sigma, sizeof sigma, "%.6g", q.sigma);
    const std::string role = role_of_input(id);
    std::string from = role.empty()
                           ? (id == InputId::latitude_deg ? "gyrod's config (site.latitude_deg)" : "entered")
                           : role + " " + (id_of(s, role).empty() ? "(no id in the set's meta)" : id_of(s, role));
    if (id == InputId::w1 || id == InputId::w2) {
      from = "gyro1 " + id_of(s, "gyro1") + ", gyro2 " + id_of(s, "gyro2") + " (weighted)";
    }
    rows.push_back(
        {std::string(core::north::input_name(id)), value, sigma, std::string(core::north::input_unit(id)), from});
  }
  if (s.inputs.scale_sign) {
    rows.push_back({"scale_sign", std::to_string(*s.inputs.scale_sign), "0", "", "gyrod's config (scale.sign)"});
  }
  return rows;
}

double measurement_lines(cairo_t* cr, double y, const SetReport& s) {
  constexpr double kThumbWidth = 110;
  constexpr double kThumbHeight = 44;
  for (const std::string& role : set_roles()) {
    const std::string id = id_of(s, role);
    const auto found = s.measurements.find(role);
    if (id.empty() && found == s.measurements.end()) continue;
    set_colour(cr, style::kInk);
    set_font(cr, Font::sans_bold, style::kTextPt);
    draw_text(cr, kMarginPt, y + 9, role);
    set_font(cr, Font::sans, style::kTextPt);
    draw_text(cr, kMarginPt + 52, y + 9, id.empty() ? "-" : id);
    const double text_x = kMarginPt + 52;
    if (found != s.measurements.end()) {
      const MeasurementReport& m = *found->second;
      const json& r = m.journal.result();
      std::string line = text(r, "kind") + ", " + text(r, "end");
      if (const auto t = number(r, "t")) line += ", " + duration_text(*t);
      line += "; " + state_words(text(r, "state"));
      draw_text(cr, text_x, y + 20, fit_text(cr, line, style::kContentWidthPt - kThumbWidth - 62));
      std::string line2;
      if (const auto mean = number(r, "mean")) {
        line2 += "mean " + value_sigma(*mean, number(r, "mean_sigma"), 5, true) + " incr";
      }
      if (const auto omega = number(r, "omega"); omega && *omega > 0) {
        line2 += "; period " + fixed(period_s(*omega), 2) + " s";
      }
      draw_text(cr, text_x, y + 31, fit_text(cr, line2, style::kContentWidthPt - kThumbWidth - 62));
      std::string line3;
      const auto join = [&line3](const std::string& piece) { line3 += (line3.empty() ? "" : "; ") + piece; };
      if (const auto a = number(r, "alpha_s")) join("alpha_s " + fixed(*a, 5) + " gon");
      if (const auto z = number(r, "z")) join("z " + fixed(*z, 5) + " gon");
      if (const auto w1k = number(r, "w1k")) join("w1k " + value_sigma(*w1k, number(r, "w1k_sigma"), 9) + " rad/s");
      if (!text(r, "note").empty()) join("note " + text(r, "note"));
      draw_text(cr, text_x, y + 42, fit_text(cr, line3, style::kContentWidthPt - kThumbWidth - 62));
      draw_thumbnail(cr, Rect{kMarginPt + style::kContentWidthPt - kThumbWidth, y, kThumbWidth, kThumbHeight},
                     m.analysis);
    } else {
      const auto why = s.missing.find(role);
      set_colour(cr, style::kAttention);
      draw_text(cr, text_x, y + 20,
                fit_text(cr, why == s.missing.end() ? "journal not found" : why->second, style::kContentWidthPt - 62));
      set_colour(cr, style::kInk);
    }
    y += kThumbHeight + 8;
  }
  return y;
}

}  // namespace

const std::vector<std::string>& set_roles() {
  static const std::vector<std::string> roles = {"tape_zero", "gyro1", "gyro2", "tracking", "azimuth"};
  return roles;
}

std::string role_of_input(InputId id) {
  switch (id) {
    case InputId::t_m:
    case InputId::w1t:
      return "tape_zero";
    case InputId::u1:
    case InputId::alpha_s1:
      return "gyro1";
    case InputId::u2:
    case InputId::alpha_s2:
      return "gyro2";
    case InputId::w1k:
    case InputId::w2k:
      return "tracking";
    case InputId::u:
    case InputId::alpha_s:
    case InputId::z:
      return "azimuth";
    default:
      return "";
  }
}

void add_set_pages(ReportDocument& document, std::shared_ptr<const SetReport> s) {
  const std::string name = set_name(*s);
  document.pages.push_back(
      {name + "-page-1", [s](cairo_t* cr, const PageContext& page) {
         const json meta = s->set.value("meta", json::object());
         std::string subtitle = "measurement set " + s->file;
         if (meta.is_object()) {
           if (!text(meta, "exported_utc").empty()) subtitle += ", exported " + text(meta, "exported_utc");
           if (!text(meta, "gyrod").empty()) subtitle += " by gyrod " + text(meta, "gyrod");
           if (!text(meta, "station").empty()) subtitle += "; station " + text(meta, "station");
         }
         const auto& lat = s->inputs.at(InputId::latitude_deg);
         subtitle += "; latitude " + north_value_text(lat.value, lat.sigma) + " deg, scale sign " +
                     (s->inputs.scale_sign ? std::to_string(*s->inputs.scale_sign) : "?");
         double y = draw_page_title(cr, "North determination  " + set_name(*s), subtitle);
         set_font(cr, Font::sans, style::kTextPt);
         y = draw_wrapped(
                 cr, kMarginPt, y, style::kContentWidthPt,
                 "1 + kT/kK: " + kt_kk_source_text(s->result.plan) + ".  C: " + c_source_text(s->result.plan) + ".",
                 style::kLineGapPt) +
             4;
         // The surveyor's answer first, large: W (and A, t when there).
         set_font(cr, Font::sans_bold, 11.5);
         for (const OutputLabel& label : kOutputs) {
           const bool answer = label.id == OutputId::w_gon || label.id == OutputId::azimuth_gon ||
                               label.id == OutputId::grid_bearing_gon;
           const auto* o = s->result.find(label.id);
           if (!answer || o == nullptr) continue;
           draw_text(cr, kMarginPt, y + 4,
                     std::string(label.text) + " = " + north_value_text(o->value, o->sigma) + " gon ± " +
                         north_sigma_text(o->sigma) + " gon");
           y += 16;
         }
         y += 6;
         y = draw_heading(cr, kMarginPt, y, "Results (first-order sigma; Monte Carlo cross-check)");
         y = draw_table(cr, kMarginPt, y, style::kContentWidthPt, {"result", "value", "sigma", "MC sigma", "unit"},
                        output_rows(*s), {false, true, true, true, false}) +
             8;
         const auto [label, target] = budget_target(*s);
         if (target != nullptr) {
           y = draw_heading(cr, kMarginPt, y,
                            std::string("Budget of s_") + label.symbol + " = " + north_sigma_text(target->sigma) + " " +
                                label.unit + ", largest first");
           y = draw_table(cr, kMarginPt, y, style::kContentWidthPt,
                          {"input", "value ± sigma", "derivative", "contribution", "share of s²"},
                          budget_rows(*s, *target, label.unit), {false, false, true, true, true}) +
               8;
         }
         y = draw_heading(cr, kMarginPt, y, "Inputs (the measurement-set file), to recompute");
         y = draw_table(cr, kMarginPt, y, style::kContentWidthPt, {"key", "value", "sigma", "unit", "from"},
                        input_rows(*s), {false, true, true, false, false}) +
             6;
         if (!s->result.notes.empty()) {
           y = draw_heading(cr, kMarginPt, y, "Notes");
           set_font(cr, Font::sans, style::kTextPt);
           for (const auto& n : s->result.notes) {
             if (y > style::kPageHeightPt - kMarginPt - 20) break;
             y = draw_wrapped(cr, kMarginPt, y, style::kContentWidthPt, "- " + n, style::kLineGapPt);
           }
         }
         draw_footer(cr, page);
       }});
  document.pages.push_back({name + "-page-2", [s](cairo_t* cr, const PageContext& page) {
                              double y = draw_page_title(cr, "North determination  " + set_name(*s) + " (continued)",
                                                         "the measurements the set came from (roles as gyroctl export "
                                                         "assigned them)");
                              y = draw_heading(cr, kMarginPt, y, "Measurements");
                              y = measurement_lines(cr, y, *s) + 6;
                              std::string ids;
                              for (const std::string& role : set_roles()) {
                                const std::string id = id_of(*s, role);
                                if (!id.empty()) ids += (ids.empty() ? "" : ", ") + id;
                              }
                              y = draw_heading(cr, kMarginPt, y, "Result ids used");
                              set_font(cr, Font::sans, style::kTextPt);
                              y = draw_wrapped(cr, kMarginPt, y, style::kContentWidthPt,
                                               ids.empty() ? "none named in the set's meta" : ids, style::kLineGapPt);
                              const json meta = s->set.value("meta", json::object());
                              if (meta.is_object() && !meta.empty()) {
                                y = draw_heading(cr, kMarginPt, y + 6, "The set's meta");
                                std::vector<KeyValue> rows;
                                for (const auto& [k, v] : meta.items()) rows.emplace_back(k, plain_text(v));
                                draw_key_values(cr, kMarginPt, y, style::kContentWidthPt, 90, rows);
                              }
                              draw_footer(cr, page);
                            }});
}

}  // namespace gyrod::tools::gyroctl::report
