#include "tools/gyroctl/report/measurement_facts.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "tools/gyroctl/measurement_text.hpp"
#include "tools/gyroctl/record_fields.hpp"
#include "tools/gyroctl/text_format.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {

using nlohmann::json;

// Fields the pages show in their own rows (anything else goes to "other fields").
const std::set<std::string> kShown = {"class",
                                      "id",
                                      "kind",
                                      "started",
                                      "ended",
                                      "end",
                                      "t",
                                      "frames",
                                      "frames_lost",
                                      "mean",
                                      "mean_sigma",
                                      "omega",
                                      "omega_sigma",
                                      "amplitude",
                                      "amplitude_sigma",
                                      "damping",
                                      "damping_sigma",
                                      "drift",
                                      "drift_sigma",
                                      "omega2",
                                      "omega2_sigma",
                                      "residual_rms",
                                      "time_to_target",
                                      "state",
                                      "reason",
                                      "criterion",
                                      "mean_sigma_stat",
                                      "mean_sigma_sys",
                                      "camera_shift_px",
                                      "alpha_s",
                                      "alpha_s_sigma",
                                      "z",
                                      "z_sigma",
                                      "w1k",
                                      "w1k_sigma",
                                      "note",
                                      "notes",
                                      "station",
                                      "instrument",
                                      "operator",
                                      "readings",
                                      "source",
                                      "scale",
                                      "pointer",
                                      "release",
                                      "format",
                                      "latitude_deg",
                                      "target_sigma_incr",
                                      "tag",
                                      "seq",
                                      "position",
                                      "position_px",
                                      "measurement",
                                      "residual_chi2",
                                      "sigma_inflation",
                                      "rejected_recent",
                                      "likely_kind",
                                      "state_reason",
                                      "camera",
                                      "reading_sigma_gon"};

std::string with_sigma(const json& r, const char* key, const char* sigma_key, int decimals, bool plus = false) {
  const auto v = number(r, key);
  if (!v) return {};
  return value_sigma(*v, number(r, sigma_key), decimals, plus);
}

void add(std::vector<TableRow>& rows, const std::string& name, const std::string& value, const std::string& unit) {
  if (!value.empty()) rows.push_back({name, value, unit});
}

void add(std::vector<KeyValue>& rows, const std::string& key, const std::string& value) {
  if (!value.empty()) rows.emplace_back(key, value);
}

std::string count_text(std::int64_t n) {
  return std::to_string(n);
}

std::string percent(std::int64_t part, std::int64_t whole) {
  if (whole <= 0) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.2f %%", 100.0 * static_cast<double>(part) / static_cast<double>(whole));
  return text;
}

}  // namespace

std::string plain_text(const json& value) {
  if (value.is_string()) return value.get<std::string>();
  if (value.is_object()) {
    std::string out;
    for (const auto& [k, v] : value.items()) out += (out.empty() ? "" : ", ") + k + " " + plain_text(v);
    return out;
  }
  if (value.is_array()) {
    std::string out;
    for (const auto& v : value) out += (out.empty() ? "" : "; ") + plain_text(v);
    return out;
  }
  return value.dump();
}

std::string measurement_title(const MeasurementJournal& j) {
  const std::string kind = text(j.result(), "kind");
  return (kind.empty() ? std::string("Measurement") : kind + " measurement") + "  " + j.id;
}

std::string measurement_subtitle(const MeasurementJournal& j) {
  const json& r = j.result();
  std::string out = "started " + text(r, "started");
  if (!text(r, "ended").empty()) out += ", ended " + text(r, "ended");
  if (const auto t = number(r, "t")) out += ", " + duration_text(*t);
  if (!text(r, "end").empty()) out += " (" + text(r, "end") + ")";
  if (!j.summary.is_object()) out += ", not ended: no SUMMARY in the journal yet";
  const std::string station = text(r, "station");
  if (!station.empty()) out += "; station " + station;
  return out;
}

