#include "core/readout/tick_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace gyrod::core::readout {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxObservations = 1024;
constexpr int kFixedPointIterations = 5;
constexpr int kMaxLmIterations = 30;
// Outliers: a tick whose residual exceeds this many robust sigmas (a hair, a tick the
// pointer half covers, the eyepiece rim) leaves the fit.
constexpr double kRejectSigmas = 5.0;
// F-test thresholds for one more term (p ~ 1e-3): 1 parameter, 3 parameters.
constexpr double kFOneTerm = 12.0;
constexpr double kFThreeTerms = 7.0;

constexpr int index_of(GeometryParam p) {
  return static_cast<int>(p);
}

// Priors on the terms a plain camera does not need: they hold a term the ticks cannot
// determine (a distortion centre when there is no distortion) without biasing one they can.
struct Prior {
  double mean = 0.0;
  double sigma = 0.0;  // 0: none
};

std::array<Prior, kGeometryParams> priors_for(const TickGeometryPriors& p) {
  std::array<Prior, kGeometryParams> out{};
  out[index_of(GeometryParam::roll)] = {0.0, 0.1};
  out[index_of(GeometryParam::cx)] = {0.5 * p.width_px, 0.5 * p.width_px};
  out[index_of(GeometryParam::cy)] = {0.5 * p.height_px, 0.5 * p.height_px};
  out[index_of(GeometryParam::k1)] = {0.0, 0.5};
  out[index_of(GeometryParam::k2)] = {0.0, 0.5};
  return out;
}

// Central-difference steps, about 1e-4 of each parameter's typical effect.
constexpr std::array<double, kGeometryParams> kSteps{1e-3, 1e-4, 1e-6, 1e-2, 1e-2, 1e-6, 1e-6};

using FreeMask = std::array<bool, kGeometryParams>;

FreeMask free_for(GeometryModel model) {
  FreeMask free{};
  free[index_of(GeometryParam::x0)] = true;
  free[index_of(GeometryParam::pitch)] = true;
  if (model >= GeometryModel::rotated) free[index_of(GeometryParam::roll)] = true;
  if (model >= GeometryModel::radial) {
    free[index_of(GeometryParam::cx)] = true;
    free[index_of(GeometryParam::cy)] = true;
    free[index_of(GeometryParam::k1)] = true;
  }
  if (model >= GeometryModel::radial2) free[index_of(GeometryParam::k2)] = true;
  return free;
}

int count_free(const FreeMask& free) {
  return static_cast<int>(std::count(free.begin(), free.end(), true));
}

double predict(const TickGeometry& g, const TickObservation& o) {
  const double a = g.band_column(o.label, o.rows);
  return o.kind == TickObservation::Kind::mean ? a : a - g.band_column(o.label, o.rows_b);
}

// The fit's working state: observations, their group scales and the priors.
struct Problem {
  std::span<TickObservation> obs;
  // Per group (mean, tilt): the ticks' own scatter beyond their stated sigma, px, added
  // in quadrature (graduation errors, a JPEG grid: as large for a sharp tick as for a
  // blurred one, so it does not scale with the line fit's sigma), and the RMS of the
  // normalised residuals it was found from (reported).
  std::array<double, 2> group_extra_px{0.0, 0.0};
  std::array<double, 2> group_ratio{1.0, 1.0};
  std::array<Prior, kGeometryParams> prior{};
  double y_ref = 0.0;
  double radius = 400.0;

  [[nodiscard]] double sigma_of(const TickObservation& o) const {
    return std::hypot(o.sigma_px, group_extra_px[o.kind == TickObservation::Kind::mean ? 0 : 1]);
  }
};

struct Normal {
  GeometryMatrix h = GeometryMatrix::Zero();
  GeometryVector g = GeometryVector::Zero();
  double chi2 = 0.0;  // data part only
  int n = 0;
};

