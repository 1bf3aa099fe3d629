#include "core/fit/fit_model.hpp"

#include <cmath>
#include <numbers>

namespace gyrod::core::fit {

FitModel::FitModel(bool drift, bool overtone) : drift_(drift), overtone_(overtone) {
  index_.fill(-1);
  auto add = [this](Param p) { index_[static_cast<int>(p)] = size_++; };
  add(Param::mean);
  if (drift_) add(Param::drift);
  add(Param::main_cos);
  add(Param::main_sin);
  add(Param::main_damping);
  add(Param::main_omega);
  if (overtone_) {
    add(Param::over_cos);
    add(Param::over_sin);
    add(Param::over_damping);
    add(Param::over_omega);
  }
}

double FitModel::value(const ParamVector& x, double t_s) const {
  auto term = [&](Param c, Param s, Param lam, Param w) {
    const double arg = x[index(w)] * t_s;
    return std::exp(x[index(lam)] * t_s) * (x[index(c)] * std::cos(arg) + x[index(s)] * std::sin(arg));
  };
  double u = x[index(Param::mean)];
  if (drift_) u += x[index(Param::drift)] * t_s;
  u += term(Param::main_cos, Param::main_sin, Param::main_damping, Param::main_omega);
  if (overtone_) u += term(Param::over_cos, Param::over_sin, Param::over_damping, Param::over_omega);
  return u;
}

double FitModel::value_and_gradient(const ParamVector& x, double t_s, double* row) const {
  // (42) per damped term: e^{lam t}(a1 cos wt + a2 sin wt); d/dlam = t * term,
  // d/dw = t e^{lam t}(-a1 sin wt + a2 cos wt).
  auto term = [&](Param c, Param s, Param lam, Param w) {
    const int ic = index(c);
    const int is = index(s);
    const double arg = x[index(w)] * t_s;
    const double cw = std::cos(arg);
    const double sw = std::sin(arg);
    const double e = std::exp(x[index(lam)] * t_s);
    const double ec = e * cw;
    const double es = e * sw;
    const double v = x[ic] * ec + x[is] * es;
    row[ic] = ec;
    row[is] = es;
    row[index(lam)] = t_s * v;
    row[index(w)] = t_s * (x[is] * ec - x[ic] * es);
    return v;
  };
  double u = x[index(Param::mean)];
  row[index(Param::mean)] = 1.0;
  if (drift_) {
    u += x[index(Param::drift)] * t_s;
    row[index(Param::drift)] = t_s;
  }
  u += term(Param::main_cos, Param::main_sin, Param::main_damping, Param::main_omega);
  if (overtone_) u += term(Param::over_cos, Param::over_sin, Param::over_damping, Param::over_omega);
  return u;
}

double FitModel::bin_mean_and_gradient(const ParamVector& x, double t_s, double var_t_s2, double* row) const {
  const double u = value_and_gradient(x, t_s, row);
  // With f = e^{lam t}(a1 cos wt + a2 sin wt) and g = e^{lam t}(a2 cos wt - a1 sin wt):
  // f'' = (lam^2 - w^2) f + 2 lam w g.
  const double a1 = x[index(Param::main_cos)];
  const double a2 = x[index(Param::main_sin)];
  const double lam = x[index(Param::main_damping)];
  const double w = x[index(Param::main_omega)];
  const double ec = row[index(Param::main_cos)];
  const double es = row[index(Param::main_sin)];
  const double f = a1 * ec + a2 * es;
  const double g = a2 * ec - a1 * es;
  return u + 0.5 * var_t_s2 * ((lam * lam - w * w) * f + 2.0 * lam * w * g);
}

double FitModel::curvature_trace(const ParamMatrix& c, const double* row, double t_s) const {
  // With f = e^{lam t}(a1 cos wt + a2 sin wt) and g = e^{lam t}(a2 cos wt - a1 sin wt):
  // f_ll = t^2 f, f_ww = -t^2 f, f_lw = t^2 g, f_a1l = t e c, f_a2l = t e s,
  // f_a1w = -t e s, f_a2w = t e c; the row holds e c, e s, t f, t g.
  const int ic = index(Param::main_cos);
  const int is = index(Param::main_sin);
  const int il = index(Param::main_damping);
  const int iw = index(Param::main_omega);
  const double ec = row[ic];
  const double es = row[is];
  const double tf = row[il];
  const double tg = row[iw];
  return t_s * (tf * (c(il, il) - c(iw, iw)) + 2.0 * tg * c(il, iw) +
                2.0 * (ec * (c(ic, il) + c(is, iw)) + es * (c(is, il) - c(ic, iw))));
}

ParamVector FitModel::convert(const FitModel& from, const ParamVector& x) const {
  ParamVector out = ParamVector::Zero(size_);
  for (int p = 0; p < kMaxParams; ++p) {
    const auto param = static_cast<Param>(p);
    if (has(param) && from.has(param)) out[index(param)] = x[from.index(param)];
  }
  return out;
}

namespace {

DampedCosine to_damped_cosine(double a1, double a2, double lam, double w) {
  DampedCosine d;
  d.amplitude_incr = std::hypot(a1, a2);
  double phi = std::atan2(-a2, a1);  // a1 = A cos phi, a2 = -A sin phi (42)
  if (phi < 0.0) phi += 2.0 * std::numbers::pi;
  d.phase_rad = phi;
  d.damping_per_s = lam;
  d.omega_rad_s = w;
  return d;
}

}  // namespace

OscillationModel FitModel::to_oscillation_model(const ParamVector& x) const {
  OscillationModel m;
  m.mean_incr = x[index(Param::mean)];
  m.drift_incr_per_s = drift_ ? x[index(Param::drift)] : 0.0;
  m.main = to_damped_cosine(x[index(Param::main_cos)], x[index(Param::main_sin)], x[index(Param::main_damping)],
                            x[index(Param::main_omega)]);
  if (overtone_) {
    m.overtone = to_damped_cosine(x[index(Param::over_cos)], x[index(Param::over_sin)], x[index(Param::over_damping)],
                                  x[index(Param::over_omega)]);
  }
  return m;
}

}  // namespace gyrod::core::fit
