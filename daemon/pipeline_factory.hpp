#pragma once
// The pipeline the shipped gyrod runs (capture -> readout -> fitter). Until it is
// integrated, make_pipeline() throws PipelineUnavailable and gyrod says so and exits
// 69: it never prints invented numbers.

#include "daemon/pipeline.hpp"

namespace gyrod::daemon {

[[nodiscard]] std::unique_ptr<Pipeline> make_pipeline(const config::Config& config);

}  // namespace gyrod::daemon