Normal build_normal(const Problem& pr, const GeometryVector& x, const FreeMask& free, bool with_jacobian) {
  Normal ne;
  const TickGeometry geometry(x, pr.y_ref, pr.radius);
  for (const TickObservation& o : pr.obs) {
    if (!o.used) continue;
    const double s = pr.sigma_of(o);
    const double r = (o.value_px - predict(geometry, o)) / s;
    ne.chi2 += r * r;
    ++ne.n;
    if (!with_jacobian) continue;
    // Forward differences: the model is smooth and the steps small against its curvature.
    const double f0 = o.value_px - r * s;
    GeometryVector jrow = GeometryVector::Zero();
    for (int k = 0; k < kGeometryParams; ++k) {
      if (!free[static_cast<std::size_t>(k)]) continue;
      GeometryVector xp = x;
      xp[k] += kSteps[static_cast<std::size_t>(k)];
      const double fp = predict(TickGeometry(xp, pr.y_ref, pr.radius), o);
      jrow[k] = (fp - f0) / kSteps[static_cast<std::size_t>(k)] / s;
    }
    ne.h.noalias() += jrow * jrow.transpose();
    ne.g.noalias() += jrow * r;
  }
  return ne;
}

double prior_chi2(const Problem& pr, const GeometryVector& x, const FreeMask& free) {
  double c = 0.0;
  for (int k = 0; k < kGeometryParams; ++k) {
    const Prior& p = pr.prior[static_cast<std::size_t>(k)];
    if (!free[static_cast<std::size_t>(k)] || p.sigma <= 0.0) continue;
    const double z = (x[k] - p.mean) / p.sigma;
    c += z * z;
  }
  return c;
}

void add_priors(const Problem& pr, const GeometryVector& x, const FreeMask& free, Normal& ne) {
  for (int k = 0; k < kGeometryParams; ++k) {
    const Prior& p = pr.prior[static_cast<std::size_t>(k)];
    if (!free[static_cast<std::size_t>(k)] || p.sigma <= 0.0) continue;
    ne.h(k, k) += 1.0 / (p.sigma * p.sigma);
    ne.g[k] += (p.mean - x[k]) / (p.sigma * p.sigma);
  }
}

// The free block, unit-diagonal scaled (mixed units: px and 1e-6), fixed ones pinned.
bool solve_step(const GeometryMatrix& h, const GeometryVector& g, const FreeMask& free, double mu,
                GeometryVector& step) {
  GeometryMatrix a = GeometryMatrix::Identity();
  GeometryVector b = GeometryVector::Zero();
  GeometryVector scale = GeometryVector::Ones();
  for (int i = 0; i < kGeometryParams; ++i) {
    if (free[static_cast<std::size_t>(i)] && h(i, i) > 0.0) scale[i] = 1.0 / std::sqrt(h(i, i));
  }
  for (int i = 0; i < kGeometryParams; ++i) {
    if (!free[static_cast<std::size_t>(i)]) continue;
    b[i] = g[i] * scale[i];
    for (int j = 0; j < kGeometryParams; ++j) {
      if (free[static_cast<std::size_t>(j)]) a(i, j) = h(i, j) * scale[i] * scale[j];
    }
    a(i, i) += mu;
  }
  const Eigen::LLT<GeometryMatrix> llt(a);
  if (llt.info() != Eigen::Success) return false;
  for (int i = 0; i < kGeometryParams; ++i) {
    if (!(llt.matrixLLT()(i, i) > 1e-7)) return false;  // pivot^2 ~ 1e-14: singular
  }
  step = llt.solve(b).cwiseProduct(scale);
  for (int i = 0; i < kGeometryParams; ++i) {
    if (!free[static_cast<std::size_t>(i)]) step[i] = 0.0;
  }
  return step.allFinite();
}

struct LmResult {
  bool ok = false;
  GeometryVector x = GeometryVector::Zero();
  double cost = 0.0;  // data chi2 + prior chi2
  double data_chi2 = 0.0;
};

