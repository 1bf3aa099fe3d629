#pragma once
// The fit's parameterisation of the signal model (core/oscillation_model.hpp):
//   u(t) = b + d t + e^{lam t} (a1 cos w t + a2 sin w t) + e^{lam2 t} (c1 cos w2 t + c2 sin w2 t)
// with a1 = A cos phi, a2 = -A sin phi as in (42); likewise c1, c2 for the overtone.
// The model is linear in (b, d, a1, a2, c1, c2) and nonlinear only in (lam, w, lam2, w2),
// which keeps the normal equations well behaved; (A, phi) follow with their covariance
// (fit_result_conversion.hpp). Drift and overtone are optional: a FitModel knows which
// parameters are present and where each sits in the parameter vector.

#include <array>

#include <Eigen/Core>

#include "core/oscillation_model.hpp"

namespace gyrod::core::fit {

enum class Param : int {
  mean = 0,      ///< b
  drift,         ///< d
  main_cos,      ///< a1
  main_sin,      ///< a2
  main_damping,  ///< lam
  main_omega,    ///< w
  over_cos,      ///< c1
  over_sin,      ///< c2
  over_damping,  ///< lam2
  over_omega,    ///< w2
};
inline constexpr int kMaxParams = 10;

/// Fixed-capacity vectors and matrices: the per-frame path never allocates.
using ParamVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParams, 1>;
using ParamMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxParams, kMaxParams>;

class FitModel {
 public:
  FitModel() : FitModel(false, false) {}
  FitModel(bool drift, bool overtone);

  [[nodiscard]] bool has_drift() const { return drift_; }
  [[nodiscard]] bool has_overtone() const { return overtone_; }
  [[nodiscard]] int size() const { return size_; }
  /// Index of `p` in the parameter vector, or -1 when the model does not carry it.
  [[nodiscard]] int index(Param p) const { return index_[static_cast<int>(p)]; }
  [[nodiscard]] bool has(Param p) const { return index(p) >= 0; }

  /// u(t) for parameters `x`.
  [[nodiscard]] double value(const ParamVector& x, double t_s) const;
  /// u(t) and the Jacobian row du/dx at t (size() entries written to `row`).
  double value_and_gradient(const ParamVector& x, double t_s, double* row) const;

  /// The mean of u over samples at times of mean t and variance var_t, to second order:
  /// u(t) + u''(t) var_t / 2 (the main term's curvature; the drift has none, and the
  /// fast overtone must be absent: bin means average it away). Fills `row` as
  /// value_and_gradient does (the Jacobian of u(t); the small correction's own
  /// derivative is left out).
  double bin_mean_and_gradient(const ParamVector& x, double t_s, double var_t_s2, double* row) const;

  /// tr(C d2u/dx2) at t, for Box's second-order bias of least squares (the nonlinearity
  /// of the main term only: w and lam). `row` is the Jacobian row at t from
  /// value_and_gradient, which holds every factor needed.
  [[nodiscard]] double curvature_trace(const ParamMatrix& c, const double* row, double t_s) const;

  /// x of this model holding the parameters `x` of model `from`; parameters `from`
  /// lacks are zero.
  [[nodiscard]] ParamVector convert(const FitModel& from, const ParamVector& x) const;

  /// The same signal as a core::OscillationModel (amplitude/phase form).
  [[nodiscard]] OscillationModel to_oscillation_model(const ParamVector& x) const;

 private:
  bool drift_;
  bool overtone_;
  int size_ = 0;
  std::array<int, kMaxParams> index_{};
};

}  // namespace gyrod::core::fit
