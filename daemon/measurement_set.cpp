#include "daemon/measurement_set.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"

namespace gyrod::daemon {

namespace {

enum class Role { tape_zero, gyro1, gyro2, tracking, azimuth };
constexpr std::array<Role, 5> kRoles = {Role::tape_zero, Role::gyro1, Role::gyro2, Role::tracking, Role::azimuth};

const char* name_of(Role role) {
  switch (role) {
    case Role::tape_zero:
      return "tape_zero";
    case Role::gyro1:
      return "gyro1";
    case Role::gyro2:
      return "gyro2";
    case Role::tracking:
      return "tracking";
    case Role::azimuth:
      break;
  }
  return "azimuth";
}

// gyroctl export's option for a role: how to name it explicitly.
std::string option_of(Role role) {
  return role == Role::tape_zero ? "--tape-zero" : "--" + std::string(name_of(role));
}

std::optional<Role> role_from(std::string_view name) {
  for (const Role r : kRoles) {
    if (name == name_of(r)) return r;
  }
  return std::nullopt;
}

MeasurementKind kind_of(Role role) {
  switch (role) {
    case Role::tape_zero:
      return MeasurementKind::tape_zero;
    case Role::tracking:
      return MeasurementKind::tracking;
    case Role::gyro1:
    case Role::gyro2:
    case Role::azimuth:
      break;
  }
  return MeasurementKind::gyro;
}

bool is_setting(Role role) {
  return role == Role::gyro1 || role == Role::gyro2;
}

std::string id_of(const SummaryRecord& r) {
  return std::string(r.info.id.view());
}

std::string number(double x, int digits = 10) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", digits, x);
  return text;
}

double wrap_difference_gon(double d) {
  d -= 400.0 * std::floor(d / 400.0);
  return d > 200.0 ? d - 400.0 : d;
}

bool has_mean(const SummaryRecord& r) {
  return r.fit.mean_incr && r.fit.mean_sigma_incr && *r.fit.mean_sigma_incr > 0.0;
}

// The w1k of a tracking result: entered, else fitted to its circle readings.
std::optional<Reading> w1k_of(const SummaryRecord& r) {
  if (r.info.metadata.w1k_rad_s) return r.info.metadata.w1k_rad_s;
  const auto& fit = r.info.readings_fit;
  if (fit && fit->w1k_rad_s && fit->w1k_sigma_rad_s) return Reading{*fit->w1k_rad_s, *fit->w1k_sigma_rad_s};
  return std::nullopt;
}

// The rules no explicit choice overrides: kind, and z decides azimuth or setting.
void check_role_rules(const SummaryRecord& r, Role role) {
  const std::string id = id_of(r);
  if (r.info.kind != kind_of(role)) {
    throw InputError(std::string(name_of(role)) + ": result " + id + " is a " +
                     std::string(core::fit::to_string(r.info.kind)) + " measurement; choose a " +
                     std::string(core::fit::to_string(kind_of(role))) + " one (RESULTS lists them)");
  }
  if (is_setting(role) && r.info.metadata.z_gon) {
    throw InputError(std::string(name_of(role)) + ": result " + id +
                     " has z, so it is the azimuth measurement; a setting is a gyro result without z");
  }
  if (role == Role::azimuth && !r.info.metadata.z_gon) {
    throw InputError("azimuth: result " + id + " has no z (the reading to the target); add it with gyroctl annotate " +
                     id + " --z GON");
  }
}

const SummaryRecord& find_id(const std::vector<SummaryRecord>& results, const std::string& id, std::string_view what) {
  for (const auto& r : results) {
    if (r.info.id.view() == id) return r;
  }
  throw InputError(std::string(what) + ": no result with id " + id + " (RESULTS lists them)");
}

struct Chosen {
  const SummaryRecord* result = nullptr;
  bool named = false;  ///< named explicitly for its role
};

std::optional<Quantity> quantity(const std::optional<double>& value, const std::optional<double>& sigma) {
  if (!value || !sigma || !std::isfinite(*value) || !std::isfinite(*sigma) || *sigma <= 0.0) return std::nullopt;
  return Quantity{*value, *sigma};
}

std::optional<Quantity> reading(const std::optional<Reading>& r, double default_sigma) {
  if (!r) return std::nullopt;
  return quantity(r->value, r->sigma.value_or(default_sigma));
}

// Inverse-variance weighted mean of the quantities present.
std::optional<Quantity> weighted(std::initializer_list<std::optional<Quantity>> parts) {
  double weight_sum = 0.0;
  double sum = 0.0;
  for (const auto& p : parts) {
    if (!p) continue;
    const double w = 1.0 / (p->sigma * p->sigma);
    weight_sum += w;
    sum += w * p->value;
  }
  if (weight_sum == 0.0) return std::nullopt;
  return Quantity{sum / weight_sum, 1.0 / std::sqrt(weight_sum)};
}

std::string scale_text(const ScaleSettings& s) {
  return "zero_px " + number(s.zero_px) + ", px_per_incr " + number(s.px_per_incr) + ", sign " +
         std::to_string(s.sign) + ", mode " + s.mode + (s.compensate_camera_shift ? ", camera shift compensated" : "");
}

// Latitude and scale: all results must agree; results from before the context was stored
// take gyrod's config (noted).
void check_context(const std::vector<std::pair<Role, const SummaryRecord*>>& used, const SiteInfo& site,
                   bool allow_mixed_scale, MeasurementSet& set) {
  const SummaryRecord* latitude_from = nullptr;
  const SummaryRecord* scale_from = nullptr;
  bool mixed_scale = false;
  std::vector<std::string> without_context;
  for (const auto& [role, r] : used) {
    const MeasurementContext& c = r->info.context;
    if (!c.scale) without_context.push_back(id_of(*r));
    if (c.latitude_deg) {
      if (latitude_from == nullptr) {
        latitude_from = r;
      } else if (std::abs(*latitude_from->info.context.latitude_deg - *c.latitude_deg) > 1e-9) {
        throw InputError("the results were measured at different latitudes: " + id_of(*latitude_from) + " at " +
                         number(*latitude_from->info.context.latitude_deg) + " deg, " + id_of(*r) + " at " +
                         number(*c.latitude_deg) + " deg; a set is one station: export the results of one site");
      }
    }
    if (c.scale) {
      if (scale_from == nullptr) {
        scale_from = r;
        continue;
      }
      const ScaleSettings& first = *scale_from->info.context.scale;
      if (first.sign != c.scale->sign) {
        throw InputError("the results were read with opposite scale signs: " + id_of(*scale_from) + " sign " +
                         std::to_string(first.sign) + ", " + id_of(*r) + " sign " + std::to_string(c.scale->sign) +
                         "; a set has one scale direction");
      }
      if (first != *c.scale && !allow_mixed_scale) {
        throw InputError("the results were read with different [scale] settings: " + id_of(*scale_from) + " (" +
                         scale_text(first) + "), " + id_of(*r) + " (" + scale_text(*c.scale) +
                         "); if each was calibrated on its own display image, allow it (gyroctl export "
                         "--allow-mixed-scale), else export results of one set-up");
      }
      mixed_scale = mixed_scale || first != *c.scale;
    }
  }
  set.latitude_deg = latitude_from != nullptr ? latitude_from->info.context.latitude_deg : site.latitude_deg;
  set.scale_sign = scale_from != nullptr ? scale_from->info.context.scale->sign : site.scale_sign;
  if (mixed_scale) {
    set.notes.push_back("results read with different [scale] settings (allowed)");
  } else if (scale_from != nullptr) {
    set.scale = scale_from->info.context.scale;
  }
  if (!without_context.empty()) {
    std::string ids;
    for (const auto& id : without_context) ids += (ids.empty() ? "" : ", ") + id;
    set.notes.push_back("latitude and scale sign from gyrod's config for " + ids +
                        " (measured before gyrod stored them with each result)");
  }
}

}  // namespace

