#include "core/readout/line_search.hpp"

#include <algorithm>
#include <cmath>

#include "core/readout/line_profile_model.hpp"

namespace gyrod::core::readout {

void LineSearch::set_template(double sigma_px) {
  sigma_px_ = sigma_px;
  half_width_ = std::clamp(static_cast<int>(std::ceil(3.0 * sigma_px)) + 1, 2, kMaxHalfWidth);
  for (int u = -half_width_; u <= half_width_; ++u) {
    template_[static_cast<std::size_t>(u + half_width_)] = pixel_integrated_line(u, 0.0, sigma_px);
  }
}

LineCandidate LineSearch::evaluate(std::span<const double> profile, std::span<const std::uint8_t> use, PixelRange valid,
                                   int centre, Polarity polarity) const {
  LineCandidate c;
  c.column = centre;
  c.centre_px = centre;
  const int lo = std::max({centre - half_width_, valid.begin, 0});
  const int hi = std::min({centre + half_width_ + 1, valid.end, static_cast<int>(profile.size())});
  // Sums for the regression of p on (1, u, t) over the unmasked columns.
  double n = 0, su = 0, suu = 0, st = 0, sut = 0, stt = 0, sp = 0, sup = 0, stp = 0, spp = 0;
  for (int x = lo; x < hi; ++x) {
    if (use[static_cast<std::size_t>(x)] == 0) {
      continue;
    }
    const double u = x - centre;
    const double t = template_[static_cast<std::size_t>(x - centre + half_width_)];
    const double p = profile[static_cast<std::size_t>(x)];
    n += 1.0;
    su += u;
    suu += u * u;
    st += t;
    sut += u * t;
    stt += t * t;
    sp += p;
    sup += u * p;
    stp += t * p;
    spp += p * p;
  }
  if (n < half_width_ + 3) {
    return c;
  }
  // Project t and p off the ground (1, u): X^T y - X^T Z (Z^T Z)^-1 Z^T y.
  const double det = n * suu - su * su;
  if (!(det > 0.0)) {
    return c;
  }
  auto project = [&](double s1a, double sua, double s1b, double sub) {
    // (Z^T a)^T (Z^T Z)^-1 (Z^T b) with Z^T Z = [[n, su], [su, suu]]
    return (s1a * (suu * s1b - su * sub) + sua * (n * sub - su * s1b)) / det;
  };
  const double tt = stt - project(st, sut, st, sut);
  const double tp = stp - project(st, sut, sp, sup);
  const double pp = spp - project(sp, sup, sp, sup);
  if (!(tt > 0.0) || !(pp > 0.0)) {
    return c;
  }
  const double sign = polarity == Polarity::dark ? -1.0 : 1.0;
  c.found = true;
  c.score = sign * tp / std::sqrt(tt * pp);
  c.amplitude_dn = sign * tp / tt;
  return c;
}

LineSearchResult LineSearch::scan(std::span<const double> profile, std::span<const std::uint8_t> use, PixelRange valid,
                                  PixelRange centres, Polarity polarity, double min_score) const {
  LineSearchResult result;
  const int lo = std::max(centres.begin, valid.begin);
  const int hi = std::min(centres.end, valid.end);
  if (hi - lo < 1) {
    return result;
  }
  // Walk the centres keeping a window of three evaluations to spot local score maxima.
  LineCandidate before;
  LineCandidate here = evaluate(profile, use, valid, lo, polarity);
  auto consider = [&](const LineCandidate& left, const LineCandidate& mid, const LineCandidate& right) {
    if (!mid.found || mid.score < min_score) {
      return;
    }
    if ((left.found && left.score > mid.score) || (right.found && right.score >= mid.score)) {
      return;
    }
    LineCandidate peak = mid;
    if (left.found && right.found) {
      const double curvature = left.score - 2.0 * mid.score + right.score;
      if (curvature < 0.0) {
        peak.centre_px = mid.column + std::clamp(0.5 * (left.score - right.score) / curvature, -0.5, 0.5);
      }
    }
    const int separation = 2 * half_width_;
    if (!result.best.found || peak.amplitude_dn > result.best.amplitude_dn) {
      if (result.best.found && std::abs(result.best.column - peak.column) > separation) {
        result.second = result.best;
      } else if (result.second.found && std::abs(result.second.column - peak.column) <= separation) {
        result.second = LineCandidate{};
      }
      result.best = peak;
    } else if (std::abs(result.best.column - peak.column) > separation &&
               (!result.second.found || peak.amplitude_dn > result.second.amplitude_dn)) {
      result.second = peak;
    }
  };
  for (int x = lo; x < hi; ++x) {
    const LineCandidate after = x + 1 < hi ? evaluate(profile, use, valid, x + 1, polarity) : LineCandidate{};
    consider(before, here, after);
    before = here;
    here = after;
  }
  result.columns_scanned = hi - lo;
  return result;
}

}  // namespace gyrod::core::readout
