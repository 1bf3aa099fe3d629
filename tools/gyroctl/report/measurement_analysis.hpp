#pragma once
// What the report draws for one measurement, computed from its journal: the samples,
// a batch refit of them (core/fit/batch_fit.hpp: the model's curve with the phase and
// the overtone, which the journal's summary does not carry), the residuals and which
// frames the robust loss rejected, the residual spectrum, the running mean ± sigma from
// the FIT lines, when "you may stop" came on, and readout figures. The numbers the
// report prints as the result come from the journal's SUMMARY, exactly as `gyroctl
// results` shows them; the refit only draws the curve and the residuals.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/fit/sample_store.hpp"
#include "core/oscillation_model.hpp"
#include "tools/gyroctl/report/measurement_journal.hpp"

namespace gyrod::tools::gyroctl::report {

struct RunningMeanPoint {
  double t_s = 0.0;
  double mean_incr = 0.0;
  double sigma_incr = 0.0;
};

struct MeasurementAnalysis {
  // Samples with a position, in time order.
  std::vector<double> t_s;
  std::vector<double> u_incr;
  double span_s = 0.0;  ///< first to last sample with a position (or any sample)
  // The refit.
  bool has_model = false;
  core::OscillationModel model;              ///< valid when has_model
  std::vector<core::fit::SampleFlag> flags;  ///< per sample, from the refit's robust loss
  std::vector<double> residual_incr;         ///< u - full model
  std::vector<double> main_residual_incr;    ///< u - (b + d t + main term): the overtone and the noise
  std::int64_t rejected = 0;
  std::string refit_note;  ///< what the refit was (or why there is none)
  // Times of frames without a reading (lost frames have no time: counted from seq gaps).
  std::vector<double> unread_t_s;
  // Residual spectrum of main_residual_incr (Welch, Hann): amplitude of a sine, incr.
  std::vector<double> spectrum_omega_rad_s;
  std::vector<double> spectrum_amplitude_incr;
  double spectrum_resolution_rad_s = 0.0;
  // Running mean from the FIT lines, and when the state first was "converged".
  std::vector<RunningMeanPoint> running;
  std::optional<double> converged_at_s;
  double target_sigma_incr = 1e-3;
  bool target_from_journal = false;  ///< false: gyrod's default (the journal does not record it)
  // Readout and frames.
  std::int64_t samples = 0;  ///< SAMPLE lines
  std::int64_t with_position = 0;
  std::int64_t seq_gaps = 0;                    ///< frames missing between consecutive SAMPLE seqs
  std::map<std::string, std::int64_t> reasons;  ///< frames without a reading, by reason
  std::optional<double> max_camera_shift_px;
  std::optional<double> median_position_sigma_incr;
  // Adequacy of the model: residuals averaged over ~1 s scatter `white_ratio` times what
  // white noise of the same RMS would give (1: white; > 1.5: correlated residuals, the
  // sigmas are optimistic by about that factor).
  std::optional<double> residual_rms_incr;
  std::optional<double> white_ratio;
  double white_bin_s = 1.0;
  std::string verdict;
};

[[nodiscard]] MeasurementAnalysis analyse_measurement(const MeasurementJournal& journal);

/// The main term and drift of `model` only (b + d t + A e^{lam t} cos(w t + phi)).
[[nodiscard]] double main_term_at(const core::OscillationModel& model, double t_s);

}  // namespace gyrod::tools::gyroctl::report