std::string refusal(const SummaryRecord& r, std::string_view role_name) {
  const auto role = role_from(role_name);
  if (!role) return "no role " + std::string(role_name);
  std::vector<std::string> why;
  if (r.end == EndReason::recovered)
    why.emplace_back("recovered after a crash (its fit is that of the last sync point)");
  if (r.fit.state != FitState::converged) {
    why.push_back(std::string("not converged (state ") + to_string(r.fit.state) + ")");
  }
  switch (*role) {
    case Role::tape_zero:
      if (!has_mean(r)) why.emplace_back("no mean (the fit did not determine t_m)");
      break;
    case Role::gyro1:
    case Role::gyro2:
      if (!has_mean(r)) why.emplace_back("no mean (the fit did not determine u)");
      if (!r.info.metadata.alpha_s_gon) why.emplace_back("no alpha_s (gyroctl annotate ID --alpha-s GON)");
      break;
    case Role::azimuth:
      if (!has_mean(r)) why.emplace_back("no mean (the fit did not determine u)");
      if (!r.info.metadata.alpha_s_gon) why.emplace_back("no alpha_s (gyroctl annotate ID --alpha-s GON)");
      break;
    case Role::tracking:
      if (!r.fit.omega_rad_s || !r.fit.omega_sigma_rad_s) {
        why.emplace_back("no fit of the fast oscillation (w2k)");
      }
      if (!w1k_of(r)) {
        const auto& fit = r.info.readings_fit;
        why.push_back(fit ? "w1k not determined from the " + std::to_string(fit->readings) +
                                " circle readings: " + fit->reason
                          : std::string("no w1k (gyroctl reading HZ during the run, or --w1k)"));
      }
      break;
  }
  std::string text;
  for (const auto& w : why) text += (text.empty() ? "" : "; ") + w;
  return text;
}

