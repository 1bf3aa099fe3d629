#pragma once
// Nonlinear least squares of the fit model on weighted samples, with Gaussian priors as
// pseudo-observations, by Eigen's Levenberg-Marquardt (the MINPACK port in
// unsupported/Eigen/NonLinearOptimization). Used by the batch fit on the real timestamps
// and, on bin means, to polish start values. The cost is
//   sum_i w_i (u_i - f(t_i; x))^2 / s^2 + sum_k (x_k - p_k)^2 / sigma_k^2
// with s the noise sigma (the priors are absolute; the data are scaled by the residuals).

#include <array>
#include <span>

#include "core/fit/fit_config.hpp"
#include "core/fit/fit_model.hpp"

namespace gyrod::core::fit {

/// Priors of FitConfig as rows (x[index] - mean) / sigma.
struct PriorRows {
  struct Row {
    int index = 0;
    double mean = 0.0;
    double sigma = 1.0;
  };
  std::array<Row, 2> rows{};
  int count = 0;

  [[nodiscard]] static PriorRows from_config(const FitModel& model, const FitConfig& config);
  /// Adds the priors' information diag(1/sigma^2) to `information`.
  void add_information(ParamMatrix& information) const;
  /// sum (x - p)^2 / sigma^2.
  [[nodiscard]] double chi_square(const ParamVector& x) const;
};

struct WeightedSamples {
  std::span<const double> t_s;
  std::span<const double> u_incr;
  std::span<const double> weight;  ///< empty: all weights 1
};

struct LevenbergMarquardtResult {
  ParamVector x;
  int iterations = 0;
  int evaluations = 0;
  int status = 0;   ///< Eigen::LevenbergMarquardtSpace::Status
  bool ok = false;  ///< converged by one of MINPACK's tolerance tests with finite parameters
};

[[nodiscard]] LevenbergMarquardtResult levenberg_marquardt(const FitModel& model, const WeightedSamples& data,
                                                           const PriorRows& priors, double noise_sigma_incr,
                                                           const ParamVector& start, int max_evaluations = 400);

/// J^T W J (the data's information times s^2), sum w r^2 and sum w at x.
struct DataNormalMatrix {
  ParamMatrix jtwj;
  double weighted_square_sum = 0.0;
  double weight_sum = 0.0;
};
[[nodiscard]] DataNormalMatrix data_normal_matrix(const FitModel& model, const WeightedSamples& data,
                                                  const ParamVector& x);

/// Box's (1971) second-order bias of the weighted least-squares estimate at x:
/// -1/2 (C / s^2) sum w J tr(C H_i), C the covariance, s^2 the noise variance.
[[nodiscard]] ParamVector least_squares_bias(const FitModel& model, const WeightedSamples& data, const ParamVector& x,
                                             const ParamMatrix& covariance, double noise_variance);

}  // namespace gyrod::core::fit
