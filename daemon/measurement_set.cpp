#include "daemon/measurement_set.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace gyrod::daemon {

namespace {

bool has_mean(const SummaryRecord& r) {
  return r.fit.mean_incr && r.fit.mean_sigma_incr;
}

const SummaryRecord* find_id(const std::vector<SummaryRecord>& results, const std::string& id, MeasurementKind kind,
                             std::string_view role) {
  for (const auto& r : results) {
    if (r.info.id.view() != id) continue;
    if (r.info.kind != kind) {
      throw InputError(std::string(role) + ": result " + id + " is a " + config::to_string(r.info.kind) +
                       " measurement; choose a " + config::to_string(kind) + " one (RESULTS lists them)");
    }
    return &r;
  }
  throw InputError(std::string(role) + ": no result with id " + id + " (RESULTS lists them)");
}

// The latest result (results are in start order) of `kind` that satisfies `usable`.
template <typename Pred>
const SummaryRecord* latest(const std::vector<SummaryRecord>& results, MeasurementKind kind, Pred usable) {
  for (auto it = results.rbegin(); it != results.rend(); ++it) {
    if (it->info.kind == kind && usable(*it)) return &*it;
  }
  return nullptr;
}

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

}  // namespace

MeasurementSet build_measurement_set(const std::vector<SummaryRecord>& results, const ExportSelection& selection,
                                     const SiteInfo& site) {
  MeasurementSet set;
  set.latitude_deg = site.latitude_deg;
  set.scale_sign = site.scale_sign;

  const auto pick = [&results](const std::optional<std::string>& chosen, MeasurementKind kind, std::string_view role,
                               auto usable) -> const SummaryRecord* {
    if (chosen) return find_id(results, *chosen, kind, role);
    return latest(results, kind, usable);
  };

  const SummaryRecord* tape_zero = pick(selection.tape_zero, MeasurementKind::tape_zero, "tape_zero", has_mean);
  const SummaryRecord* tracking =
      pick(selection.tracking, MeasurementKind::tracking, "tracking", [](const SummaryRecord&) { return true; });
  const auto at_setting = [](const SummaryRecord& r) { return has_mean(r) && r.info.metadata.alpha_s_gon; };
  const SummaryRecord* gyro2 = pick(selection.gyro2, MeasurementKind::gyro, "gyro2", at_setting);
  const SummaryRecord* gyro1 = nullptr;
  if (selection.gyro1) {
    gyro1 = find_id(results, *selection.gyro1, MeasurementKind::gyro, "gyro1");
  } else if (gyro2 != nullptr) {
    // The latest gyro measurement before gyro2 at a different setting.
    const auto end =
        std::find_if(results.begin(), results.end(), [gyro2](const SummaryRecord& r) { return &r == gyro2; });
    for (auto it = std::make_reverse_iterator(end); it != results.rend(); ++it) {
      if (it->info.kind == MeasurementKind::gyro && at_setting(*it) &&
          it->info.metadata.alpha_s_gon->value != gyro2->info.metadata.alpha_s_gon->value) {
        gyro1 = &*it;
        break;
      }
    }
  }
  if (gyro1 == nullptr && !selection.gyro1 && !selection.gyro2) {
    gyro2 = nullptr;  // one setting alone calibrates nothing
  }
  const SummaryRecord* azimuth = pick(selection.azimuth, MeasurementKind::gyro, "azimuth",
                                      [](const SummaryRecord& r) { return has_mean(r) && r.info.metadata.z_gon; });

  const auto put = [&set](const char* name, const std::optional<Quantity>& q) {
    if (q) {
      set.quantities[name] = *q;
    } else {
      set.missing.emplace_back(name);
    }
  };
  const auto source = [&set](const char* role, const SummaryRecord* r) {
    if (r != nullptr) set.sources[role] = std::string(r->info.id.view());
  };
  const auto fit = [](const SummaryRecord* r, auto member, auto sigma) -> std::optional<Quantity> {
    if (r == nullptr) return std::nullopt;
    return quantity(r->fit.*member, r->fit.*sigma);
  };
  const double s_gon = site.reading_sigma_gon;

  put("w1", weighted({fit(gyro1, &FitFields::omega_rad_s, &FitFields::omega_sigma_rad_s),
                      fit(gyro2, &FitFields::omega_rad_s, &FitFields::omega_sigma_rad_s)}));
  put("w2", weighted({fit(gyro1, &FitFields::omega2_rad_s, &FitFields::omega2_sigma_rad_s),
                      fit(gyro2, &FitFields::omega2_rad_s, &FitFields::omega2_sigma_rad_s)}));
  put("w1k", tracking != nullptr ? reading(tracking->info.metadata.w1k_rad_s, 0.0) : std::nullopt);
  put("w2k", fit(tracking, &FitFields::omega_rad_s, &FitFields::omega_sigma_rad_s));
  put("alpha_s1", gyro1 != nullptr ? reading(gyro1->info.metadata.alpha_s_gon, s_gon) : std::nullopt);
  put("alpha_s2", gyro2 != nullptr ? reading(gyro2->info.metadata.alpha_s_gon, s_gon) : std::nullopt);
  put("u1", fit(gyro1, &FitFields::mean_incr, &FitFields::mean_sigma_incr));
  put("u2", fit(gyro2, &FitFields::mean_incr, &FitFields::mean_sigma_incr));
  put("t_m", fit(tape_zero, &FitFields::mean_incr, &FitFields::mean_sigma_incr));
  put("u", fit(azimuth, &FitFields::mean_incr, &FitFields::mean_sigma_incr));
  put("alpha_s", azimuth != nullptr ? reading(azimuth->info.metadata.alpha_s_gon, s_gon) : std::nullopt);
  put("z", azimuth != nullptr ? reading(azimuth->info.metadata.z_gon, s_gon) : std::nullopt);
  if (!set.latitude_deg) set.missing.emplace_back("latitude_deg");

  source("tape_zero", tape_zero);
  source("gyro1", gyro1);
  source("gyro2", gyro2);
  source("tracking", tracking);
  source("azimuth", azimuth);
  return set;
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
  w.end_object();
}

}  // namespace gyrod::daemon
