#include "daemon/record_reader.hpp"

#include <nlohmann/json.hpp>

#include "core/error.hpp"

namespace gyrod::daemon {

namespace {

using nlohmann::json;

std::optional<double> number(const json& j, const char* name) {
  const auto it = j.find(name);
  if (it == j.end()) return std::nullopt;
  if (!it->is_number()) throw InputError(std::string("record field \"") + name + "\" must be a number");
  return it->get<double>();
}

std::int64_t integer(const json& j, const char* name) {
  const auto it = j.find(name);
  if (it == j.end()) return 0;
  if (!it->is_number_integer()) throw InputError(std::string("record field \"") + name + "\" must be an integer");
  return it->get<std::int64_t>();
}

std::string text(const json& j, const char* name) {
  const auto it = j.find(name);
  if (it == j.end()) return {};
  if (!it->is_string()) throw InputError(std::string("record field \"") + name + "\" must be a string");
  return it->get<std::string>();
}

std::optional<Reading> reading(const json& j, const char* name, const char* sigma_name) {
  const auto value = number(j, name);
  if (!value) return std::nullopt;
  return Reading{*value, number(j, sigma_name)};
}

}  // namespace

FitFields fit_fields_from_json(const json& j) {
  FitFields f;
  f.mean_incr = number(j, "mean");
  f.mean_sigma_incr = number(j, "mean_sigma");
  f.mean_sigma_stat_incr = number(j, "mean_sigma_stat");
  f.mean_sigma_sys_incr = number(j, "mean_sigma_sys");
  f.omega_rad_s = number(j, "omega");
  f.omega_sigma_rad_s = number(j, "omega_sigma");
  f.amplitude_incr = number(j, "amplitude");
  f.amplitude_sigma_incr = number(j, "amplitude_sigma");
  f.damping_per_s = number(j, "damping");
  f.damping_sigma_per_s = number(j, "damping_sigma");
  f.drift_incr_per_s = number(j, "drift");
  f.omega2_rad_s = number(j, "omega2");
  f.omega2_sigma_rad_s = number(j, "omega2_sigma");
  f.residual_rms_incr = number(j, "residual_rms");
  f.time_to_target_s = number(j, "time_to_target");
  f.residual_chi2 = number(j, "residual_chi2");
  f.sigma_inflation = number(j, "sigma_inflation");
  f.rejected_recent = number(j, "rejected_recent");
  // Advisory: a kind this gyrod does not know (a newer one wrote it) is left out rather
  // than making the whole record unreadable.
  f.likely_kind = config::measurement_kind_from(text(j, "likely_kind"));
  const std::string state = text(j, "state");
  if (!state.empty()) {
    const auto s = fit_state_from(state);
    if (!s) throw InputError("record field \"state\": unknown state \"" + state + "\"");
    f.state = *s;
  }
  f.state_reason.assign(text(j, "state_reason"));
  return f;
}

MeasurementMetadata metadata_from_json(const json& j) {
  MeasurementMetadata m;
  m.alpha_s_gon = reading(j, "alpha_s", "alpha_s_sigma");
  m.z_gon = reading(j, "z", "z_sigma");
  // A w1k the readings fit gave is derived, not entered: it is fitted again from the readings.
  if (text(j, "w1k_source") != "readings") m.w1k_rad_s = reading(j, "w1k", "w1k_sigma");
  if (j.contains("notes")) {
    const json& notes = j.at("notes");
    if (!notes.is_array()) throw InputError("record field \"notes\" must be an array");
    for (std::size_t i = 0; i < notes.size(); ++i) {  // by index: json's iterators trip GCC's -Wnull-dereference
      const json& n = notes.at(i);
      if (!n.is_object()) throw InputError("record field \"notes\" must hold objects {\"utc\", \"text\"}");
      m.notes.push_back(Note{text(n, "utc"), text(n, "text")});
    }
  } else if (j.contains("note")) {
    m.notes.push_back(Note{"", text(j, "note")});  // a record from before notes had times
  }
  if (j.contains("circle_readings")) {
    const json& readings = j.at("circle_readings");
    if (!readings.is_array()) throw InputError("record field \"circle_readings\" must be an array");
    for (std::size_t i = 0; i < readings.size(); ++i) {
      const json& r = readings.at(i);
      if (!r.is_array() || r.size() != 2 || !r.at(0).is_number() || !r.at(1).is_number()) {
        throw InputError("record field \"circle_readings\" must hold [t_s, hz_gon] pairs");
      }
      m.readings.push_back(CircleReading{r.at(0).get<double>(), r.at(1).get<double>()});
    }
  }
  return m;
}

MeasurementContext context_from_json(const json& j) {
  MeasurementContext c;
  c.latitude_deg = number(j, "latitude_deg");
  c.reading_sigma_gon = number(j, "reading_sigma_gon");
  if (j.contains("scale")) {
    const json& scale = j.at("scale");
    if (!scale.is_object()) throw InputError("record field \"scale\" must be an object");
    ScaleSettings s;
    s.zero_px = number(scale, "zero_px").value_or(0.0);
    s.px_per_incr = number(scale, "px_per_incr").value_or(0.0);
    s.sign = static_cast<int>(integer(scale, "sign"));
    s.compensate_camera_shift = scale.contains("compensate_camera_shift") &&
                                scale.at("compensate_camera_shift").is_boolean() &&
                                scale.at("compensate_camera_shift").get<bool>();
    if (const std::string mode = text(scale, "mode"); !mode.empty()) s.mode = mode;
    c.scale = s;
  }
  c.source = text(j, "source");
  c.camera = text(j, "camera");
  return c;
}

MeasurementInfo info_from_json(const json& j) {
  MeasurementInfo info;
  info.id = MeasurementId(text(j, "id"));
  const std::string kind = text(j, "kind");
  const auto k = config::measurement_kind_from(kind);
  if (!k) throw InputError("record field \"kind\": unknown kind \"" + kind + "\"");
  info.kind = *k;
  info.started_utc = text(j, "started");
  info.metadata = metadata_from_json(j);
  info.context = context_from_json(j);
  return info;
}

SummaryRecord summary_from_json(const json& j) {
  SummaryRecord s;
  s.info = info_from_json(j);
  s.ended_utc = text(j, "ended");
  const std::string end = text(j, "end");
  if (!end.empty()) {
    const auto r = end_reason_from(end);
    if (!r) throw InputError("record field \"end\": unknown reason \"" + end + "\"");
    s.end = *r;
  }
  s.t_s = number(j, "t");
  s.frames = integer(j, "frames");
  s.frames_lost = integer(j, "frames_lost");
  s.fit = fit_fields_from_json(j);
  return s;
}

}  // namespace gyrod::daemon
