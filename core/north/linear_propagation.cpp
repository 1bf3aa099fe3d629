#include "core/north/linear_propagation.hpp"

#include "core/north/autodiff.hpp"

namespace gyrod::core::north {

Linearization linearize_north(const NorthPlan& plan, int scale_sign, const InputValues<double>& x) {
  const auto n = static_cast<Eigen::Index>(kInputCount);
  InputValues<Dual> seeded;
  for (std::size_t j = 0; j < kInputCount; ++j) {
    seeded[j] = Dual(x[j], n, static_cast<Eigen::Index>(j));  // value with gradient e_j
  }
  const OutputValues<Dual> y = evaluate_north(plan, scale_sign, seeded);
  Linearization result;
  result.jacobian = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(kOutputCount), n);
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    if (!y[i]) continue;
    result.values[i] = y[i]->value();
    // An output that does not depend on any input (a constant) has no derivatives.
    if (y[i]->derivatives().size() == n) result.jacobian.row(static_cast<Eigen::Index>(i)) = y[i]->derivatives();
  }
  return result;
}

Eigen::VectorXd propagate_sigmas(const Eigen::MatrixXd& jacobian, const InputValues<double>& sigmas) {
  const Eigen::Map<const Eigen::VectorXd> s(sigmas.data(), static_cast<Eigen::Index>(sigmas.size()));
  return (jacobian * s.asDiagonal()).rowwise().norm();
}

}  // namespace gyrod::core::north