LmResult levenberg_marquardt(const Problem& pr, GeometryVector x, const FreeMask& free) {
  double mu = 1e-3;
  Normal ne = build_normal(pr, x, free, true);
  add_priors(pr, x, free, ne);
  double cost = ne.chi2 + prior_chi2(pr, x, free);
  for (int it = 0; it < kMaxLmIterations; ++it) {
    GeometryVector step;
    if (!solve_step(ne.h, ne.g, free, mu, step)) {
      mu *= 10.0;
      if (mu > 1e12) break;
      continue;
    }
    const GeometryVector trial = x + step;
    const double trial_cost = build_normal(pr, trial, free, false).chi2 + prior_chi2(pr, trial, free);
    if (std::isfinite(trial_cost) && trial_cost <= cost) {
      const double gain = cost - trial_cost;
      x = trial;
      cost = trial_cost;
      mu = std::max(mu / 10.0, 1e-12);
      ne = build_normal(pr, x, free, true);
      add_priors(pr, x, free, ne);
      if (gain <= 1e-10 * std::max(1.0, cost)) break;
    } else {
      mu *= 10.0;
      if (mu > 1e12) break;
    }
  }
  LmResult r;
  r.x = x;
  r.cost = cost;
  r.data_chi2 = build_normal(pr, x, free, false).chi2;
  r.ok = std::isfinite(cost);
  return r;
}

// Median of |values|, in place (the span is scratch).
double median_abs(std::span<double> values) {
  if (values.empty()) return kNaN;
  for (double& v : values) v = std::abs(v);
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The extra sigma tau >= 0 at which the decreasing statistic f(tau) falls to 1; 0 if it
// is at most 1 already.
template <typename F>
double extra_sigma_for(F f, double upper_px) {
  if (!(f(0.0) > 1.0)) return 0.0;
  double lo = 0.0;
  double hi = std::max(upper_px, 1e-6);
  for (int i = 0; i < 60 && f(hi) > 1.0; ++i) hi *= 2.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 1.0 ? lo : hi) = mid;
  }
  return hi;
}

// Each group's extra scatter from its residuals (robust: MAD), outliers rejected against
// it, then the scatter of what is left (chi-square per degree of freedom 1). A common
// extra term, not a factor on each tick's sigma: a factor keeps the sharpest ticks' weights
// (their line-fit sigma can be ten times smaller than a blurred one's) while their JPEG
// error is as large, and the map's sigma came out 2-3x too small (hold-out JPEG scene).
void rescale_and_reject(Problem& pr, const GeometryVector& x, int free_count) {
  const TickGeometry geometry(x, pr.y_ref, pr.radius);
  for (int group = 0; group < 2; ++group) {
    const auto g = static_cast<std::size_t>(group);
    const auto kind = group == 0 ? TickObservation::Kind::mean : TickObservation::Kind::tilt;
    std::array<double, kMaxObservations> r{};
    std::array<double, kMaxObservations> sd{};
    std::array<double, kMaxObservations> z{};
    int n = 0;
    double largest = 0.0;
    for (const TickObservation& o : pr.obs) {
      if (o.kind != kind || !o.used || n >= kMaxObservations) continue;
      r[static_cast<std::size_t>(n)] = o.value_px - predict(geometry, o);
      sd[static_cast<std::size_t>(n)] = o.sigma_px;
      largest = std::max(largest, std::abs(r[static_cast<std::size_t>(n)]));
      ++n;
    }
    if (n < 3) continue;
    const auto robust_ratio = [&](double tau) {
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        z[k] = r[k] / std::hypot(sd[k], tau);
      }
      return 1.4826 * median_abs(std::span<double>(z.data(), static_cast<std::size_t>(n)));
    };
    const double robust_tau = extra_sigma_for(robust_ratio, largest);
    for (TickObservation& o : pr.obs) {
      if (o.kind != kind || !o.used) continue;
      if (std::abs(o.value_px - predict(geometry, o)) > kRejectSigmas * std::hypot(o.sigma_px, robust_tau)) {
        o.used = false;
      }
    }
    // The scatter of what is left, with the degrees of freedom the parameters took
    // (shared between the groups by their sizes).
    int used = 0;
    int total_used = 0;
    for (const TickObservation& o : pr.obs) {
      if (!o.used) continue;
      ++total_used;
      if (o.kind != kind) continue;
      r[static_cast<std::size_t>(used)] = o.value_px - predict(geometry, o);
      sd[static_cast<std::size_t>(used)] = o.sigma_px;
      ++used;
    }
    if (used < 2 || total_used <= free_count) continue;
    const double dof = std::max(1.0, used - static_cast<double>(free_count) * used / total_used);
    const auto chi2_ratio = [&](double tau) {
      double sum = 0.0;
      for (int i = 0; i < used; ++i) {
        const auto k = static_cast<std::size_t>(i);
        sum += r[k] * r[k] / (sd[k] * sd[k] + tau * tau);
      }
      return sum / dof;
    };
    pr.group_ratio[g] = std::max(1.0, std::sqrt(chi2_ratio(0.0)));
    pr.group_extra_px[g] = extra_sigma_for(chi2_ratio, largest);
  }
}

