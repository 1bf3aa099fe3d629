#include "core/fit/normal_equations.hpp"

#include <cmath>

namespace gyrod::core::fit {

void NormalEquations::reset(int size) {
  size_ = size;
  hessian_.setZero(size, size);
  gradient_.setZero(size);
  square_sum_ = 0.0;
  loss_sum_ = 0.0;
  weight_sum_ = 0.0;
  used_ = 0;
  rejected_ = 0;
  pending_ = 0;
}

void NormalEquations::add(const double* jacobian_row, double residual_incr, double weight, double loss_incr2) {
  const double root = std::sqrt(weight);
  for (int j = 0; j < size_; ++j) rows_(pending_, j) = root * jacobian_row[j];
  residuals_[pending_] = root * residual_incr;
  square_sum_ += weight * residual_incr * residual_incr;
  loss_sum_ += loss_incr2;
  weight_sum_ += weight;
  ++used_;
  if (++pending_ == kBlock) flush();
}

void NormalEquations::flush() const {
  if (pending_ == 0) return;
  const auto rows = rows_.topLeftCorner(pending_, size_);
  hessian_.noalias() += rows.transpose() * rows;
  gradient_.noalias() += rows.transpose() * residuals_.head(pending_);
  pending_ = 0;
}

}  // namespace gyrod::core::fit
