#pragma once
// The pipeline the shipped gyrod runs: capture -> readout -> fitter
// (daemon/measurement_pipeline.hpp).

#include "daemon/pipeline.hpp"

namespace gyrod::daemon {

[[nodiscard]] std::unique_ptr<Pipeline> make_pipeline(const config::Config& config);

}  // namespace gyrod::daemon