int used_count(std::span<const TickObservation> obs) {
  return static_cast<int>(std::count_if(obs.begin(), obs.end(), [](const TickObservation& o) { return o.used; }));
}

bool has_tilts(std::span<const TickObservation> obs) {
  return std::any_of(obs.begin(), obs.end(),
                     [](const TickObservation& o) { return o.used && o.kind == TickObservation::Kind::tilt; });
}

// Is the bigger model's improvement significant against its own residual variance?
bool significant(double chi2_small, double chi2_big, int extra_params, int n, int p_big) {
  if (n - p_big <= 0 || !(chi2_big > 0.0)) return chi2_small > chi2_big;
  const double f = ((chi2_small - chi2_big) / extra_params) / (chi2_big / (n - p_big));
  return f > (extra_params == 1 ? kFOneTerm : kFThreeTerms);
}

// Start values of the distortion from a cubic x(j) through the ticks' means: radial
// distortion x = cx + dX (1 + k dX^2) has its inflection at the centre column and a
// cubic coefficient k pitch^3.
void radial_start(const Problem& pr, const TickGeometryPriors& p, double& cx, double& k1) {
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  for (const TickObservation& o : pr.obs) {
    if (!o.used || o.kind != TickObservation::Kind::mean) continue;
    const double j = o.label;
    const Eigen::Vector4d row(1.0, j, j * j, j * j * j);
    a.noalias() += row * row.transpose();
    b.noalias() += row * o.value_px;
  }
  cx = 0.5 * p.width_px;
  k1 = 0.0;
  const Eigen::LLT<Eigen::Matrix4d> llt(a);
  if (llt.info() != Eigen::Success) return;
  const Eigen::Vector4d c = llt.solve(b);
  if (!c.allFinite() || !(std::abs(c[1]) > 0.0)) return;
  k1 = c[3] / (c[1] * c[1] * c[1]) * pr.radius * pr.radius;
  if (std::abs(c[3]) > 1e-12) {
    const double j_inflection = -c[2] / (3.0 * c[3]);
    const double x = c[0] + c[1] * j_inflection + c[2] * j_inflection * j_inflection +
                     c[3] * j_inflection * j_inflection * j_inflection;
    if (std::isfinite(x)) cx = std::clamp(x, -0.5 * p.width_px, 1.5 * p.width_px);
  }
}

LmResult fit_radial(const Problem& pr, const GeometryVector& start, GeometryModel model, const TickGeometryPriors& p) {
  if (model == GeometryModel::radial2) {  // from the radial optimum
    GeometryVector x = start;
    x[index_of(GeometryParam::k2)] = 0.0;
    return levenberg_marquardt(pr, x, free_for(model));
  }
  // The centre's row is seen only through the ticks' tilts and the pitch's change with
  // the row: a few starts over the image's height.
  double cx = 0.0;
  double k1 = 0.0;
  radial_start(pr, p, cx, k1);
  LmResult best;
  best.cost = std::numeric_limits<double>::infinity();
  for (double fy : {0.5, 0.05, 0.95}) {
    GeometryVector x = start;
    x[index_of(GeometryParam::cx)] = cx;
    x[index_of(GeometryParam::cy)] = fy * p.height_px;
    x[index_of(GeometryParam::k1)] = k1;
    x[index_of(GeometryParam::k2)] = 0.0;
    const LmResult r = levenberg_marquardt(pr, x, free_for(model));
    if (r.ok && r.cost < best.cost) best = r;
  }
  return best;
}

}  // namespace

