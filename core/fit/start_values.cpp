#include "core/fit/start_values.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace gyrod::core::fit {

std::string_view to_string(StartFailure failure) {
  switch (failure) {
    case StartFailure::none:
      return "none";
    case StartFailure::too_few_bins:
      return "too few bin means for the linear prediction (44)";
    case StartFailure::no_oscillation:
      return "the linear prediction (44) finds no oscillatory root";
    case StartFailure::singular:
      return "the start-value equations are singular (constant input?)";
  }
  return "unknown";
}

namespace {

constexpr int kMinRows = 6;

using Small = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;

/// The leading cols x cols system, or nullopt when it is singular to `relative_pivot`
/// (diagonally scaled, so that units do not matter).
std::optional<Small> solve_small(const Eigen::Matrix4d& normal, const Eigen::Vector4d& rhs, int cols,
                                 double relative_pivot) {
  using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  SmallMatrix a = normal.topLeftCorner(cols, cols);
  Small scale(cols);
  for (int i = 0; i < cols; ++i) {
    if (!(a(i, i) > 0.0)) return std::nullopt;
    scale[i] = 1.0 / std::sqrt(a(i, i));
  }
  a = scale.asDiagonal() * a * scale.asDiagonal();
  Eigen::LDLT<SmallMatrix> solver(a);
  if (solver.info() != Eigen::Success || !solver.isPositive()) return std::nullopt;
  for (int i = 0; i < cols; ++i) {
    if (!(solver.vectorD()[i] > relative_pivot)) return std::nullopt;
  }
  const Small b = scale.cwiseProduct(rhs.head(cols));
  Small x = scale.cwiseProduct(solver.solve(b));
  if (!x.allFinite()) return std::nullopt;
  return x;
}

void fail(StartFailure* out, StartFailure why) {
  if (out != nullptr) *out = why;
}

}  // namespace

double start_bin_length_s(double nominal_period_s, double frame_interval_s) {
  const double frames = std::max(1.0, std::round(nominal_period_s / 64.0 / frame_interval_s));
  return frames * frame_interval_s;
}

std::optional<LinearPrediction> linear_prediction(const BinMeans& bins, double nominal_period_s, bool with_drift,
                                                  StartFailure* failure) {
  fail(failure, StartFailure::none);
  const int k_bins = bins.size();
  // One lag ~ 1/8 of the nominal period (w L B ~ 0.8 rad), shorter while few bins exist.
  const double wanted = nominal_period_s / 8.0 / bins.bin_s();
  int lag = std::max(1, static_cast<int>(std::lround(wanted)));
  lag = std::min(lag, (k_bins - kMinRows) / 2);
  if (lag < 1) {
    fail(failure, StartFailure::too_few_bins);
    return std::nullopt;
  }
  // Centre the values (offsets do not change x1, x2) and scale time, for conditioning.
  double mean = 0.0;
  double filled = 0.0;
  for (int k = 0; k < k_bins; ++k) {
    if (bins[k].count > 0) {
      mean += bins[k].mean_u_incr();
      filled += 1.0;
    }
  }
  mean /= std::max(filled, 1.0);
  const int cols = with_drift ? 4 : 3;
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  int rows = 0;
  for (int k = 0; k + 2 * lag < k_bins; ++k) {
    const auto& b0 = bins[k];
    const auto& b1 = bins[k + lag];
    const auto& b2 = bins[k + 2 * lag];
    if (b0.count <= 0 || b1.count <= 0 || b2.count <= 0) continue;  // a gap
    Eigen::Vector4d a(b1.mean_u_incr() - mean, b0.mean_u_incr() - mean, 1.0, (k - 0.5 * k_bins) / std::max(k_bins, 1));
    const double y = b2.mean_u_incr() - mean;
    normal.topLeftCorner(cols, cols) += a.head(cols) * a.head(cols).transpose();
    rhs.head(cols) += y * a.head(cols);
    ++rows;
  }
  if (rows < kMinRows + cols - 3) {
    fail(failure, StartFailure::too_few_bins);
    return std::nullopt;
  }
  const auto x = solve_small(normal, rhs, cols, 1e-12);
  if (!x) {
    fail(failure, StartFailure::singular);
    return std::nullopt;
  }
  const double x1 = (*x)[0];
  const double x2 = (*x)[1];
  // x1 = 2 e^a cos m, x2 = -e^{2a} (44).
  if (!(x2 < 0.0)) {
    fail(failure, StartFailure::no_oscillation);
    return std::nullopt;
  }
  const double growth = std::sqrt(-x2);
  const double cos_mu = x1 / (2.0 * growth);
  if (!(std::abs(cos_mu) < 1.0)) {
    fail(failure, StartFailure::no_oscillation);
    return std::nullopt;
  }
  const double step_s = lag * bins.bin_s();
  LinearPrediction lp;
  lp.omega_rad_s = std::acos(cos_mu) / step_s;
  lp.damping_per_s = std::log(growth) / step_s;
  lp.lag_bins = lag;
  // An envelope changing by more than e per radian of phase is no oscillation.
  if (!(std::abs(lp.damping_per_s) < lp.omega_rad_s)) {
    fail(failure, StartFailure::no_oscillation);
    return std::nullopt;
  }
  return lp;
}

std::optional<ParamVector> linear_parameters(const BinMeans& bins, const FitModel& model, double omega_rad_s,
                                             double damping_per_s) {
  const int cols = model.has_drift() ? 4 : 3;
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  int filled = 0;
  for (int k = 0; k < bins.size(); ++k) {
    const auto& b = bins[k];
    if (b.count <= 0) continue;
    const double t = b.mean_t_s();
    const double e = std::exp(damping_per_s * t);
    Eigen::Vector4d a;
    a << 1.0, e * std::cos(omega_rad_s * t), e * std::sin(omega_rad_s * t), t;
    normal.topLeftCorner(cols, cols) += b.count * a.head(cols) * a.head(cols).transpose();
    rhs.head(cols) += b.count * b.mean_u_incr() * a.head(cols);
    ++filled;
  }
  if (filled < cols + 1) return std::nullopt;
  const auto solved = solve_small(normal, rhs, cols, 1e-13);
  if (!solved) return std::nullopt;
  const Small& c = *solved;
  ParamVector x = ParamVector::Zero(model.size());
  x[model.index(Param::mean)] = c[0];
  x[model.index(Param::main_cos)] = c[1];
  x[model.index(Param::main_sin)] = c[2];
  if (model.has_drift()) x[model.index(Param::drift)] = c[3];
  x[model.index(Param::main_damping)] = damping_per_s;
  x[model.index(Param::main_omega)] = omega_rad_s;
  return x;
}

std::optional<ParamVector> start_values(const BinMeans& bins, const FitModel& model, const FitConfig& config,
                                        StartFailure* failure) {
  fail(failure, StartFailure::none);
  double omega = 0.0;
  double damping = 0.0;
  if (config.omega_prior_rad_s) {
    // An earlier measurement of the same instrument beats (44) on a partial period.
    omega = config.omega_prior_rad_s->value;
    damping = config.damping_prior_per_s ? config.damping_prior_per_s->value : 0.0;
  } else {
    const auto lp = linear_prediction(bins, config.nominal_period_s, model.has_drift(), failure);
    if (!lp) return std::nullopt;
    omega = lp->omega_rad_s;
    damping = config.damping_prior_per_s ? config.damping_prior_per_s->value : lp->damping_per_s;
  }
  auto x = linear_parameters(bins, model, omega, damping);
  if (!x) fail(failure, StartFailure::singular);
  return x;
}

}  // namespace gyrod::core::fit
