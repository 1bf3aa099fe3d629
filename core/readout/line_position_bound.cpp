#include "core/readout/line_position_bound.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/readout/line_profile_model.hpp"

namespace gyrod::core::readout {

LineBound line_position_bound(const LineBoundScene& scene) {
  if (!(scene.sigma_px > 0.0) || !(scene.noise_dn > 0.0) || scene.rows < 1 || !(scene.contrast_dn > 0.0) ||
      !(scene.ground_dn >= 0.0) || (scene.polarity == Polarity::dark && !(scene.ground_dn > 0.0))) {
    throw InputError(
        "line position bound: need sigma_px > 0, noise_dn > 0, rows >= 1, contrast_dn > 0 and ground_dn > 0 (dark)");
  }
  const int half = scene.half_window_px > 0 ? scene.half_window_px : static_cast<int>(std::ceil(8.0 * scene.sigma_px));
  const int centre = static_cast<int>(std::lround(scene.centre_px));
  const int first = centre - half;
  const int count = 2 * half + 1;

  LineParams p;
  p.ground = scene.ground_dn;
  p.slope = scene.slope_dn_per_px;
  p.centre_px = scene.centre_px;
  p.sigma_px = scene.sigma_px;
  const double x_ref = centre;
  if (scene.polarity == Polarity::dark) {
    p.strength = scene.contrast_dn / (scene.ground_dn + scene.slope_dn_per_px * (scene.centre_px - x_ref));
  } else {
    p.strength = scene.contrast_dn;
  }
  std::vector<double> shape;
  if (scene.ground_shape) {
    for (int i = 0; i < count; ++i) shape.push_back(scene.ground_shape(first + i));
  }
  std::vector<double> value(static_cast<std::size_t>(count));
  std::vector<std::array<double, LineParams::kCount>> jacobian(static_cast<std::size_t>(count));
  evaluate_line_model(p, scene.polarity, x_ref, first, count, shape, value, jacobian);

  using Matrix = Eigen::Matrix<double, LineParams::kCount, LineParams::kCount>;
  using Vector = Eigen::Matrix<double, LineParams::kCount, 1>;
  Matrix fisher = Matrix::Zero();
  int used = 0;
  for (int i = 0; i < count; ++i) {
    const int column = first + i;
    if (std::find(scene.masked_columns.begin(), scene.masked_columns.end(), column) != scene.masked_columns.end()) {
      continue;
    }
    const Eigen::Map<const Vector> row(jacobian[static_cast<std::size_t>(i)].data());
    fisher += row * row.transpose();
    ++used;
  }
  if (used <= LineParams::kCount) {
    throw InputError("line position bound: fewer usable columns than model parameters");
  }
  const double column_variance = scene.noise_dn * scene.noise_dn / scene.rows;
  fisher /= column_variance;

  LineBound bound;
  bound.columns = used;
  const Eigen::FullPivLU<Matrix> lu(fisher);
  bound.full_px = lu.isInvertible() ? std::sqrt(lu.inverse()(kIndexCentre, kIndexCentre)) : HUGE_VAL;
  bound.centre_only_px = 1.0 / std::sqrt(fisher(kIndexCentre, kIndexCentre));
  bound.approximation_px = std::sqrt(2.0 * scene.sigma_px / std::sqrt(3.14159265358979323846)) *
                           std::sqrt(column_variance) / scene.contrast_dn;
  return bound;
}

}  // namespace gyrod::core::readout