std::string_view name(GeometryModel model) {
  switch (model) {
    case GeometryModel::linear:
      return "linear";
    case GeometryModel::rotated:
      return "rotated";
    case GeometryModel::radial:
      return "radial";
    case GeometryModel::radial2:
      return "radial2";
  }
  return "linear";
}

TickGeometry::TickGeometry(const GeometryVector& params, double y_ref_px, double radius_px)
    : params_(params), y_ref_px_(y_ref_px), radius_px_(radius_px) {}

double TickGeometry::column(double j, double y_px, double shift_px) const {
  const double x0 = param(GeometryParam::x0);
  const double pitch = param(GeometryParam::pitch);
  const double roll = param(GeometryParam::roll);
  const double k1 = param(GeometryParam::k1);
  const double k2 = param(GeometryParam::k2);
  const auto display_x = [&](double y_display) { return x0 + pitch * j + roll * (y_display - y_ref_px_) + shift_px; };
  if (k1 == 0.0 && k2 == 0.0) {
    return display_x(y_px);
  }
  const double cx = param(GeometryParam::cx);
  const double cy = param(GeometryParam::cy);
  const double inv_r2 = 1.0 / (radius_px_ * radius_px_);
  const auto factor = [&](double dx, double dy) {
    const double rho2 = (dx * dx + dy * dy) * inv_r2;
    return 1.0 + k1 * rho2 + k2 * rho2 * rho2;
  };
  // The display row Y whose image is row y: y = cy + (Y - cy) f(X(Y), Y), a contraction.
  double y_display = y_px;
  for (int i = 0; i < kFixedPointIterations; ++i) {
    const double f = factor(display_x(y_display) - cx, y_display - cy);
    y_display = cy + (y_px - cy) / f;
  }
  const double dx = display_x(y_display) - cx;
  return cx + dx * factor(dx, y_display - cy);
}

double TickGeometry::band_column(double j, PixelRange rows, double shift_px) const {
  if (rows.size() <= 1) return column(j, rows.begin, shift_px);
  const double top = rows.begin;
  const double bottom = rows.end - 1;
  return (column(j, top, shift_px) + 4.0 * column(j, 0.5 * (top + bottom), shift_px) + column(j, bottom, shift_px)) /
         6.0;
}

double TickGeometry::local_pitch_px(double j, PixelRange rows) const {
  constexpr double kH = 0.01;
  return (band_column(j + kH, rows) - band_column(j - kH, rows)) / (2.0 * kH);
}

double TickGeometry::shift_gain(double j, PixelRange rows) const {
  constexpr double kH = 0.1;
  return (band_column(j, rows, kH) - band_column(j, rows, -kH)) / (2.0 * kH);
}

double TickGeometry::label_at(double x_px, PixelRange rows, double shift_px) const {
  const double pitch = param(GeometryParam::pitch);
  if (!(std::abs(pitch) > 0.0) || !std::isfinite(x_px)) return kNaN;
  double j = (x_px - param(GeometryParam::x0) - shift_px) / pitch;
  for (int i = 0; i < 30; ++i) {
    const double g = band_column(j, rows, shift_px) - x_px;
    if (std::abs(g) < 1e-10) return j;
    constexpr double kH = 0.01;
    const double d = (band_column(j + kH, rows, shift_px) - band_column(j - kH, rows, shift_px)) / (2.0 * kH);
    if (!(std::abs(d) > 1e-6) || !std::isfinite(d)) return kNaN;
    j -= g / d;
    if (!std::isfinite(j)) return kNaN;
  }
  return std::abs(band_column(j, rows, shift_px) - x_px) < 1e-6 ? j : kNaN;
}