MeasurementSet build_measurement_set(const std::vector<SummaryRecord>& results, const ExportSelection& selection,
                                     const SiteInfo& site) {
  MeasurementSet set;
  std::array<Chosen, kRoles.size()> chosen{};
  const auto slot = [&chosen](Role r) -> Chosen& { return chosen[static_cast<std::size_t>(r)]; };
  const auto in_use = [&chosen](const SummaryRecord* r) {
    return std::any_of(chosen.begin(), chosen.end(), [r](const Chosen& c) { return c.result == r; });
  };
  const auto take = [&](Role role, const SummaryRecord& r, bool named) {
    if (slot(role).result == &r) return;
    if (in_use(&r)) {
      throw InputError("result " + id_of(r) + " cannot fill two roles (" + name_of(role) +
                       " and another): one measurement is one role");
    }
    if (slot(role).result != nullptr) {
      throw InputError("two results for " + std::string(name_of(role)) + " (" + id_of(*slot(role).result) + " and " +
                       id_of(r) + "): list one, or name it with gyroctl export " + option_of(role));
    }
    check_role_rules(r, role);
    slot(role) = Chosen{&r, named};
  };

  // 1. Roles named explicitly: taken whatever the checks say.
  const std::array<const std::optional<std::string>*, kRoles.size()> named = {
      &selection.tape_zero, &selection.gyro1, &selection.gyro2, &selection.tracking, &selection.azimuth};
  for (const Role role : kRoles) {
    if (const auto& id = *named[static_cast<std::size_t>(role)]) take(role, find_id(results, *id, name_of(role)), true);
  }
  // 2. Listed results: the role from kind and z; settings oldest first; each must pass.
  std::vector<const SummaryRecord*> listed_settings;
  for (const auto& id : selection.ids) (void)find_id(results, id, "listed");
  for (const auto& r : results) {
    if (std::find(selection.ids.begin(), selection.ids.end(), id_of(r)) == selection.ids.end()) continue;
    if (in_use(&r)) continue;  // also named for its role
    Role role = Role::azimuth;
    if (r.info.kind == MeasurementKind::tape_zero) {
      role = Role::tape_zero;
    } else if (r.info.kind == MeasurementKind::tracking) {
      role = Role::tracking;
    } else if (!r.info.metadata.z_gon) {
      listed_settings.push_back(&r);
      continue;
    }
    if (const std::string why = refusal(r, name_of(role)); !why.empty()) {
      throw InputError(std::string(name_of(role)) + ": result " + id_of(r) + " is refused: " + why +
                       "; to use it anyway, name it for its role (gyroctl export " + option_of(role) + " " + id_of(r) +
                       ")");
    }
    take(role, r, false);
  }
  for (const SummaryRecord* r : listed_settings) {
    const Role role = slot(Role::gyro1).result == nullptr ? Role::gyro1 : Role::gyro2;
    if (slot(Role::gyro2).result != nullptr) {
      throw InputError("more than two gyro results at settings (" + id_of(*slot(Role::gyro1).result) + ", " +
                       id_of(*slot(Role::gyro2).result) + ", " + id_of(*r) +
                       "): list two, or name them with gyroctl export --gyro1 and --gyro2");
    }
    if (const std::string why = refusal(*r, name_of(role)); !why.empty()) {
      throw InputError(std::string(name_of(role)) + ": result " + id_of(*r) + " is refused: " + why +
                       "; to use it anyway, name it for its role (gyroctl export " + option_of(role) + " " + id_of(*r) +
                       ")");
    }
    take(role, *r, false);
  }
  // 3. Open roles: the latest result that suits and passes; the newer ones passed over are reported.
  const auto latest = [&](Role role, auto extra) -> const SummaryRecord* {
    for (auto it = results.rbegin(); it != results.rend(); ++it) {
      if (it->info.kind != kind_of(role) || in_use(&*it)) continue;
      if (is_setting(role) && it->info.metadata.z_gon) continue;
      if (role == Role::azimuth && !it->info.metadata.z_gon) continue;
      if (!extra(*it)) continue;
      if (const std::string why = refusal(*it, name_of(role)); !why.empty()) {
        set.skipped.push_back(id_of(*it) + " (" + name_of(role) + "): " + why);
        continue;
      }
      return &*it;
    }
    return nullptr;
  };
  const auto any = [](const SummaryRecord&) { return true; };
  for (const Role role : {Role::tape_zero, Role::tracking, Role::azimuth}) {
    if (slot(role).result == nullptr) {
      if (const SummaryRecord* r = latest(role, any)) slot(role) = Chosen{r, false};
    }
  }
  const auto other_setting = [&](Role role) -> const SummaryRecord* { return slot(role).result; };
  const auto differs_from = [](const SummaryRecord* other) {
    return [other](const SummaryRecord& r) {
      return other == nullptr || !r.info.metadata.alpha_s_gon || !other->info.metadata.alpha_s_gon ||
             wrap_difference_gon(r.info.metadata.alpha_s_gon->value - other->info.metadata.alpha_s_gon->value) != 0.0;
    };
  };
  const bool any_setting_chosen = slot(Role::gyro1).result != nullptr || slot(Role::gyro2).result != nullptr;
  if (slot(Role::gyro2).result == nullptr) {
    if (const SummaryRecord* r = latest(Role::gyro2, differs_from(other_setting(Role::gyro1)))) {
      slot(Role::gyro2) = Chosen{r, false};
    }
  }
  if (slot(Role::gyro1).result == nullptr && slot(Role::gyro2).result != nullptr) {
    // The latest other one at another setting.
    if (const SummaryRecord* r = latest(Role::gyro1, differs_from(other_setting(Role::gyro2)))) {
      slot(Role::gyro1) = Chosen{r, false};
    }
  }
  if (!any_setting_chosen && (slot(Role::gyro1).result == nullptr) != (slot(Role::gyro2).result == nullptr)) {
    slot(Role::gyro1) = slot(Role::gyro2) = Chosen{};  // one setting alone calibrates nothing
  }
  // Never two settings at the same alpha_s.
  if (slot(Role::gyro1).result != nullptr && slot(Role::gyro2).result != nullptr) {
    const SummaryRecord& a = *slot(Role::gyro1).result;
    const SummaryRecord& b = *slot(Role::gyro2).result;
    if (a.info.metadata.alpha_s_gon && b.info.metadata.alpha_s_gon &&
        wrap_difference_gon(a.info.metadata.alpha_s_gon->value - b.info.metadata.alpha_s_gon->value) == 0.0) {
      throw InputError("gyro1 " + id_of(a) + " and gyro2 " + id_of(b) + " are at the same alpha_s (" +
                       number(a.info.metadata.alpha_s_gon->value) +
                       " gon): the two settings need the alidade turned between them");
    }
  }

  // Marks for the explicitly named results that would have been refused.
  std::vector<std::pair<Role, const SummaryRecord*>> used;
  for (const Role role : kRoles) {
    const Chosen& c = slot(role);
    if (c.result == nullptr) continue;
    used.emplace_back(role, c.result);
    if (c.named) {
      if (const std::string why = refusal(*c.result, name_of(role)); !why.empty()) set.marked[name_of(role)] = why;
    }
  }
  check_context(used, site, selection.allow_mixed_scale, set);

  const auto* tape_zero = slot(Role::tape_zero).result;
  const auto* gyro1 = slot(Role::gyro1).result;
  const auto* gyro2 = slot(Role::gyro2).result;
  const auto* tracking = slot(Role::tracking).result;
  const auto* azimuth = slot(Role::azimuth).result;
  const auto put = [&set](const char* name, const std::optional<Quantity>& q) {
    if (q) {
      set.quantities[name] = *q;
    } else {
      set.missing.emplace_back(name);
    }
  };
  const auto fit = [](const SummaryRecord* r, auto member, auto sigma) -> std::optional<Quantity> {
    if (r == nullptr) return std::nullopt;
    return quantity(r->fit.*member, r->fit.*sigma);
  };
  // A reading without a sigma of its own: the sigma of the site it was measured at.
  const auto read = [&site](const SummaryRecord* r, const std::optional<Reading> MeasurementMetadata::*field) {
    if (r == nullptr) return std::optional<Quantity>{};
    return reading(r->info.metadata.*field, r->info.context.reading_sigma_gon.value_or(site.reading_sigma_gon));
  };

  put("w1", weighted({fit(gyro1, &FitFields::omega_rad_s, &FitFields::omega_sigma_rad_s),
                      fit(gyro2, &FitFields::omega_rad_s, &FitFields::omega_sigma_rad_s)}));
  put("w2", weighted({fit(gyro1, &FitFields::omega2_rad_s, &FitFields::omega2_sigma_rad_s),
                      fit(gyro2, &FitFields::omega2_rad_s, &FitFields::omega2_sigma_rad_s)}));
  put("w1k", tracking != nullptr ? reading(w1k_of(*tracking), 0.0) : std::nullopt);
  put("w2k", fit(tracking, &FitFields::omega_rad_s, &FitFields::omega_sigma_rad_s));
  put("w1t", fit(tape_zero, &FitFields::omega_rad_s, &FitFields::omega_sigma_rad_s));
  put("alpha_s1", read(gyro1, &MeasurementMetadata::alpha_s_gon));
  put("alpha_s2", read(gyro2, &MeasurementMetadata::alpha_s_gon));
  put("u1", fit(gyro1, &FitFields::mean_incr, &FitFields::mean_sigma_incr));
  put("u2", fit(gyro2, &FitFields::mean_incr, &FitFields::mean_sigma_incr));
  put("t_m", fit(tape_zero, &FitFields::mean_incr, &FitFields::mean_sigma_incr));
  put("u", fit(azimuth, &FitFields::mean_incr, &FitFields::mean_sigma_incr));
  put("alpha_s", read(azimuth, &MeasurementMetadata::alpha_s_gon));
  put("z", read(azimuth, &MeasurementMetadata::z_gon));
  // The tracking north: both or neither (north takes them as a pair).
  if (tracking != nullptr) {
    const auto& readings = tracking->info.readings_fit;
    const auto n = readings ? quantity(readings->mean_gon, readings->mean_sigma_gon) : std::nullopt;
    const auto u_k = fit(tracking, &FitFields::mean_incr, &FitFields::mean_sigma_incr);
    if (n && u_k) {
      set.quantities["alpha_s_k"] = *n;
      set.quantities["u_k"] = *u_k;
    } else {
      set.missing.emplace_back("alpha_s_k");
      set.missing.emplace_back("u_k");
    }
  }
  if (!set.latitude_deg) set.missing.emplace_back("latitude_deg");

  // A result passed over for two roles is reported once.
  std::vector<std::string> unique;
  for (const auto& s : set.skipped) {
    const std::string id = s.substr(0, s.find(' '));
    if (std::none_of(unique.begin(), unique.end(), [&id](const std::string& u) { return u.starts_with(id + " "); })) {
      unique.push_back(s);
    }
  }
  set.skipped = std::move(unique);
  for (const auto& [role, r] : used) {
    set.sources[name_of(role)] = id_of(*r);
    set.members.push_back(SetMember{name_of(role), id_of(*r), std::string(core::fit::to_string(r->info.kind)),
                                    r->info.started_utc, r->info.context.source, r->info.context.camera,
                                    r->info.metadata.note_text()});
  }
  return set;
}

