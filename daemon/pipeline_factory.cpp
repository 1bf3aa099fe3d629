#include "daemon/pipeline_factory.hpp"

#include "daemon/measurement_pipeline.hpp"

namespace gyrod::daemon {

std::unique_ptr<Pipeline> make_pipeline(const config::Config& config) {
  return std::make_unique<MeasurementPipeline>(config);
}

}  // namespace gyrod::daemon