TickGeometryFit fit_tick_geometry(std::span<TickObservation> observations, const TickGeometryPriors& priors) {
  TickGeometryFit out;
  if (observations.size() > static_cast<std::size_t>(kMaxObservations)) {
    observations = observations.first(static_cast<std::size_t>(kMaxObservations));
  }
  for (TickObservation& o : observations) o.used = std::isfinite(o.value_px) && o.sigma_px > 0.0;
  Problem pr;
  pr.obs = observations;
  pr.prior = priors_for(priors);
  pr.y_ref = priors.y_ref_px;
  pr.radius = 0.5 * std::hypot(priors.width_px, priors.height_px);
  int mean_count = 0;
  for (const TickObservation& o : observations) mean_count += o.used && o.kind == TickObservation::Kind::mean ? 1 : 0;
  if (mean_count < 4) return out;

  GeometryVector start = GeometryVector::Zero();
  start[index_of(GeometryParam::x0)] = priors.x0_px;
  start[index_of(GeometryParam::pitch)] = priors.pitch_px;
  start[index_of(GeometryParam::cx)] = 0.5 * priors.width_px;
  start[index_of(GeometryParam::cy)] = 0.5 * priors.height_px;

  // The linear scale first; its residuals set the groups' scales and find the outliers.
  LmResult current = levenberg_marquardt(pr, start, free_for(GeometryModel::linear));
  if (!current.ok) return out;
  rescale_and_reject(pr, current.x, 2);
  current = levenberg_marquardt(pr, current.x, free_for(GeometryModel::linear));
  GeometryModel model = GeometryModel::linear;

  // Then each further term, kept only if the ticks call for it (chi-square on the
  // scales of the plainer fit, so that graduation errors do not buy extra terms).
  const auto try_model = [&](GeometryModel bigger, int extra) {
    if (bigger > priors.max_model) return;
    const double small_chi2 = build_normal(pr, current.x, free_for(model), false).chi2;
    const LmResult big = bigger >= GeometryModel::radial ? fit_radial(pr, current.x, bigger, priors)
                                                         : levenberg_marquardt(pr, current.x, free_for(bigger));
    if (!big.ok) return;
    const int n = used_count(observations);
    if (significant(small_chi2, big.data_chi2, extra, n, count_free(free_for(bigger)))) {
      current = big;
      model = bigger;
    }
  };
  if (has_tilts(observations)) try_model(GeometryModel::rotated, 1);
  try_model(GeometryModel::radial, 3);
  if (model >= GeometryModel::radial) try_model(GeometryModel::radial2, 1);

  // Final scales and outliers at the chosen model, one more fit, the covariance.
  const FreeMask free = free_for(model);
  rescale_and_reject(pr, current.x, count_free(free));
  current = levenberg_marquardt(pr, current.x, free);
  if (!current.ok) return out;
  Normal ne = build_normal(pr, current.x, free, true);
  add_priors(pr, current.x, free, ne);
  GeometryMatrix h = ne.h;
  for (int i = 0; i < kGeometryParams; ++i) {
    if (!free[static_cast<std::size_t>(i)]) {
      h.row(i).setZero();
      h.col(i).setZero();
      h(i, i) = 1.0;
    }
  }
  GeometryVector scale = h.diagonal().cwiseSqrt().cwiseInverse();
  const GeometryMatrix scaled = scale.asDiagonal() * h * scale.asDiagonal();
  const Eigen::LLT<GeometryMatrix> llt(scaled);
  if (llt.info() != Eigen::Success) return out;
  GeometryMatrix cov = scale.asDiagonal() * llt.solve(GeometryMatrix::Identity()) * scale.asDiagonal();
  for (int i = 0; i < kGeometryParams; ++i) {
    if (!free[static_cast<std::size_t>(i)]) {
      cov.row(i).setZero();
      cov.col(i).setZero();
    }
  }
  if (!cov.allFinite()) return out;

  out.ok = true;
  out.model = model;
  out.geometry = TickGeometry(current.x, pr.y_ref, pr.radius);
  out.covariance = cov;
  out.mean_scatter_ratio = pr.group_ratio[0];
  out.tilt_scatter_ratio = pr.group_ratio[1];
  out.mean_extra_sigma_px = pr.group_extra_px[0];
  out.tilt_extra_sigma_px = pr.group_extra_px[1];
  double mean_sum = 0.0;
  double tilt_sum = 0.0;
  int means = 0;
  int tilts = 0;
  for (const TickObservation& o : observations) {
    if (!o.used) {
      ++out.observations_rejected;
      continue;
    }
    ++out.observations_used;
    const double r = o.value_px - predict(out.geometry, o);
    if (o.kind == TickObservation::Kind::mean) {
      mean_sum += r * r;
      ++means;
    } else {
      tilt_sum += r * r;
      ++tilts;
    }
  }
  out.mean_residual_rms_px = means > 0 ? std::sqrt(mean_sum / means) : 0.0;
  out.tilt_residual_rms_px = tilts > 0 ? std::sqrt(tilt_sum / tilts) : 0.0;
  return out;
}