std::vector<TableRow> parameter_rows(const MeasurementJournal& j, const MeasurementAnalysis& a) {
  const json& r = j.result();
  std::vector<TableRow> rows;
  add(rows, "b  mean position", with_sigma(r, "mean", "mean_sigma", 5, true), "incr");
  add(rows, "   sigma of b: statistical", number(r, "mean_sigma_stat") ? fixed(*number(r, "mean_sigma_stat"), 6) : "",
      "incr");
  add(rows, "   sigma of b: systematic", number(r, "mean_sigma_sys") ? fixed(*number(r, "mean_sigma_sys"), 6) : "",
      "incr");
  add(rows, "ω  angular frequency", with_sigma(r, "omega", "omega_sigma", 7), "rad/s");
  if (const auto omega = number(r, "omega"); omega && *omega > 0) {
    std::optional<double> sigma;
    if (const auto s = number(r, "omega_sigma")) sigma = period_s(*omega) * *s / *omega;
    add(rows, "T = 2π/ω  period", value_sigma(period_s(*omega), sigma, 2), "s");
  }
  add(rows, "A  amplitude", with_sigma(r, "amplitude", "amplitude_sigma", 5), "incr");
  add(rows, "λ  damping", with_sigma(r, "damping", "damping_sigma", 9, true), "1/s");
  add(rows, "d  drift", with_sigma(r, "drift", "drift_sigma", 8, true), "incr/s");
  add(rows, "ω2  overtone", with_sigma(r, "omega2", "omega2_sigma", 6), "rad/s");
  if (a.has_model && a.model.overtone.amplitude_incr != 0.0) {
    add(rows, "A2  overtone amplitude (refit)", fixed(std::abs(a.model.overtone.amplitude_incr), 5), "incr");
  }
  add(rows, "residual RMS", number(r, "residual_rms") ? fixed(*number(r, "residual_rms"), 5) : "", "incr");
  return rows;
}

std::vector<KeyValue> state_rows(const MeasurementJournal& j, const MeasurementAnalysis& a) {
  const json& r = j.result();
  std::vector<KeyValue> rows;
  add(rows, "state", state_words(text(r, "state")));
  add(rows, "reason", text(r, "reason"));
  add(rows, "why", text(r, "state_reason"));
  add(rows, "criterion", text(r, "criterion"));
  // The fit's own checks against the data (docs/fitter.md): chi-square of the residuals
  // against the readout's sigma, the inflation of sigma for correlated residuals, the
  // share of recent frames the robust loss rejected, and the kind the swing looks like.
  if (const auto chi2 = number(r, "residual_chi2")) add(rows, "residual chi2/dof", fixed(*chi2, 2));
  if (const auto inflation = number(r, "sigma_inflation")) {
    add(rows, "sigma inflation", fixed(*inflation, 2) + " (correlated residuals widen the mean's sigma)");
  }
  if (const auto rejected = number(r, "rejected_recent"))
    add(rows, "rejected recently", fixed(100.0 * *rejected, 1) + " %");
  if (const auto stat = number(r, "mean_sigma_stat")) {
    add(rows, "mean sigma parts",
        "statistical " + fixed(*stat, 5) + " incr" +
            (number(r, "mean_sigma_sys") ? ", systematic (scale) " + fixed(*number(r, "mean_sigma_sys"), 5) + " incr"
                                         : ""));
  }
  add(rows, "looks like", text(r, "likely_kind"));
  if (a.converged_at_s) add(rows, "you may stop", "from t = " + duration_text(*a.converged_at_s) + " on");
  add(rows, "model adequacy", a.verdict);
  add(rows, "refit", a.refit_note);
  if (a.has_model) {
    add(rows, "rejected frames",
        count_text(a.rejected) + " of " + count_text(static_cast<std::int64_t>(a.t_s.size())) +
            " by the robust loss (beyond 5 robust sigmas)");
  }
  return rows;
}

