#include "core/north/north_inputs.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/north/number_text.hpp"

namespace gyrod::core::north {

namespace {

struct InputInfo {
  std::string_view name;
  std::string_view unit;
};

// Indexed by InputId; the names are the measurement-set file's keys.
constexpr std::array<InputInfo, kInputCount> kInputs{{
    {"w1", "rad/s"},
    {"w2", "rad/s"},
    {"w1k", "rad/s"},
    {"w2k", "rad/s"},
    {"w1t", "rad/s"},
    {"w2t", "rad/s"},
    {"alpha_s1", "gon"},
    {"alpha_s2", "gon"},
    {"u1", "incr"},
    {"u2", "incr"},
    {"one_plus_kt_kk", ""},
    {"c_gon_per_incr", "gon/incr"},
    {"t_m", "incr"},
    {"u", "incr"},
    {"alpha_s", "gon"},
    {"z", "gon"},
    {"e_gon", "gon"},
    {"known_azimuth_gon", "gon"},
    {"known_grid_bearing_gon", "gon"},
    {"meridian_convergence_gon", "gon"},
    {"alpha_s_k", "gon"},
    {"u_k", "incr"},
    {"latitude_deg", "deg"},
}};

bool is_frequency(InputId id) {
  return id == InputId::w1 || id == InputId::w2 || id == InputId::w1k || id == InputId::w2k || id == InputId::w1t ||
         id == InputId::w2t;
}

}  // namespace

std::string_view input_name(InputId id) {
  return kInputs.at(static_cast<std::size_t>(id)).name;
}

std::string_view input_unit(InputId id) {
  return kInputs.at(static_cast<std::size_t>(id)).unit;
}

std::optional<InputId> input_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kInputCount; ++i) {
    if (kInputs[i].name == name) return static_cast<InputId>(i);
  }
  return std::nullopt;
}

const Quantity& NorthInputs::at(InputId id) const {
  const auto& q = quantities[static_cast<std::size_t>(id)];
  if (!q) {
    throw InputError(std::string(input_name(id)) + " is missing");
  }
  return *q;
}

InputValues<double> NorthInputs::values() const {
  InputValues<double> out{};
  for (std::size_t i = 0; i < kInputCount; ++i) out[i] = quantities[i] ? quantities[i]->value : 0.0;
  return out;
}

InputValues<double> NorthInputs::sigmas() const {
  InputValues<double> out{};
  for (std::size_t i = 0; i < kInputCount; ++i) out[i] = quantities[i] ? quantities[i]->sigma : 0.0;
  return out;
}

bool is_total_station_reading(InputId id) {
  return id == InputId::alpha_s1 || id == InputId::alpha_s2 || id == InputId::alpha_s || id == InputId::z;
}

NorthInputs with_total_station_sigma(NorthInputs inputs, double sigma_gon) {
  for (std::size_t i = 0; i < kInputCount; ++i) {
    if (is_total_station_reading(static_cast<InputId>(i)) && inputs.quantities[i]) {
      inputs.quantities[i]->sigma = sigma_gon;
    }
  }
  return inputs;
}

void check_input_values(const NorthInputs& inputs) {
  for (std::size_t i = 0; i < kInputCount; ++i) {
    const auto id = static_cast<InputId>(i);
    if (!inputs.has(id)) continue;
    const std::string name(input_name(id));
    const Quantity& q = inputs.at(id);
    if (!std::isfinite(q.value)) {
      throw InputError(name + ": value " + number_text(q.value) + " is not a finite number");
    }
    if (!std::isfinite(q.sigma)) {
      throw InputError(name + ": sigma " + number_text(q.sigma) + " is not a finite number");
    }
    if (q.sigma < 0.0) {
      throw InputError(name + ": sigma " + number_text(q.sigma) +
                       " is negative; a standard deviation is >= 0 (0 for an exact value)");
    }
    if (is_frequency(id) && q.value <= 0.0) {
      throw InputError(name + ": " + number_text(q.value) +
                       " rad/s is not a positive angular frequency (2 pi / period)");
    }
  }
  using enum InputId;
  if (inputs.has(one_plus_kt_kk) && inputs.at(one_plus_kt_kk).value < 1.0) {
    throw InputError("one_plus_kt_kk: " + number_text(inputs.at(one_plus_kt_kk).value) +
                     " < 1 means kT/kK < 0, a tape that pushes the gyro away from its rest: give 1 + kT/kK, "
                     "e.g. 1.0823");
  }
  if (inputs.has(c_gon_per_incr) && inputs.at(c_gon_per_incr).value <= 0.0) {
    throw InputError("c_gon_per_incr: " + number_text(inputs.at(c_gon_per_incr).value) +
                     " is not a positive scale factor; the scale's direction goes into scale_sign");
  }
  if (inputs.has(latitude_deg) && !(std::abs(inputs.at(latitude_deg).value) < 90.0)) {
    throw InputError("latitude_deg: " + number_text(inputs.at(latitude_deg).value) +
                     " is not a latitude strictly between -90 and 90 degrees (no gyro north at the poles)");
  }
  if (inputs.scale_sign && *inputs.scale_sign != 1 && *inputs.scale_sign != -1) {
    throw InputError("scale_sign: " + std::to_string(*inputs.scale_sign) +
                     " must be +1 (gyro scale counts with the circle) or -1 (against it)");
  }
}

}  // namespace gyrod::core::north