namespace {

// d label_at(x(j), rows) / d p at the fitted parameters: how a reading at j moves with each
// parameter of the map (central differences; zero for those the model leaves out).
bool label_gradient(const TickGeometryFit& fit, double j, PixelRange rows, GeometryVector& d) {
  d.setZero();
  if (!fit.ok) return false;
  const TickGeometry& g = fit.geometry;
  const double x = g.band_column(j, rows);
  if (!std::isfinite(x)) return false;
  for (int k = 0; k < kGeometryParams; ++k) {
    if (fit.covariance(k, k) <= 0.0) continue;
    const double h = kSteps[static_cast<std::size_t>(k)];
    GeometryVector xp = g.params();
    GeometryVector xm = g.params();
    xp[k] += h;
    xm[k] -= h;
    const double jp = TickGeometry(xp, g.y_ref_px(), g.radius_px()).label_at(x, rows);
    const double jm = TickGeometry(xm, g.y_ref_px(), g.radius_px()).label_at(x, rows);
    d[k] = (jp - jm) / (2.0 * h);
  }
  return d.allFinite();
}

}  // namespace

double label_sigma(const TickGeometryFit& fit, double j, PixelRange rows) {
  GeometryVector d;
  if (!label_gradient(fit, j, rows, d)) return kNaN;
  const double variance = d.dot(fit.covariance * d);
  return variance >= 0.0 && std::isfinite(variance) ? std::sqrt(variance) : kNaN;
}

int label_error_modes(const TickGeometryFit& fit, double j, PixelRange rows, std::span<double> out) {
  GeometryVector d;
  if (!label_gradient(fit, j, rows, d)) return 0;
  // C = L L^T on the free block, unit-diagonal scaled (mixed units), the others pinned.
  GeometryMatrix scaled = GeometryMatrix::Identity();
  GeometryVector scale = GeometryVector::Zero();
  for (int k = 0; k < kGeometryParams; ++k) {
    if (fit.covariance(k, k) > 0.0) scale[k] = std::sqrt(fit.covariance(k, k));
  }
  for (int a = 0; a < kGeometryParams; ++a) {
    for (int b = 0; b < kGeometryParams; ++b) {
      if (scale[a] > 0.0 && scale[b] > 0.0) scaled(a, b) = fit.covariance(a, b) / (scale[a] * scale[b]);
    }
  }
  const Eigen::LDLT<GeometryMatrix> ldlt(scaled);
  if (ldlt.info() != Eigen::Success) return 0;
  // scaled = P^T L D L^T P: mode columns S P^T L sqrt(D).
  const GeometryMatrix l = ldlt.matrixL();
  const GeometryVector dd = ldlt.vectorD().cwiseMax(0.0).cwiseSqrt();
  const GeometryMatrix factor = ldlt.transpositionsP().transpose() * (l * dd.asDiagonal());
  int count = 0;
  for (int m = 0; m < kGeometryParams && count < static_cast<int>(out.size()); ++m) {
    const GeometryVector mode = scale.asDiagonal() * factor.col(m);
    if (!(mode.cwiseAbs().maxCoeff() > 0.0)) continue;  // a pinned parameter's column
    out[static_cast<std::size_t>(count++)] = d.dot(mode);
  }
  return count;
}

}  // namespace gyrod::core::readout
