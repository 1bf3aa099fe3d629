#pragma once
// Solving the (small) normal equations of the fit: the information matrix M is scaled to
// unit diagonal first, so that parameters of very different units (incr, rad/s, 1/s)
// do not spoil the Cholesky factorisation. Fixed capacity: never allocates.

#include "core/fit/fit_model.hpp"

namespace gyrod::core::fit {

/// Solves (M + mu diag(M)) step = rhs; with `covariance` also returns M^{-1} (undamped).
/// False when M is not positive definite to working precision.
bool solve_normal_equations(const ParamMatrix& information, const ParamVector& rhs, double damping_mu,
                            ParamVector& step, ParamMatrix* covariance);

}  // namespace gyrod::core::fit
