#include "core/fit/least_squares.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <unsupported/Eigen/NonLinearOptimization>

namespace gyrod::core::fit {

PriorRows PriorRows::from_config(const FitModel& model, const FitConfig& config) {
  PriorRows p;
  if (config.omega_prior_rad_s) {
    p.rows[static_cast<std::size_t>(p.count++)] = {model.index(Param::main_omega), config.omega_prior_rad_s->value,
                                                   config.omega_prior_rad_s->sigma};
  }
  if (config.damping_prior_per_s) {
    p.rows[static_cast<std::size_t>(p.count++)] = {model.index(Param::main_damping), config.damping_prior_per_s->value,
                                                   config.damping_prior_per_s->sigma};
  }
  return p;
}

void PriorRows::add_information(ParamMatrix& information) const {
  for (int k = 0; k < count; ++k) {
    const Row& r = rows[static_cast<std::size_t>(k)];
    information(r.index, r.index) += 1.0 / (r.sigma * r.sigma);
  }
}

double PriorRows::chi_square(const ParamVector& x) const {
  double sum = 0.0;
  for (int k = 0; k < count; ++k) {
    const Row& r = rows[static_cast<std::size_t>(k)];
    const double z = (x[r.index] - r.mean) / r.sigma;
    sum += z * z;
  }
  return sum;
}

namespace {

// The functor Eigen's MINPACK port expects: residuals and their Jacobian.
struct Residuals {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  const FitModel& model;
  const WeightedSamples& data;
  const PriorRows& priors;
  double noise_sigma;

  [[nodiscard]] int inputs() const { return model.size(); }
  [[nodiscard]] int values() const { return static_cast<int>(data.t_s.size()) + priors.count; }
  [[nodiscard]] double root_weight(std::size_t i) const {
    return data.weight.empty() ? 1.0 : std::sqrt(data.weight[i]);
  }

  int operator()(const Eigen::VectorXd& xv, Eigen::VectorXd& f) const {
    const ParamVector x = xv;
    const std::size_t n = data.t_s.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double w = root_weight(i);
      f[static_cast<Eigen::Index>(i)] = w == 0.0 ? 0.0 : w * (model.value(x, data.t_s[i]) - data.u_incr[i]);
    }
    for (int k = 0; k < priors.count; ++k) {
      const auto& r = priors.rows[static_cast<std::size_t>(k)];
      f[static_cast<Eigen::Index>(n) + k] = noise_sigma * (x[r.index] - r.mean) / r.sigma;
    }
    return 0;
  }

  int df(const Eigen::VectorXd& xv, Eigen::MatrixXd& jac) const {
    const ParamVector x = xv;
    const std::size_t n = data.t_s.size();
    std::array<double, kMaxParams> row{};
    jac.setZero();
    for (std::size_t i = 0; i < n; ++i) {
      const double w = root_weight(i);
      if (w == 0.0) continue;
      model.value_and_gradient(x, data.t_s[i], row.data());
      for (int j = 0; j < model.size(); ++j)
        jac(static_cast<Eigen::Index>(i), j) = w * row[static_cast<std::size_t>(j)];
    }
    for (int k = 0; k < priors.count; ++k) {
      const auto& r = priors.rows[static_cast<std::size_t>(k)];
      jac(static_cast<Eigen::Index>(n) + k, r.index) = noise_sigma / r.sigma;
    }
    return 0;
  }
};

}  // namespace

LevenbergMarquardtResult levenberg_marquardt(const FitModel& model, const WeightedSamples& data,
                                             const PriorRows& priors, double noise_sigma_incr, const ParamVector& start,
                                             int max_evaluations) {
  LevenbergMarquardtResult out;
  out.x = start;
  Residuals functor{model, data, priors, noise_sigma_incr};
  if (functor.values() < functor.inputs()) return out;
  Eigen::LevenbergMarquardt<Residuals> lm(functor);
  lm.parameters.ftol = 1e-14;
  lm.parameters.xtol = 1e-12;
  lm.parameters.maxfev = max_evaluations;
  Eigen::VectorXd x = start;
  const auto status = lm.minimize(x);
  out.x = x;
  out.iterations = static_cast<int>(lm.iter);
  out.evaluations = static_cast<int>(lm.nfev);
  out.status = static_cast<int>(status);
  using S = Eigen::LevenbergMarquardtSpace::Status;
  const bool converged = status == S::RelativeReductionTooSmall || status == S::RelativeErrorTooSmall ||
                         status == S::RelativeErrorAndReductionTooSmall || status == S::CosinusTooSmall ||
                         status == S::FtolTooSmall || status == S::XtolTooSmall || status == S::GtolTooSmall;
  out.ok = converged && x.allFinite();
  return out;
}

DataNormalMatrix data_normal_matrix(const FitModel& model, const WeightedSamples& data, const ParamVector& x) {
  DataNormalMatrix out;
  const int p = model.size();
  out.jtwj.setZero(p, p);
  std::array<double, kMaxParams> row{};
  for (std::size_t i = 0; i < data.t_s.size(); ++i) {
    const double w = data.weight.empty() ? 1.0 : data.weight[i];
    if (w == 0.0) continue;
    const double r = data.u_incr[i] - model.value_and_gradient(x, data.t_s[i], row.data());
    for (int a = 0; a < p; ++a) {
      for (int b = 0; b <= a; ++b)
        out.jtwj(a, b) += w * row[static_cast<std::size_t>(a)] * row[static_cast<std::size_t>(b)];
    }
    out.weighted_square_sum += w * r * r;
    out.weight_sum += w;
  }
  out.jtwj.triangularView<Eigen::StrictlyUpper>() = out.jtwj.transpose();
  return out;
}

ParamVector least_squares_bias(const FitModel& model, const WeightedSamples& data, const ParamVector& x,
                               const ParamMatrix& covariance, double noise_variance) {
  const int p = model.size();
  ParamVector sum = ParamVector::Zero(p);
  std::array<double, kMaxParams> row{};
  for (std::size_t i = 0; i < data.t_s.size(); ++i) {
    const double w = data.weight.empty() ? 1.0 : data.weight[i];
    if (w == 0.0) continue;
    (void)model.value_and_gradient(x, data.t_s[i], row.data());
    const double d = model.curvature_trace(covariance, row.data(), data.t_s[i]);
    for (int k = 0; k < p; ++k) sum[k] += w * d * row[static_cast<std::size_t>(k)];
  }
  return -0.5 / noise_variance * (covariance * sum);
}

}  // namespace gyrod::core::fit
