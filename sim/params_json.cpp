#include "sim/params_json.hpp"

#include <string>

#include "core/error.hpp"

namespace gyrod::core {
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DampedCosine, amplitude_incr, damping_per_s, omega_rad_s, phase_rad)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(OscillationModel, mean_incr, drift_incr_per_s, main, overtone)
}  // namespace gyrod::core

namespace gyrod::sim {

NLOHMANN_JSON_SERIALIZE_ENUM(Polarity, {{Polarity::dark_on_bright, "dark"}, {Polarity::bright_on_dark, "bright"}})
NLOHMANN_JSON_SERIALIZE_ENUM(PointerKind, {{PointerKind::gaussian, "gaussian"},
                                           {PointerKind::bar, "bar"},
                                           {PointerKind::shadowed, "shadowed"}})
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ScaleGeometry, zero_px, px_per_incr, sign)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Graduation, error_incr, seed)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(LensDistortion, k1, k2, centre_dx_px, centre_dy_px)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Eyepiece, radius_px, centre_dx_px, centre_dy_px, edge_sigma_px,
                                                rim_vignetting)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PointerShape, kind, bar_width_px, bar_edge_sigma_px, right_sigma_px,
                                                shadow_depth, shadow_offset_px, shadow_sigma_px)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SceneParams, width_px, height_px, scale, digit_top_px, digit_height_px,
                                                long_tick_top_px, short_tick_top_px, tick_bottom_px, pointer_top_px,
                                                pointer_bottom_px, tick_sigma_px, tick_depth, pointer_sigma_px,
                                                pointer_depth, pointer_shape, graduation, digits, polarity, white_dn,
                                                black_dn, vignetting, gradient, defocus_sigma_px, distortion, eyepiece,
                                                read_noise_dn, electrons_per_dn, flicker_fraction, flicker_hz,
                                                jpeg_quality, camera_step_px, camera_step_time_s, camera_drift_px_per_s,
                                                camera_thermal_drift_px, camera_thermal_tau_s, camera_roll_rad)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(TimingParams, fps, duration_s, exposure_s, jitter_s, timestamp_error_s,
                                                drop_probability)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SimulationParams, signal, scene, timing, seed)

namespace {

// Every key of `patch` must exist in `reference` with a compatible type.
void check_against(const nlohmann::json& patch, const nlohmann::json& reference, const std::string& path) {
  if (reference.is_object()) {
    if (!patch.is_object()) {
      throw InputError("simulation parameter '" + path + "' must be an object");
    }
    for (const auto& [key, value] : patch.items()) {
      const std::string child = path.empty() ? key : path + "." + key;
      if (!reference.contains(key)) {
        throw InputError("unknown simulation parameter '" + child + "' (gyrosim --print-params lists them all)");
      }
      check_against(value, reference.at(key), child);
    }
    return;
  }
  const bool ok = (reference.is_number() && patch.is_number()) || (reference.is_boolean() && patch.is_boolean()) ||
                  (reference.is_string() && patch.is_string());
  if (!ok) {
    throw InputError("simulation parameter '" + path + "' must be a " + reference.type_name() + ", not " +
                     patch.dump());
  }
  if (reference.is_number_integer() && !patch.is_number_integer()) {
    throw InputError("simulation parameter '" + path + "' must be an integer, not " + patch.dump());
  }
  if (reference.is_number_unsigned() && !patch.is_number_unsigned()) {
    throw InputError("simulation parameter '" + path + "' must be a non-negative integer, not " + patch.dump());
  }
}

void check_round_trip(const nlohmann::json& patch, const nlohmann::json& parsed, const std::string& path) {
  if (patch.is_object()) {
    for (const auto& [key, value] : patch.items()) {
      check_round_trip(value, parsed.at(key), path.empty() ? key : path + "." + key);
    }
  } else if (patch.is_string() && patch != parsed) {
    const char* values = path == "scene.polarity"             ? " (\"dark\" or \"bright\")"
                         : path == "scene.pointer_shape.kind" ? " (\"gaussian\", \"bar\" or \"shadowed\")"
                                                              : "";
    throw InputError("simulation parameter '" + path + "' = " + patch.dump() + " is not one of its values" + values);
  }
}

}  // namespace

nlohmann::json to_json(const SimulationParams& params) {
  nlohmann::json j = params;
  return j;
}

void apply_json(SimulationParams& params, const nlohmann::json& patch) {
  nlohmann::json current = params;
  check_against(patch, current, "");
  current.merge_patch(patch);
  SimulationParams parsed;
  try {
    parsed = current.get<SimulationParams>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("simulation parameters: ") + e.what());
  }
  // nlohmann maps an unknown enum string to the first value: a misspelt polarity or
  // pointer kind would silently render another scene. Every value must survive the round trip.
  check_round_trip(patch, to_json(parsed), "");
  params = parsed;
}

void apply_override(SimulationParams& params, const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError("override '" + assignment + "' must look like path.to.key=value, e.g. scene.read_noise_dn=3");
  }
  const std::string path = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) {
    value = text;  // bare strings: polarity=bright
  }
  nlohmann::json patch = nlohmann::json::object();
  nlohmann::json* node = &patch;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) {
      throw InputError("override '" + assignment + "' has an empty key");
    }
    if (dot == std::string::npos) {
      (*node)[key] = value;
      break;
    }
    node = &(*node)[key];
    start = dot + 1;
  }
  apply_json(params, patch);
}

}  // namespace gyrod::sim
