#pragma once
// One recording through gyrod's own pipeline, in this process: the same capture (the
// fake V4L2 device replaying a native recording, an image-sequence directory or a video
// file, as `gyrod --replay` does), readout, fitter and processing loop, the journal into
// the results store, and the measurement begun before the first frame, so that no frame
// is lost to start-up and the result equals a live measurement of the same frames bit
// for bit (docs/gyroctl.md, "evaluate").

#include <cstdint>
#include <filesystem>
#include <functional>

#include "config/config.hpp"
#include "daemon/records.hpp"

namespace gyrod::tools::gyroctl {

struct EvaluationProgress {
  /// Called every few hundred frames: frames so far and the latest frame's t.
  std::function<void(std::int64_t frames, double t_s)> frames;
};

/// Evaluates `source` as a measurement of `config.measurement.kind` with `metadata`
/// (alpha_s, z, w1k, notes, circle readings), journaled under `state_directory`.
/// Returns its result (SUMMARY, end "end-of-stream"). Throws InputError (a source that
/// is not a recording) or SystemError (the journal cannot write, the pipeline failed).
[[nodiscard]] daemon::SummaryRecord evaluate_recording(const config::Config& config,
                                                       const std::filesystem::path& source,
                                                       const daemon::MeasurementMetadata& metadata,
                                                       const std::filesystem::path& state_directory,
                                                       const EvaluationProgress& progress = {});

}  // namespace gyrod::tools::gyroctl
