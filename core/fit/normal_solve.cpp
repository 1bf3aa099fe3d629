#include "core/fit/normal_solve.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace gyrod::core::fit {

bool solve_normal_equations(const ParamMatrix& information, const ParamVector& rhs, double damping_mu,
                            ParamVector& step, ParamMatrix* covariance) {
  const auto p = information.rows();
  // Plain loops: GCC 12 warns falsely about vectorised reductions over fixed-capacity vectors.
  ParamVector scale(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const double d = information(i, i);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    scale[i] = 1.0 / std::sqrt(d);
  }
  ParamMatrix scaled = scale.asDiagonal() * information * scale.asDiagonal();
  // Cholesky of the unit-diagonal matrix; a pivot below ~1e-14 means the parameters are
  // linearly dependent to working precision (e.g. b and A before the swing turns).
  Eigen::LLT<ParamMatrix> llt(scaled);
  if (llt.info() != Eigen::Success) return false;
  for (Eigen::Index i = 0; i < p; ++i) {
    if (!(llt.matrixLLT()(i, i) > 1e-7)) return false;  // pivot^2 ~ 1e-14
  }
  const ParamVector scaled_rhs = scale.cwiseProduct(rhs);
  if (damping_mu > 0.0) {
    scaled.diagonal().array() += damping_mu;
    Eigen::LLT<ParamMatrix> damped(scaled);
    if (damped.info() != Eigen::Success) return false;
    step = scale.cwiseProduct(damped.solve(scaled_rhs));
  } else {
    step = scale.cwiseProduct(llt.solve(scaled_rhs));
  }
  if (covariance != nullptr) {
    *covariance = ParamMatrix::Identity(p, p);
    llt.solveInPlace(*covariance);
    *covariance = scale.asDiagonal() * (*covariance) * scale.asDiagonal();
  }
  return step.allFinite();
}

}  // namespace gyrod::core::fit
