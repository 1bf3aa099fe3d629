#include "core/readout/line_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>

namespace gyrod::core::readout {

namespace {

constexpr int kP = LineParams::kCount;
using Matrix = Eigen::Matrix<double, kP, kP>;
using Vector = Eigen::Matrix<double, kP, 1>;
using JacobianRow = std::array<double, kP>;

struct Workspace {
  std::array<double, kMaxFitColumns> value{};
  std::array<JacobianRow, kMaxFitColumns> jacobian{};
};

// Sum of squared residuals and, optionally, the normal equations J^T J and J^T r.
double accumulate(const LineFitRequest& rq, const LineParams& p, double x_ref, int n, Workspace& ws, Matrix* normal,
                  Vector* gradient) {
  std::span<JacobianRow> jac;
  if (normal != nullptr) {
    jac = std::span<JacobianRow>(ws.jacobian.data(), static_cast<std::size_t>(n));
  }
  evaluate_line_model(p, rq.polarity, x_ref, rq.first_column, n, rq.shape, std::span<double>(ws.value.data(), n), jac);
  double rss = 0.0;
  if (normal != nullptr) {
    normal->setZero();
    gradient->setZero();
  }
  for (int i = 0; i < n; ++i) {
    if (rq.use[i] == 0) {
      continue;
    }
    const double r = rq.profile[i] - ws.value[i];
    rss += r * r;
    if (normal != nullptr) {
      const Eigen::Map<const Vector> row(ws.jacobian[i].data());
      normal->selfadjointView<Eigen::Upper>().rankUpdate(row);
      *gradient += row * r;
    }
  }
  if (normal != nullptr) {
    *normal = normal->selfadjointView<Eigen::Upper>();
  }
  return rss;
}

// Start values for the ground and strength at a given centre and sigma: the linear
// least-squares fit of a + b u +- q g (exact for bright polarity; for dark k = q / a).
bool linear_start(const LineFitRequest& rq, LineParams& p, double x_ref, int n) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    if (rq.use[i] == 0) {
      continue;
    }
    const double column = rq.first_column + i;
    const double g = pixel_integrated_line(column, p.centre_px, p.sigma_px);
    const double beta = rq.shape.empty() || rq.polarity != Polarity::dark ? 1.0 : rq.shape[i];
    // Dark: m ~ beta (a + b u) - q beta g, linear in (a, b, q).
    const Eigen::Vector3d row(beta, beta * (column - x_ref), beta * g);
    normal += row * row.transpose();
    rhs += row * rq.profile[i];
  }
  const Eigen::LDLT<Eigen::Matrix3d> solver(normal);
  if (solver.info() != Eigen::Success || !solver.isPositive()) {
    return false;
  }
  const Eigen::Vector3d x = solver.solve(rhs);
  if (!x.allFinite()) {
    return false;
  }
  p.ground = x[0];
  p.slope = x[1];
  if (rq.polarity == Polarity::dark) {
    if (x[0] <= 0.0) {
      return false;
    }
    p.strength = -x[2] / x[0];
  } else {
    p.strength = x[2];
  }
  return true;
}

}  // namespace

LineFitResult fit_line_profile(const LineFitRequest& rq) {
  LineFitResult result;
  const int n = static_cast<int>(std::min(rq.profile.size(), rq.use.size()));
  if (n < 8 || n > kMaxFitColumns || !(rq.sigma_guess_px > 0.0)) {
    return result;
  }
  int used = 0;
  for (int i = 0; i < n; ++i) used += rq.use[i] != 0 ? 1 : 0;
  result.columns_used = used;
  if (used < 8) {
    return result;
  }
  const double x_ref = std::round(rq.centre_guess_px);
  result.x_ref = x_ref;
  const double first = rq.first_column;
  const double last = rq.first_column + n - 1;
  const double sigma_max = 0.5 * n;

  LineParams p;
  p.centre_px = rq.centre_guess_px;
  p.sigma_px = rq.sigma_guess_px;
  if (!linear_start(rq, p, x_ref, n)) {
    return result;
  }

  Workspace ws;
  Matrix normal;
  Vector gradient;
  double rss = accumulate(rq, p, x_ref, n, ws, &normal, &gradient);
  double lambda = 1e-3;
  bool converged = false;
  int iteration = 0;
  for (; iteration < rq.max_iterations && !converged; ++iteration) {
    bool stepped = false;
    while (lambda < 1e10) {
      Matrix damped = normal;
      damped.diagonal() += lambda * normal.diagonal().cwiseMax(1e-12);
      const Eigen::LDLT<Matrix> solver(damped);
      const Vector step = solver.solve(gradient);
      if (solver.info() != Eigen::Success || !step.allFinite()) {
        lambda *= 10.0;
        continue;
      }
      if (std::abs(step[kIndexCentre]) < 1e-7 && std::abs(step[kIndexSigma]) < 1e-7 && lambda < 1e-2) {
        converged = true;  // at the minimum: further steps only shuffle rounding errors
        stepped = true;
        break;
      }
      LineParams trial = p;
      trial.ground += step[kIndexGround];
      trial.slope += step[kIndexSlope];
      trial.strength += step[kIndexStrength];
      trial.centre_px += step[kIndexCentre];
      trial.sigma_px += step[kIndexSigma];
      const bool inside = trial.sigma_px > 0.1 && trial.sigma_px < sigma_max && trial.centre_px > first - 0.5 &&
                          trial.centre_px < last + 0.5;
      Matrix trial_normal;
      Vector trial_gradient;
      const double trial_rss = inside ? accumulate(rq, trial, x_ref, n, ws, &trial_normal, &trial_gradient) : HUGE_VAL;
      if (trial_rss <= rss) {
        p = trial;
        rss = trial_rss;
        normal = trial_normal;
        gradient = trial_gradient;
        lambda = std::max(lambda * 0.2, 1e-9);
        stepped = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!stepped) {
      break;  // no downhill step at any damping: stuck, not converged
    }
  }
  result.iterations = iteration;
  result.params = p;
  const int dof = used - kP;
  result.rms_dn = std::sqrt(rss / used);
  result.contrast_dn = p.contrast_dn(rq.polarity, x_ref);

  const Eigen::LDLT<Matrix> solver(normal);
  if (!converged || dof <= 0 || solver.info() != Eigen::Success || !solver.isPositive()) {
    return result;
  }
  const Matrix unit_covariance = solver.solve(Matrix::Identity());
  result.residual_variance = rss / dof;
  result.centre_sd_unit_px = std::sqrt(std::max(0.0, unit_covariance(kIndexCentre, kIndexCentre)));
  result.centre_sd_px = result.centre_sd_unit_px * std::sqrt(result.residual_variance);
  result.sigma_sd_px = std::sqrt(std::max(0.0, unit_covariance(kIndexSigma, kIndexSigma) * result.residual_variance));
  result.converged = std::isfinite(result.centre_sd_px) && p.centre_px >= first && p.centre_px <= last;
  return result;
}

}  // namespace gyrod::core::readout
