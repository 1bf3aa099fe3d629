#include "daemon/measurement_ids.hpp"

#include "daemon/utc_time.hpp"

namespace gyrod::daemon {

MeasurementIds::MeasurementIds(std::function<bool(const MeasurementId&)> taken) : taken_(std::move(taken)) {}

MeasurementId MeasurementIds::next(config::MeasurementKind kind, std::chrono::system_clock::time_point now) {
  const std::string base = utc_compact(now) + "-" + std::string(core::fit::to_string(kind));
  for (int n = 1;; ++n) {
    const std::string text = n == 1 ? base : base + "-" + std::to_string(n);
    const MeasurementId id(text);
    if (issued_.count(text) != 0 || (taken_ && taken_(id))) continue;
    issued_.insert(text);
    return id;
  }
}

}  // namespace gyrod::daemon
