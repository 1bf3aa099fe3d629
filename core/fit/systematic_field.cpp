#include "core/fit/systematic_field.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace gyrod::core::fit {

SystematicField::SystematicField(double u_begin_incr, double step_incr, int nodes, int modes)
    : u_begin_incr_(u_begin_incr), step_incr_(step_incr), nodes_(nodes), modes_(modes) {
  if (!(modes >= 1 && modes <= kMaxModes && nodes >= 2 && nodes <= kMaxNodes && step_incr > 0.0 &&
        std::isfinite(u_begin_incr) && std::isfinite(step_incr))) {
    throw InputError("systematic field: " + std::to_string(modes) + " modes on " + std::to_string(nodes) +
                     " nodes, step " + std::to_string(step_incr) + " incr: need 1-" + std::to_string(kMaxModes) +
                     " modes, 2-" + std::to_string(kMaxNodes) + " nodes and a finite step > 0");
  }
}

void SystematicField::set_value(int mode, int node, double value_incr) {
  if (mode < 0 || mode >= modes_ || node < 0 || node >= nodes_ || !std::isfinite(value_incr)) {
    throw InputError("systematic field: value " + std::to_string(value_incr) + " for mode " + std::to_string(mode) +
                     ", node " + std::to_string(node) + " out of range or not finite");
  }
  values_[static_cast<std::size_t>(mode * kMaxNodes + node)] = value_incr;
}

void SystematicField::values(double u_incr, std::span<double, kMaxModes> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  if (modes_ == 0 || !std::isfinite(u_incr)) return;
  const double pos = std::clamp((u_incr - u_begin_incr_) / step_incr_, 0.0, static_cast<double>(nodes_ - 1));
  const int k = std::min(static_cast<int>(pos), nodes_ - 2);
  const double f = pos - k;
  for (int m = 0; m < modes_; ++m) {
    const std::size_t at = static_cast<std::size_t>(m * kMaxNodes + k);
    out[static_cast<std::size_t>(m)] = values_[at] * (1.0 - f) + values_[at + 1] * f;
  }
}

}  // namespace gyrod::core::fit
