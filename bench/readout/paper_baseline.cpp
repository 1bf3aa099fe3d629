#include "bench/readout/paper_baseline.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>
#include <unsupported/Eigen/NonLinearOptimization>

namespace gyrod::bench {

namespace {

constexpr int kTemplateWidth = 21;
constexpr int kHalf = kTemplateWidth / 2;

// m(x) = d - A exp(-(x - c)^2 / (2 s^2)), parameters (d, A, c, s).
struct GaussianResidual {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };

  std::vector<double> x;
  std::vector<double> y;

  [[nodiscard]] int inputs() const { return 4; }
  [[nodiscard]] int values() const { return static_cast<int>(x.size()); }

  int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& f) const {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double u = (x[i] - p[2]) / p[3];
      f[static_cast<Eigen::Index>(i)] = p[0] - p[1] * std::exp(-0.5 * u * u) - y[i];
    }
    return 0;
  }
  int df(const Eigen::VectorXd& p, Eigen::MatrixXd& j) const {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      const double u = (x[i] - p[2]) / p[3];
      const double e = std::exp(-0.5 * u * u);
      j(r, 0) = 1.0;
      j(r, 1) = -e;
      j(r, 2) = -p[1] * e * u / p[3];
      j(r, 3) = -p[1] * e * u * u / p[3];
    }
    return 0;
  }
};

}  // namespace

PaperBaseline::PaperBaseline(const core::readout::ReadoutConfig& config, std::vector<int> tick_columns)
    : config_(config), tick_columns_(std::move(tick_columns)) {
  const bool dark = config_.polarity == core::readout::Polarity::dark;
  template_ = cv::Mat(config_.pointer_rows.size(), kTemplateWidth, CV_8UC1, cv::Scalar(dark ? 255 : 0));
  template_.col(kHalf).setTo(cv::Scalar(dark ? 0 : 255));
}

PaperReading PaperBaseline::read(const cv::Mat& frame) {
  PaperReading reading;
  const auto rows = config_.pointer_rows;
  const cv::Mat band = frame.rowRange(rows.begin, rows.end);
  cv::matchTemplate(band, template_, score_, cv::TM_CCOEFF_NORMED);
  cv::Point best;
  cv::minMaxLoc(score_, nullptr, nullptr, nullptr, &best);
  reading.template_column = best.x + kHalf;

  GaussianResidual residual;
  for (int x = best.x; x < best.x + kTemplateWidth; ++x) {
    if (std::find(tick_columns_.begin(), tick_columns_.end(), x) != tick_columns_.end()) {
      continue;
    }
    double sum = 0.0;
    for (int y = rows.begin; y < rows.end; ++y) sum += frame.at<std::uint8_t>(y, x);
    residual.x.push_back(x);
    residual.y.push_back(sum / rows.size());
  }
  if (residual.x.size() < 6) {
    return reading;
  }
  const auto [lo, hi] = std::minmax_element(residual.y.begin(), residual.y.end());
  const bool dark = config_.polarity == core::readout::Polarity::dark;
  Eigen::VectorXd p(4);
  p << (dark ? *hi : *lo), (dark ? *hi - *lo : *lo - *hi), static_cast<double>(reading.template_column), 1.5;
  Eigen::LevenbergMarquardt<GaussianResidual> solver(residual);
  const auto status = solver.minimize(p);
  reading.ok = status > 0 && status < 5 && std::isfinite(p[2]) && std::abs(p[2] - reading.template_column) < kHalf;
  reading.position_px = p[2];
  return reading;
}

}  // namespace gyrod::bench
