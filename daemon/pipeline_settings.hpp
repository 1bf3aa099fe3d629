#pragma once
// From gyrod's configuration to the settings of the pipeline's parts: the capture
// (source, camera, pacing, simulation), the pointer readout and the oscillation fit.
// Pure functions, so the mapping is tested without threads or devices.

#include <string>

#include "capture/open_capture.hpp"
#include "config/config.hpp"
#include "core/fit/fit_config.hpp"
#include "core/readout/readout_config.hpp"
#include "daemon/pipeline.hpp"
#include "sim/scene_params.hpp"

namespace gyrod::daemon {

/// The simulation the `sim` source runs: [sim] preset, scene, seed, duration and fps.
[[nodiscard]] sim::SimulationParams simulation_params(const config::Config& config);

/// The source string capture::open_capture() takes: "sim", "v4l2:/dev/...", "replay:PATH".
[[nodiscard]] std::string capture_source(const config::Config& config);

/// Capture options: camera format, size, rate and controls; the pacing of a replay or
/// of the simulator; the simulation itself for `sim`; the drill's faults
/// ([source] faults; InputError naming the key if they do not parse).
[[nodiscard]] capture::CaptureOptions capture_options(const config::Config& config);

/// The readout's configuration from [scale] and [pointer]. For the `sim` source the
/// simulated display's own geometry (scale, pointer rows, polarity) is used instead:
/// the simulator knows where it draws, and a [scale] meant for a camera would not fit it.
[[nodiscard]] core::readout::ReadoutConfig readout_config(const config::Config& config);

/// The fit of one measurement: the kind's defaults, then [fit] and [fit.<kind>].
[[nodiscard]] core::fit::FitConfig fit_config(const MeasurementSetup& setup, double frame_rate_hz);

/// Every mapping above (capture, readout, the fit of each kind, the simulation), run as
/// start-up runs them: what gyrod --check-config and gyrod itself check before they
/// open anything, so a config one accepts the other does not refuse. Throws InputError.
void check_settings(const config::Config& config);

}  // namespace gyrod::daemon
