#include "tools/gyroctl/north_sources.hpp"

namespace gyrod::tools::gyroctl {

using core::north::CSource;
using core::north::ESource;
using core::north::KtKkSource;
using core::north::ParameterSetSource;

std::string kt_kk_source_text(const core::north::NorthPlan& plan) {
  switch (plan.kt_kk) {
    case KtKkSource::tracking:
      return "tracking (37): w1, w2, w1k, w2k";
    case KtKkSource::torsion:
      return "tape torsion and pendulum (25)-(28), (33): w1, w2, w1t, w2t";
    case KtKkSource::given:
      break;
  }
  return "given: one_plus_kt_kk";
}

std::string c_source_text(const core::north::NorthPlan& plan) {
  return plan.c == CSource::settings ? "two settings (24), (38): alpha_s1, alpha_s2, u1, u2" : "given: c_gon_per_incr";
}

std::string parameter_set_source_text(const core::north::NorthPlan& plan) {
  switch (plan.parameter_set) {
    case ParameterSetSource::torsion:
      return "(25)-(32): w1t, w2t, w1, w2, latitude_deg";
    case ParameterSetSource::tracking:
      return "w1t with 1 + kT/kK from tracking: (25), (33) for c4, (27), (30), (32)";
    case ParameterSetSource::none:
      break;
  }
  return "";
}

std::string e_source_text(const core::north::NorthPlan& plan) {
  switch (plan.e) {
    case ESource::entered:
      return "given: e_gon";
    case ESource::known_azimuth:
      return "line of known azimuth: E = known_azimuth_gon - W";
    case ESource::known_grid_bearing:
      return "line of known grid bearing: E = known_grid_bearing_gon + meridian_convergence_gon - W";
    case ESource::none:
      break;
  }
  return "";
}

}  // namespace gyrod::tools::gyroctl
