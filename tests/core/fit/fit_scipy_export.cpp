// Helper of scripts/validate-fit-scipy.py: simulates the reference series, fits each with
// the C++ batch fit and the incremental fitter, and writes series, truth and results as
// JSON for an independent SciPy least-squares fit of the same objective.
//
//   fit_scipy_export OUT.json
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/fit/batch_fit.hpp"
#include "core/fit/cramer_rao.hpp"
#include "core/fit/incremental_fitter.hpp"
#include "core/fit/synthetic_series.hpp"

namespace {

using namespace gyrod::core::fit;
using gyrod::core::OscillationModel;
using nlohmann::json;

struct Case {
  std::string name;
  SeriesSpec spec;
  FitConfig config;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  {
    Case c{"gyro, 900 s, noise 0.02, plain least squares", {}, FitConfig::defaults_for(MeasurementKind::gyro)};
    c.spec.seed = 101;
    c.config.loss = RobustLoss::none;
    out.push_back(c);
  }
  {
    Case c{"gyro, 900 s, noise 0.02, Huber loss, 0.5 % misreads", {}, FitConfig::defaults_for(MeasurementKind::gyro)};
    c.spec.seed = 102;
    out.push_back(c);
  }
  {
    Case c{"tape zero, 300 s, noise 0.02, drift, priors on w and lam",
           {},
           FitConfig::defaults_for(MeasurementKind::tape_zero)};
    c.spec.signal = OscillationModel::paper_tape_zero();
    c.spec.duration_s = 300.0;
    c.spec.seed = 103;
    c.config.omega_prior_rad_s = Prior{0.074801 + 3e-6, 5e-6};
    c.config.damping_prior_per_s = Prior{-5.8e-4 - 2e-6, 1e-5};
    out.push_back(c);
  }
  return out;
}

const char* param_name(Param p) {
  switch (p) {
    case Param::mean:
      return "b";
    case Param::drift:
      return "d";
    case Param::main_cos:
      return "a1";
    case Param::main_sin:
      return "a2";
    case Param::main_damping:
      return "lam";
    case Param::main_omega:
      return "w";
    case Param::over_cos:
      return "c1";
    case Param::over_sin:
      return "c2";
    case Param::over_damping:
      return "lam2";
    case Param::over_omega:
      return "w2";
  }
  return "?";
}

json vector_json(const ParamVector& x) {
  json a = json::array();
  for (int i = 0; i < x.size(); ++i) a.push_back(x[i]);
  return a;
}

json estimate_json(const FitEstimate& e) {
  json j;
  auto put = [&](const char* k, const std::optional<ParameterEstimate>& p) {
    if (p) j[k] = {{"value", p->value}, {"sigma", p->sigma}};
  };
  put("b", e.mean_incr);
  put("w", e.omega_rad_s);
  put("A", e.amplitude_incr);
  put("lam", e.damping_per_s);
  put("phi", e.phase_rad);
  put("d", e.drift_incr_per_s);
  if (e.overtone) {
    j["A2"] = {{"value", e.overtone->amplitude_incr.value}, {"sigma", e.overtone->amplitude_incr.sigma}};
    j["w2"] = {{"value", e.overtone->omega_rad_s.value}, {"sigma", e.overtone->omega_rad_s.sigma}};
    j["lam2"] = {{"value", e.overtone->damping_per_s.value}, {"sigma", e.overtone->damping_per_s.sigma}};
  }
  j["state"] = std::string(to_string(e.state));
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fit_scipy_export OUT.json\n");
    return 2;
  }
  json doc;
  doc["cases"] = json::array();
  for (const Case& c : cases()) {
    Series s = make_series(c.spec);
    if (c.config.loss == RobustLoss::huber && c.spec.seed == 102) {
      for (std::size_t i = 30; i < s.u_incr.size(); i += 199) s.u_incr[i] += 0.064 * static_cast<double>(4 + i % 7);
    }
    const BatchFitResult b = fit_batch(s.t_s, s.u_incr, c.config);
    IncrementalFitter inc(c.config);
    for (std::size_t i = 0; i < s.t_s.size(); ++i) inc.add_sample(s.t_s[i], s.u_incr[i]);
    const FitEstimate summary = inc.final_summary();
    json j;
    j["name"] = c.name;
    j["t"] = s.t_s;
    j["u"] = s.u_incr;
    json names = json::array();
    for (int p = 0; p < kMaxParams; ++p) {
      if (b.model.has(static_cast<Param>(p))) names.push_back(param_name(static_cast<Param>(p)));
    }
    j["names"] = names;  // in the order of the parameter vector
    j["truth"] = vector_json(parameters_of(b.model, c.spec.signal));
    j["x"] = vector_json(b.x);
    json cov = json::array();
    for (int r = 0; r < b.covariance.rows(); ++r) {
      json row = json::array();
      for (int k = 0; k < b.covariance.cols(); ++k) row.push_back(b.covariance(r, k));
      cov.push_back(row);
    }
    j["covariance"] = cov;
    std::vector<int> used;
    for (const SampleFlag f : b.flags) used.push_back(f == SampleFlag::rejected || f == SampleFlag::invalid ? 0 : 1);
    j["used"] = used;
    j["huber_threshold"] = b.huber_threshold_incr;
    j["prior_noise_sigma"] = b.prior_noise_sigma_incr;
    json priors = json::array();
    if (c.config.omega_prior_rad_s) {
      priors.push_back(
          {{"name", "w"}, {"mean", c.config.omega_prior_rad_s->value}, {"sigma", c.config.omega_prior_rad_s->sigma}});
    }
    if (c.config.damping_prior_per_s) {
      priors.push_back({{"name", "lam"},
                        {"mean", c.config.damping_prior_per_s->value},
                        {"sigma", c.config.damping_prior_per_s->sigma}});
    }
    j["priors"] = priors;
    j["batch"] = estimate_json(b.estimate);
    j["incremental"] = estimate_json(summary);
    doc["cases"].push_back(j);
  }
  std::ofstream out(argv[1]);
  out << doc.dump();
  if (!out) {
    std::fprintf(stderr, "fit_scipy_export: cannot write %s\n", argv[1]);
    return 1;
  }
  return 0;
}
