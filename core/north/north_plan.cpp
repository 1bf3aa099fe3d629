#include "core/north/north_plan.hpp"

#include <initializer_list>

#include "core/error.hpp"

namespace gyrod::core::north {

namespace {

using enum InputId;

std::vector<InputId> present_of(const NorthInputs& inputs, std::initializer_list<InputId> ids) {
  std::vector<InputId> out;
  for (const InputId id : ids) {
    if (inputs.has(id)) out.push_back(id);
  }
  return out;
}

std::vector<InputId> missing_of(const NorthInputs& inputs, std::initializer_list<InputId> ids) {
  std::vector<InputId> out;
  for (const InputId id : ids) {
    if (!inputs.has(id)) out.push_back(id);
  }
  return out;
}

std::string names(const std::vector<InputId>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i > 0) out += i + 1 == ids.size() ? " and " : ", ";
    out += input_name(ids[i]);
  }
  return out;
}

std::string is_are(const std::vector<InputId>& ids) {
  return ids.size() == 1 ? " is missing" : " are missing";
}

void plan_kt_kk(const NorthInputs& inputs, NorthPlan& plan) {
  const bool tracking = inputs.has(w1) && inputs.has(w2) && inputs.has(w1k) && inputs.has(w2k);
  const bool torsion = inputs.has(w1) && inputs.has(w2) && inputs.has(w1t) && inputs.has(w2t);
  if (inputs.has(one_plus_kt_kk)) {
    if (tracking || torsion) {
      throw InputError(std::string("ambiguous: one_plus_kt_kk is given and the frequencies ") +
                       (tracking ? "w1, w2, w1k, w2k (37)" : "w1, w2, w1t, w2t (33)") +
                       " determine it as well; give either the frequencies (a calibration) or the known constant");
    }
    plan.kt_kk = KtKkSource::given;
    const auto unused = present_of(inputs, {w1, w2, w1k, w2k, w1t, w2t});
    if (!unused.empty()) {
      plan.notes.push_back(names(unused) + " not used: 1 + kT/kK is given as one_plus_kt_kk");
    }
    return;
  }
  if (tracking) {
    plan.kt_kk = KtKkSource::tracking;
    return;
  }
  if (torsion) {
    if (inputs.has(w1k) || inputs.has(w2k)) {
      const auto missing = missing_of(inputs, {w1k, w2k});
      throw InputError(names(missing) + is_are(missing) + ": tracking (37) needs both w1k and w2k");
    }
    plan.kt_kk = KtKkSource::torsion;
    return;
  }
  const auto missing = missing_of(inputs, {w1, w2, w1k, w2k});
  if (missing.size() == 4) {
    throw InputError(
        "no 1 + kT/kK: give the frequencies w1, w2, w1k, w2k (37) (or w1, w2, w1t, w2t for (33)), "
        "or the known constant one_plus_kt_kk");
  }
  throw InputError(names(missing) + is_are(missing) +
                   ": 1 + kT/kK from (37) needs w1, w2, w1k and w2k (with w1t and w2t, (33) needs w1 and w2); "
                   "or give the known constant one_plus_kt_kk instead");
}

void plan_parameter_set(const NorthInputs& inputs, NorthPlan& plan) {
  if (plan.kt_kk == KtKkSource::given) return;  // w1t, w2t already noted as unused
  if (inputs.has(w1t) && inputs.has(w2t)) {
    plan.parameter_set = ParameterSetSource::torsion;
    plan.torsion_cross_check = plan.kt_kk == KtKkSource::tracking;
    if (plan.torsion_cross_check) {
      plan.notes.push_back(
          "1 + kT/kK from tracking (37) is used; (33) from w1t and w2t is shown beside it as a cross-check");
    }
  } else if (inputs.has(w1t)) {
    plan.parameter_set = ParameterSetSource::tracking;
  } else if (inputs.has(w2t)) {
    plan.notes.push_back("w2t not used: the parameter set c1..c4 needs the torsion frequency w1t as well");
  }
}

void plan_c(const NorthInputs& inputs, NorthPlan& plan) {
  const auto settings = present_of(inputs, {alpha_s1, alpha_s2, u1, u2});
  if (inputs.has(c_gon_per_incr)) {
    if (settings.size() == 4) {
      throw InputError(
          "ambiguous: c_gon_per_incr is given and the two settings alpha_s1, alpha_s2, u1, u2 determine C (38) "
          "as well; give either the settings (a calibration) or the known constant");
    }
    plan.c = CSource::given;
    if (!settings.empty()) plan.notes.push_back(names(settings) + " not used: C is given as c_gon_per_incr");
    return;
  }
  if (settings.size() == 4) {
    plan.c = CSource::settings;
    return;
  }
  if (settings.empty()) {
    throw InputError(
        "no scale factor C: give the two settings alpha_s1, alpha_s2, u1, u2 (24), (38), "
        "or the known constant c_gon_per_incr");
  }
  const auto missing = missing_of(inputs, {alpha_s1, alpha_s2, u1, u2});
  throw InputError(names(missing) + is_are(missing) +
                   ": C from two settings (24), (38) needs alpha_s1, alpha_s2, u1 and u2; "
                   "or give the known constant c_gon_per_incr instead");
}

