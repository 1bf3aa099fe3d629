#include "daemon/pipeline_factory.hpp"

namespace gyrod::daemon {

std::unique_ptr<Pipeline> make_pipeline(const config::Config& config) {
  throw PipelineUnavailable(std::string("the measurement pipeline (capture -> readout -> fitter) is not integrated in "
                                        "this build yet, so there is nothing to measure the ") +
                            config::to_string(config.source.kind) +
                            " source with; gyrod --check-config works, measuring does not");
}

}  // namespace gyrod::daemon
