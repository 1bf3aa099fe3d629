#include "core/readout/line_profile_model.hpp"

#include <cmath>

namespace gyrod::core::readout {

namespace {

using core::kSqrt2Pi;
using core::normal_cdf;
using core::normal_pdf;

}  // namespace

double LineParams::contrast_dn(Polarity polarity, double x_ref) const {
  // g peaks below 1 for narrow lines (pixel integration); the contrast is that of the
  // continuous line, a property of the pointer, not of its sub-pixel phase.
  if (polarity == Polarity::dark) {
    return (ground + slope * (centre_px - x_ref)) * strength;
  }
  return strength;
}

void evaluate_line_model(const LineParams& p, Polarity polarity, double x_ref, int first_column, int count,
                         std::span<const double> shape, std::span<double> value,
                         std::span<std::array<double, LineParams::kCount>> jacobian) {
  const double s = p.sigma_px;
  const bool with_jacobian = !jacobian.empty();
  const bool with_shape = !shape.empty() && polarity == Polarity::dark;
  // Edge e_j = first_column - 1/2 + j; column i spans edges i and i + 1.
  double z_left = (first_column - 0.5 - p.centre_px) / s;
  double cdf_left = normal_cdf(z_left);
  double pdf_left = normal_pdf(z_left);
  for (int i = 0; i < count; ++i) {
    const double z_right = z_left + 1.0 / s;
    const double cdf_right = normal_cdf(z_right);
    const double pdf_right = normal_pdf(z_right);
    const double g = s * kSqrt2Pi * (cdf_right - cdf_left);
    const double u = first_column + i - x_ref;
    const double beta = with_shape ? shape[i] : 1.0;
    const double ground = (p.ground + p.slope * u) * beta;
    if (polarity == Polarity::dark) {
      value[i] = ground * (1.0 - p.strength * g);
    } else {
      value[i] = ground + p.strength * g;
    }
    if (with_jacobian) {
      const double g_c = kSqrt2Pi * (pdf_left - pdf_right);
      const double g_s = g / s - kSqrt2Pi * (z_right * pdf_right - z_left * pdf_left);
      auto& row = jacobian[i];
      if (polarity == Polarity::dark) {
        const double attenuation = 1.0 - p.strength * g;
        row[kIndexGround] = beta * attenuation;
        row[kIndexSlope] = beta * u * attenuation;
        row[kIndexStrength] = -ground * g;
        row[kIndexCentre] = -ground * p.strength * g_c;
        row[kIndexSigma] = -ground * p.strength * g_s;
      } else {
        row[kIndexGround] = 1.0;
        row[kIndexSlope] = u;
        row[kIndexStrength] = g;
        row[kIndexCentre] = p.strength * g_c;
        row[kIndexSigma] = p.strength * g_s;
      }
    }
    z_left = z_right;
    cdf_left = cdf_right;
    pdf_left = pdf_right;
  }
}

}  // namespace gyrod::core::readout