std::vector<KeyValue> frame_rows(const MeasurementJournal& j, const MeasurementAnalysis& a) {
  const json& r = j.result();
  std::vector<KeyValue> rows;
  if (const auto frames = number(r, "frames")) add(rows, "frames", fixed(*frames, 0) + " in the measurement");
  if (const auto lost = number(r, "frames_lost")) {
    add(rows, "frames lost", fixed(*lost, 0) + " (sequence gaps, error buffers, queue drops)");
  }
  add(rows, "journal samples",
      count_text(a.samples) + " SAMPLE lines, " + count_text(a.with_position) + " with a reading (" +
          percent(a.with_position, a.samples) + "), " + count_text(a.seq_gaps) + " frames missing between them");
  if (!a.reasons.empty()) {
    std::string reasons;
    for (const auto& [reason, n] : a.reasons) reasons += (reasons.empty() ? "" : ", ") + reason + " " + count_text(n);
    add(rows, "no reading", reasons);
  }
  if (const auto shift = number(r, "camera_shift_px")) {
    add(rows, "camera shift", fixed(*shift, 3) + " px" + (std::abs(*shift) > 0.3 ? ": the camera moved" : ""));
  } else if (a.max_camera_shift_px) {
    add(rows, "camera shift",
        "largest " + fixed(*a.max_camera_shift_px, 3) + " px" +
            (*a.max_camera_shift_px > 0.3 ? ": the camera moved on the display" : " (below 0.3 px: steady)"));
  }
  if (a.median_position_sigma_incr) {
    add(rows, "readout sigma", "median " + fixed(*a.median_position_sigma_incr, 5) + " incr per frame");
  }
  if (a.residual_rms_incr) add(rows, "residual RMS (refit)", fixed(*a.residual_rms_incr, 5) + " incr");
  return rows;
}

std::vector<KeyValue> metadata_rows(const MeasurementJournal& j) {
  const json& r = j.result();
  std::vector<KeyValue> rows;
  add(rows, "kind", text(r, "kind"));
  add(rows, "station", text(r, "station"));
  add(rows, "instrument", text(r, "instrument"));
  add(rows, "operator", text(r, "operator"));
  if (r.contains("notes") && r.at("notes").is_array()) {
    for (const json& n : r.at("notes"))
      add(rows, "note", text(n, "utc") + (text(n, "utc").empty() ? "" : ": ") + text(n, "text"));
  } else {
    add(rows, "note", text(r, "note"));
  }
  add(rows, "alpha_s  scale zero", number(r, "alpha_s") ? with_sigma(r, "alpha_s", "alpha_s_sigma", 5) + " gon" : "");
  add(rows, "z  to the target", number(r, "z") ? with_sigma(r, "z", "z_sigma", 5) + " gon" : "");
  add(rows, "w1k  tracking", number(r, "w1k") ? with_sigma(r, "w1k", "w1k_sigma", 9) + " rad/s" : "");
  if (r.contains("readings")) add(rows, "readings", plain_text(r.at("readings")));
  if (r.contains("source")) add(rows, "source", plain_text(r.at("source")));
  if (r.contains("scale")) add(rows, "scale config", plain_text(r.at("scale")));
  if (r.contains("pointer")) add(rows, "pointer config", plain_text(r.at("pointer")));
  if (const auto lat = number(r, "latitude_deg")) add(rows, "latitude", fixed(*lat, 5) + " deg");
  if (const auto reading = number(r, "reading_sigma_gon")) add(rows, "reading sigma", fixed(*reading, 5) + " gon");
  if (r.contains("camera")) add(rows, "camera", plain_text(r.at("camera")));
  add(rows, "gyrod release", text(j.header, "release"));
  add(rows, "started (UTC)", text(r, "started"));
  add(rows, "ended (UTC)", text(r, "ended"));
  // Anything else a newer gyrod put in the header or the summary.
  std::set<std::string> seen;
  for (const json* record : {&j.header, &j.summary}) {
    if (!record->is_object()) continue;
    for (const auto& [key, value] : record->items()) {
      if (kShown.count(key) != 0 || !seen.insert(key).second) continue;
      add(rows, key, plain_text(value));
    }
  }
  add(rows, "journal", j.origin + (j.torn ? " (ends in a torn or bad line: the rest was not read)" : ""));
  return rows;
}

std::vector<KeyValue> event_rows(const MeasurementJournal& j) {
  std::vector<KeyValue> rows;
  for (const JournalEvent& e : j.events) {
    json fields = e.fields;
    fields.erase("class");
    fields.erase("id");
    std::string when;
    for (const char* key : {"at", "utc", "time"}) {
      if (fields.contains(key) && fields.at(key).is_string()) {
        when = fields.at(key).get<std::string>();
        fields.erase(key);
        break;
      }
    }
    if (const auto t = number(fields, "t")) {
      when += (when.empty() ? "t = " : ", t = ") + duration_text(*t);
      fields.erase("t");
    }
    rows.emplace_back(e.cls, (when.empty() ? "" : when + ": ") + plain_text(fields));
  }
  return rows;
}

}  // namespace gyrod::tools::gyroctl::report
