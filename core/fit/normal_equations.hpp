#pragma once
// Moment sums of a linearised least-squares problem at a fixed linearisation point x0:
//   H = sum w J J^T,  g = sum w r J,  S = sum w r^2,  C = sum rho(r)
// with J the Jacobian row and r = u - f(t; x0) of every sample. Adding a sample is
// O(p^2) and bounded; rows are buffered and folded in blocks (one small matrix product)
// so a long pass runs at SIMD speed. Fixed capacity: never allocates.

#include <cstdint>

#include <Eigen/Core>

#include "core/fit/fit_model.hpp"

namespace gyrod::core::fit {

class NormalEquations {
 public:
  void reset(int size);

  /// One sample: Jacobian row (size() entries), residual, robust weight and loss.
  void add(const double* jacobian_row, double residual_incr, double weight, double loss_incr2);
  /// A sample that the robust loss rejected: counts, and adds its (constant) loss.
  void add_rejected(double loss_incr2) {
    ++rejected_;
    loss_sum_ += loss_incr2;
  }

  [[nodiscard]] int size() const { return size_; }
  /// H and g including every sample added so far.
  [[nodiscard]] const ParamMatrix& hessian() const {
    flush();
    return hessian_;
  }
  [[nodiscard]] const ParamVector& gradient() const {
    flush();
    return gradient_;
  }
  [[nodiscard]] double weighted_square_sum() const { return square_sum_; }  ///< S
  [[nodiscard]] double loss_sum() const { return loss_sum_; }               ///< C
  [[nodiscard]] double weight_sum() const { return weight_sum_; }
  [[nodiscard]] std::int64_t used() const { return used_; }
  [[nodiscard]] std::int64_t rejected() const { return rejected_; }

 private:
  static constexpr int kBlock = 64;
  /// Folds the pending rows into H and g: a cache flush, hence const.
  void flush() const;

  int size_ = 0;
  mutable ParamMatrix hessian_;
  mutable ParamVector gradient_;
  double square_sum_ = 0.0;
  double loss_sum_ = 0.0;
  double weight_sum_ = 0.0;
  std::int64_t used_ = 0;
  std::int64_t rejected_ = 0;

  // Pending rows, scaled by sqrt(w), and the scaled residuals.
  Eigen::Matrix<double, kBlock, kMaxParams> rows_;
  Eigen::Matrix<double, kBlock, 1> residuals_;
  mutable int pending_ = 0;
};

}  // namespace gyrod::core::fit