void plan_azimuth(const NorthInputs& inputs, NorthPlan& plan) {
  const auto gyro = present_of(inputs, {t_m, u, alpha_s});
  const auto missing = missing_of(inputs, {t_m, u, alpha_s});
  // t_m alone belongs to the tracking north when that is given.
  const bool t_m_for_tracking = gyro.size() == 1 && inputs.has(t_m) && inputs.has(alpha_s_k) && inputs.has(u_k);
  if (gyro.size() == 3) {
    plan.gyro_north = true;
  } else if (!gyro.empty() && !t_m_for_tracking) {
    throw InputError(names(missing) + is_are(missing) + ": gyro north alpha_K (15) needs t_m, u and alpha_s");
  }
  if (inputs.has(z)) {
    if (!plan.gyro_north) {
      throw InputError("z is given but " + names(missing) + (missing.size() == 1 ? " is" : " are") +
                       " missing: W = Z - alpha_K needs the gyro measurement t_m, u, alpha_s");
    }
    plan.weisung = true;
  } else if (plan.gyro_north) {
    plan.notes.push_back("z not given: W omitted, gyro north alpha_K shown");
  } else {
    plan.notes.push_back("no azimuth measurement (t_m, u, alpha_s, z): alpha_K and W omitted, constants only");
  }

  const auto tracking = present_of(inputs, {alpha_s_k, u_k});
  if (tracking.size() == 2) {
    if (!inputs.has(t_m)) {
      throw InputError("t_m is missing: the tracking north from alpha_s_k and u_k needs the tape zero as (15) does");
    }
    plan.tracking_north = true;
  } else if (!tracking.empty()) {
    const auto lacking = missing_of(inputs, {alpha_s_k, u_k});
    throw InputError(names(lacking) + is_are(lacking) +
                     ": the tracking north needs alpha_s_k (the readings' mean) and u_k (the tracking's mean)");
  }

  const auto e_inputs = present_of(inputs, {e_gon, known_azimuth_gon, known_grid_bearing_gon});
  if (e_inputs.size() > 1) {
    throw InputError("ambiguous: " + names(e_inputs) +
                     " each fix the instrument constant E; give e_gon, or one line of known direction");
  }
  const bool has_gamma = inputs.has(meridian_convergence_gon);
  for (const InputId known : {known_azimuth_gon, known_grid_bearing_gon}) {
    if (!inputs.has(known)) continue;
    if (!plan.weisung) {
      throw InputError(std::string(input_name(known)) +
                       " is given but there is no W to compare it with: E needs t_m, u, alpha_s and z");
    }
    if (known == known_grid_bearing_gon && !has_gamma) {
      throw InputError(
          "known_grid_bearing_gon needs meridian_convergence_gon: the line's azimuth is its grid bearing + gamma");
    }
    plan.e = known == known_azimuth_gon ? ESource::known_azimuth : ESource::known_grid_bearing;
  }
  if (inputs.has(e_gon)) {
    if (plan.weisung) {
      plan.e = ESource::entered;
      plan.azimuth = true;
      plan.grid_bearing = has_gamma;
    } else {
      plan.notes.push_back("e_gon not used: there is no W to correct");
    }
  }
  if (has_gamma && !plan.grid_bearing && plan.e != ESource::known_grid_bearing) {
    plan.notes.push_back("meridian_convergence_gon not used: the grid bearing needs W and the instrument constant E");
  }
}

}  // namespace

NorthPlan plan_north(const NorthInputs& inputs) {
  if (!inputs.scale_sign) {
    throw InputError(
        "scale_sign is missing: +1 if the gyro scale counts in the sense of the total station's circle "
        "(the paper's (12), (13), (15)), -1 if against it");
  }
  if (!inputs.has(latitude_deg)) {
    throw InputError(
        "latitude_deg is missing: the station's geographic latitude in degrees, north positive "
        "(dW_E^0 (60) and the parameter set (30) need it)");
  }
  NorthPlan plan;
  plan_kt_kk(inputs, plan);
  plan_parameter_set(inputs, plan);
  plan_c(inputs, plan);
  plan_azimuth(inputs, plan);
  return plan;
}

}  // namespace gyrod::core::north
