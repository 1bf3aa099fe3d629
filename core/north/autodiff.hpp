#pragma once
// The automatic-differentiation scalar of the first-order propagation: Eigen's
// forward-mode AutoDiffScalar (a value and its gradient over all inputs), exact to
// rounding. Internal to core/north; the model is a template over double and this.

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace gyrod::core::north {

using Dual = Eigen::AutoDiffScalar<Eigen::VectorXd>;

[[nodiscard]] inline double value_of(double x) {
  return x;
}
[[nodiscard]] inline double value_of(const Dual& x) {
  return x.value();
}

}  // namespace gyrod::core::north
