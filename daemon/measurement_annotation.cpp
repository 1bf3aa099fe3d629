#include "daemon/measurement_annotation.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace gyrod::daemon {

namespace {

// Two readings closer than this are the same moment (a reading sent twice).
constexpr double kSameMomentS = 1e-3;

}  // namespace

std::optional<ReadingsFitFields> readings_fit_of(const MeasurementInfo& info) {
  if (info.metadata.readings.empty()) return std::nullopt;
  core::fit::ReadingsFitConfig config;
  if (info.context.reading_sigma_gon) config.reading_sigma_gon = *info.context.reading_sigma_gon;
  ReadingsFitFields out;
  core::fit::ReadingsFit fit;
  try {
    fit = core::fit::fit_readings(info.metadata.readings, config);
  } catch (const InputError& e) {
    out.readings = static_cast<std::int64_t>(info.metadata.readings.size());
    out.reason = e.what();
    return out;
  }
  out.readings = static_cast<std::int64_t>(fit.readings);
  out.used = static_cast<std::int64_t>(fit.used);
  out.rejected = static_cast<std::int64_t>(fit.rejected);
  out.reason = fit.determined ? std::string() : fit.reason;
  if (fit.determined) {
    out.w1k_rad_s = fit.w1k_rad_s->value;
    out.w1k_sigma_rad_s = fit.w1k_rad_s->sigma;
    out.mean_gon = fit.mean_gon->value;
    out.mean_sigma_gon = fit.mean_gon->sigma;
    out.amplitude_gon = fit.amplitude_gon->value;
    out.damping_per_s = fit.damping_per_s->value;
    out.residual_rms_gon = fit.residual_rms_gon;
  }
  return out;
}

void annotate(MeasurementInfo& info, const MeasurementMetadata& delta) {
  info.metadata.merge(delta);
  if (!delta.readings.empty() || (info.readings_fit.has_value() != !info.metadata.readings.empty())) {
    info.readings_fit = readings_fit_of(info);
  }
}

std::string annotation_problem(const MeasurementInfo& info, const MeasurementMetadata& delta) {
  const std::string id(info.id.view());
  if (info.metadata.notes.size() + delta.notes.size() > kMaxNotes) {
    return id + " has " + std::to_string(info.metadata.notes.size()) + " notes, the most a result keeps is " +
           std::to_string(kMaxNotes);
  }
  if (delta.readings.empty()) return {};
  if (info.kind != MeasurementKind::tracking) {
    return id + " is a " + std::string(core::fit::to_string(info.kind)) +
           " measurement: circle readings belong to a tracking measurement";
  }
  if (info.metadata.readings.size() + delta.readings.size() > kMaxReadings) {
    return id + " would have more than " + std::to_string(kMaxReadings) + " circle readings";
  }
  std::vector<double> times;
  times.reserve(info.metadata.readings.size() + delta.readings.size());
  for (const auto* list : {&info.metadata.readings, &delta.readings}) {
    for (const CircleReading& r : *list) times.push_back(r.t_s);
  }
  std::sort(times.begin(), times.end());
  for (std::size_t i = 1; i < times.size(); ++i) {
    if (times[i] - times[i - 1] < kSameMomentS) {
      return id + " already has a circle reading at t = " + std::to_string(times[i]) +
             " s; one reading per moment (were these readings imported before?)";
    }
  }
  return {};
}

}  // namespace gyrod::daemon
