#include "core/north/north_model.hpp"

#include <cmath>

#include "core/north/angle_gon.hpp"
#include "core/north/autodiff.hpp"

namespace gyrod::core::north {

namespace {

struct OutputInfo {
  std::string_view name;
  OutputKind kind;
};

// Indexed by OutputId; the names are the `gyroctl north --json` keys.
constexpr std::array<OutputInfo, kOutputCount> kOutputs{{
    {"one_plus_kt_kk", OutputKind::value},
    {"kt_kk", OutputKind::value},
    {"c_gon_per_incr", OutputKind::value},
    {"c_star_gon_per_incr", OutputKind::value},
    {"dwe0_gon_per_incr", OutputKind::value},
    {"one_plus_kt_kk_torsion", OutputKind::value},
    {"c1_per_s", OutputKind::value},
    {"c2_per_s2", OutputKind::value},
    {"c3_per_s", OutputKind::value},
    {"c4_per_s2", OutputKind::value},
    {"c4t_per_s2", OutputKind::value},
    {"alpha_k_gon", OutputKind::direction},
    {"w_gon", OutputKind::direction},
    {"e_gon", OutputKind::difference},
    {"azimuth_gon", OutputKind::direction},
    {"grid_bearing_gon", OutputKind::direction},
    {"alpha_k_tracking_gon", OutputKind::direction},
    {"alpha_k_difference_gon", OutputKind::difference},
}};

// Shifting by whole circles leaves every derivative alone.
template <class T>
T wrap_direction(T x) {
  x -= kGonPerCircle * std::floor(value_of(x) / kGonPerCircle);
  if (value_of(x) >= kGonPerCircle) x -= kGonPerCircle;
  return x;
}

template <class T>
T wrap_difference(T x) {
  x = wrap_direction(x);
  if (value_of(x) > kGonPerCircle / 2.0) x -= kGonPerCircle;
  return x;
}

template <class T>
T square(const T& x) {
  return x * x;
}

}  // namespace

std::string_view output_name(OutputId id) {
  return kOutputs.at(index(id)).name;
}

OutputKind output_kind(OutputId id) {
  return kOutputs.at(index(id)).kind;
}

template <class T>
OutputValues<T> evaluate_north(const NorthPlan& plan, int scale_sign, const InputValues<T>& x) {
  using std::cos;
  const auto in = [&x](InputId id) -> const T& { return x[index(id)]; };
  OutputValues<T> out;
  const auto put = [&out](OutputId id, const T& v) { out[index(id)] = v; };
  const double sign = scale_sign;
  const T& w1 = in(InputId::w1);
  const T& w2 = in(InputId::w2);
  const T cos_lat = cos(in(InputId::latitude_deg)*kRadPerDeg);

  // Tape torsion and pendulum, gyro not spinning: (25), (26); then (28).
  std::optional<T> c4t;
  std::optional<T> c2;
  std::optional<T> c4;
  if (plan.parameter_set == ParameterSetSource::torsion) {
    c4t = square(in(InputId::w1t));
    c2 = square(in(InputId::w2t));
    c4 = T(square(w1) * square(w2) / *c2);
  }

  // 1 + kT/kK.
  const T q = [&]() -> T {
    switch (plan.kt_kk) {
      case KtKkSource::tracking:  // (37)
        return square(w1) * square(w2) / (square(in(InputId::w1k)) * square(in(InputId::w2k)));
      case KtKkSource::torsion:  // (33)
        return 1.0 + *c4t / (*c4 - *c4t);
      case KtKkSource::given:
        break;
    }
    return in(InputId::one_plus_kt_kk);
  }();
  const T k = q - 1.0;
  if (plan.torsion_cross_check) put(OutputId::one_plus_kt_kk_torsion, 1.0 + *c4t / (*c4 - *c4t));

  // Without the pendulum frequency: c4 from (33) solved for c4, then c2 from (27).
  if (plan.parameter_set == ParameterSetSource::tracking) {
    c4t = square(in(InputId::w1t));
    c4 = T(*c4t * q / k);
    c2 = T(square(w1) * square(w2) / *c4);
  }
  if (plan.parameter_set != ParameterSetSource::none) {
    const T c3 = (*c4 - *c4t) / (kEarthRotationRadS * cos_lat);  // (30)
    const T c1 = (square(w1) + square(w2) - *c2 - *c4) / c3;     // (32), with (31)
    put(OutputId::c1_per_s, c1);
    put(OutputId::c2_per_s2, *c2);
    put(OutputId::c3_per_s, c3);
    put(OutputId::c4_per_s2, *c4);
    put(OutputId::c4t_per_s2, *c4t);
  }

  // C and C* = (1 + kT/kK) C. With scale sign s, (12), (13) read alpha = alpha_s + s C u,
  // and (24) becomes C* = s (alpha_s1 - alpha_s2) / (u2 - u1).
  T c;
  T c_star;
  if (plan.c == CSource::settings) {
    c_star = sign * wrap_difference(T(in(InputId::alpha_s1)-in(InputId::alpha_s2))) /
             (in(InputId::u2)-in(InputId::u1));  // (24)
    c = c_star / q;                              // (38)
  } else {
    c = in(InputId::c_gon_per_incr);
    c_star = q * c;  // (64)
  }
  put(OutputId::one_plus_kt_kk, q);
  put(OutputId::kt_kk, k);
  put(OutputId::c_gon_per_incr, c);
  put(OutputId::c_star_gon_per_incr, c_star);
  put(OutputId::dwe0_gon_per_incr, k * c * cos_lat);  // (60)

  // Tracking north: while the scale zero follows the pointer, the circle readings swing
  // about the scale zero's mean direction alpha_s_k with the pointer at u_k on average, so
  // (15) holds with alpha_s -> alpha_s_k and u -> u_k (docs/north.md, "Tracking north").
  std::optional<T> alpha_k_tracking;
  if (plan.tracking_north) {
    alpha_k_tracking =
        wrap_direction(T(in(InputId::alpha_s_k) + sign * (q * c * in(InputId::u_k)-k * c * in(InputId::t_m))));
    put(OutputId::alpha_k_tracking_gon, *alpha_k_tracking);
  }
  if (!plan.gyro_north) return out;
  // (15), with the scale sign.
  const T alpha_k = wrap_direction(T(in(InputId::alpha_s) + sign * (q * c * in(InputId::u)-k * c * in(InputId::t_m))));
  put(OutputId::alpha_k_gon, alpha_k);
  if (alpha_k_tracking) put(OutputId::alpha_k_difference_gon, wrap_difference(T(alpha_k - *alpha_k_tracking)));
  if (!plan.weisung) return out;
  const T w = wrap_direction(T(in(InputId::z)-alpha_k));  // errata 2: W = Z - alpha_K
  put(OutputId::w_gon, w);

  const T& gamma = in(InputId::meridian_convergence_gon);
  switch (plan.e) {
    case ESource::none:
      return out;
    case ESource::entered:
      put(OutputId::e_gon, wrap_difference(in(InputId::e_gon)));
      break;
    case ESource::known_azimuth:
      put(OutputId::e_gon, wrap_difference(T(in(InputId::known_azimuth_gon)-w)));
      break;
    case ESource::known_grid_bearing:
      put(OutputId::e_gon, wrap_difference(T(in(InputId::known_grid_bearing_gon) + gamma - w)));
      break;
  }
  if (!plan.azimuth) return out;
  const T azimuth = wrap_direction(T(w + *out[index(OutputId::e_gon)]));
  put(OutputId::azimuth_gon, azimuth);
  if (plan.grid_bearing) put(OutputId::grid_bearing_gon, wrap_direction(T(azimuth - gamma)));
  return out;
}

template OutputValues<double> evaluate_north(const NorthPlan&, int, const InputValues<double>&);
template OutputValues<Dual> evaluate_north(const NorthPlan&, int, const InputValues<Dual>&);

}  // namespace gyrod::core::north