void write_export_notes(JsonWriter& w, const MeasurementSet& set) {
  if (!set.marked.empty()) {
    w.key("marked").begin_object();
    for (const auto& [role, why] : set.marked) w.field(role, why);
    w.end_object();
  }
  for (const auto& [name, list] : {std::pair{"skipped", &set.skipped}, std::pair{"notes", &set.notes}}) {
    if (list->empty()) continue;
    w.key(name).begin_array();
    for (const auto& text : *list) w.value(text);
    w.end_array();
  }
}

void write_measurement_set(JsonWriter& w, const MeasurementSet& set) {
  w.begin_object();
  for (const auto& [name, q] : set.quantities) {
    w.key(name).begin_object();
    w.field("value", q.value);
    w.field("sigma", q.sigma);
    w.end_object();
  }
  w.field("latitude_deg", set.latitude_deg);
  w.field("scale_sign", set.scale_sign);
  w.key("meta").begin_object();
  w.key("sources").begin_object();
  for (const auto& [role, id] : set.sources) w.field(role, id);
  w.end_object();
  write_export_notes(w, set);
  if (set.scale) {
    w.key("scale").begin_object();
    w.field("zero_px", set.scale->zero_px);
    w.field("px_per_incr", set.scale->px_per_incr);
    w.field("sign", set.scale->sign);
    w.end_object();
  }
  w.key("results").begin_array();
  for (const SetMember& m : set.members) {
    w.begin_object();
    w.field("role", m.role);
    w.field("id", m.id);
    w.field("kind", m.kind);
    w.field("started", m.started_utc);
    if (!m.source.empty()) w.field("source", m.source);
    if (!m.camera.empty()) w.field("camera", m.camera);
    if (!m.note.empty()) w.field("note", m.note);
    w.end_object();
  }
  w.end_array();
  w.end_object();
  w.end_object();
}

}  // namespace gyrod::daemon
