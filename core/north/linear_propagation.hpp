#pragma once
// First-order (Gaussian) propagation of independent input uncertainties, the paper's
// (51)-(58), with the exact Jacobian of the whole chain from automatic differentiation
// rather than the printed partial derivatives (errata 3).

#include <Eigen/Core>

#include "core/north/north_model.hpp"

namespace gyrod::core::north {

struct Linearization {
  OutputValues<double> values;
  /// d(output i)/d(input j), kOutputCount x kInputCount; rows of absent outputs are 0.
  Eigen::MatrixXd jacobian;
};

/// The results and their exact Jacobian at the input values x.
[[nodiscard]] Linearization linearize_north(const NorthPlan& plan, int scale_sign, const InputValues<double>& x);

/// sigma_i = sqrt(sum_j (J_ij s_j)^2) for independent inputs with sigmas s.
[[nodiscard]] Eigen::VectorXd propagate_sigmas(const Eigen::MatrixXd& jacobian, const InputValues<double>& sigmas);

}  // namespace gyrod::core::north
