#include "tools/gyroctl/north_output_json.hpp"

#include <string>

#include "tools/gyroctl/north_sources.hpp"

namespace gyrod::tools::gyroctl {

using core::north::kOutputCount;
using core::north::NorthResult;
using core::north::OutputEstimate;
using core::north::OutputId;
using nlohmann::ordered_json;

namespace {

ordered_json budget_json(const OutputEstimate& o) {
  ordered_json budget = ordered_json::object();
  for (const auto& c : o.budget) budget[std::string(core::north::input_name(c.input))] = c.contribution;
  return budget;
}

ordered_json derivatives_json(const OutputEstimate& o) {
  ordered_json d = ordered_json::object();
  for (const auto& c : o.budget) d[std::string(core::north::input_name(c.input))] = c.derivative;
  return d;
}

}  // namespace

ordered_json north_result_to_json(const NorthResult& result) {
  ordered_json out = ordered_json::object();
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    const auto& o = result.outputs[i];
    if (!o) continue;
    const std::string key(core::north::output_name(static_cast<OutputId>(i)));
    out[key] = o->value;
    out[key + "_sigma"] = o->sigma;
  }
  if (const auto* d = result.find(OutputId::alpha_k_difference_gon); d != nullptr && d->sigma > 0.0) {
    out["alpha_k_difference_in_sigma"] = d->value / d->sigma;
  }
  if (const auto* w = result.find(OutputId::w_gon)) out["budget"] = budget_json(*w);

  ordered_json budgets = ordered_json::object();
  ordered_json jacobian = ordered_json::object();
  for (std::size_t i = 0; i < kOutputCount; ++i) {
    const auto& o = result.outputs[i];
    if (!o) continue;
    const std::string key(core::north::output_name(static_cast<OutputId>(i)));
    budgets[key] = budget_json(*o);
    jacobian[key] = derivatives_json(*o);
  }
  out["budgets"] = budgets;
  out["jacobian"] = jacobian;

  if (result.monte_carlo_samples > 0) {
    ordered_json mc = ordered_json::object();
    mc["samples"] = result.monte_carlo_samples;
    mc["rejected"] = result.monte_carlo_rejected;
    mc["seed"] = result.monte_carlo_options.seed;
    for (std::size_t i = 0; i < kOutputCount; ++i) {
      const auto& o = result.outputs[i];
      if (!o || !o->monte_carlo) continue;
      const std::string key(core::north::output_name(static_cast<OutputId>(i)));
      mc[key + "_mean"] = o->monte_carlo->mean;
      mc[key + "_sigma"] = o->monte_carlo->sigma;
    }
    out["monte_carlo"] = mc;
  }

  ordered_json sources = ordered_json::object();
  sources["one_plus_kt_kk"] = kt_kk_source_text(result.plan);
  sources["c_gon_per_incr"] = c_source_text(result.plan);
  if (const auto text = parameter_set_source_text(result.plan); !text.empty()) sources["parameter_set"] = text;
  if (const auto text = e_source_text(result.plan); !text.empty()) sources["e_gon"] = text;
  out["sources"] = sources;
  out["notes"] = result.notes;
  return out;
}

}  // namespace gyrod::tools::gyroctl
