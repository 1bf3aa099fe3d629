#pragma once
// gyrod's command line (CLI11) and process set-up, with the pipeline passed in: the
// shipped executable passes the real one (daemon/gyrod.cpp), tests pass a fake.

#include <functional>
#include <memory>

#include "config/config.hpp"
#include "daemon/led_controller.hpp"
#include "daemon/pipeline.hpp"

namespace gyrod::daemon {

struct GyrodHooks {
  PipelineFactory make_pipeline;
  /// Default (empty): libgpiod for leds.chip, nothing if it is "".
  std::function<std::unique_ptr<LedBackend>(const config::LedConfig&)> make_leds;
};

/// Exit status: 0 clean end; 1 failure at run time; 2 bad command line or config.
int gyrod_main(int argc, char** argv, const GyrodHooks& hooks);

inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

}  // namespace gyrod::daemon
