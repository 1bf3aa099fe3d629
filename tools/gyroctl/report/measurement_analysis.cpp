#include "tools/gyroctl/report/measurement_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include <unsupported/Eigen/FFT>

#include "core/error.hpp"
#include "core/fit/batch_fit.hpp"
#include "core/fit/fit_config.hpp"
#include "tools/gyroctl/record_fields.hpp"

namespace gyrod::tools::gyroctl::report {

namespace {

using nlohmann::json;

core::fit::MeasurementKind kind_of(const std::string& kind) {
  try {
    return core::fit::parse_measurement_kind(kind);
  } catch (const InputError&) {
    return core::fit::MeasurementKind::gyro;
  }
}

void refit(const MeasurementJournal& journal, MeasurementAnalysis& a) {
  const json& result = journal.result();
  if (a.t_s.size() < 64) {
    a.refit_note = "too few samples to draw a fitted curve";
    return;
  }
  core::fit::FitConfig config = core::fit::FitConfig::defaults_for(kind_of(text(result, "kind")));
  // The terms gyrod's own fit carried (the journal does not record the [fit] config).
  config.fit_drift = number(result, "drift").has_value();
  config.fit_overtone = number(result, "omega2").has_value();
  if (const auto omega = number(result, "omega"); omega && *omega > 0) {
    config.nominal_period_s = 2.0 * std::numbers::pi / *omega;
  }
  config.expected_duration_s = std::max(1.0, a.span_s);
  try {
    const core::fit::BatchFitResult fit = core::fit::fit_batch(a.t_s, a.u_incr, config);
    if (!fit.has_fit) {
      a.refit_note = "no fitted curve: " + std::string(fit.estimate.criterion_text());
      return;
    }
    a.model = fit.model.to_oscillation_model(fit.x);
    a.has_model = true;
    a.flags = fit.flags;
    a.refit_note = "curve: batch refit of " + std::to_string(a.t_s.size()) + " samples (" +
                   (config.fit_overtone ? "with" : "without") + " overtone, " +
                   (config.fit_drift ? "with" : "without") + " drift, Huber loss)";
  } catch (const InputError& e) {
    a.refit_note = std::string("no fitted curve: ") + e.what();
  }
}

// Welch: Hann segments of up to 4096 frames, half overlapping, on the frame grid (gaps
// are zeros). Scaled so that a sine of amplitude a shows a peak of about a.
void spectrum(MeasurementAnalysis& a) {
  const std::size_t n = a.t_s.size();
  if (n < 128 || !a.has_model) return;
  const double dt = core::fit::median_interval_s(a.t_s);
  if (!(dt > 0.0)) return;
  const auto grid_n = static_cast<std::size_t>((a.t_s.back() - a.t_s.front()) / dt + 1.5);
  std::vector<double> grid(grid_n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(std::lround((a.t_s[i] - a.t_s.front()) / dt));
    if (k < grid_n) grid[k] = a.main_residual_incr[i];
  }
  std::size_t length = 64;
  while (length * 2 <= std::min<std::size_t>(grid_n, 4096)) length *= 2;
  std::vector<double> window(length);
  double window_sum = 0.0;
  for (std::size_t i = 0; i < length; ++i) {
    window[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(length));
    window_sum += window[i];
  }
  std::vector<double> power(length / 2 + 1, 0.0);
  std::vector<double> segment(length);
  std::vector<std::complex<double>> transformed;
  Eigen::FFT<double> fft;
  int segments = 0;
  for (std::size_t start = 0; start + length <= grid_n; start += length / 2) {
    double mean = 0.0;
    for (std::size_t i = 0; i < length; ++i) mean += grid[start + i];
    mean /= static_cast<double>(length);
    for (std::size_t i = 0; i < length; ++i) segment[i] = (grid[start + i] - mean) * window[i];
    fft.fwd(transformed, segment);
    for (std::size_t k = 0; k < power.size(); ++k) power[k] += std::norm(transformed[k]);
    ++segments;
  }
  if (segments == 0) return;
  a.spectrum_resolution_rad_s = 2.0 * std::numbers::pi / (static_cast<double>(length) * dt);
  for (std::size_t k = 1; k < power.size(); ++k) {
    a.spectrum_omega_rad_s.push_back(static_cast<double>(k) * a.spectrum_resolution_rad_s);
    a.spectrum_amplitude_incr.push_back(2.0 * std::sqrt(power[k] / segments) / window_sum);
  }
}

void adequacy(MeasurementAnalysis& a) {
  if (!a.has_model) return;
  double sum2 = 0.0;
  std::int64_t used = 0;
  for (std::size_t i = 0; i < a.residual_incr.size(); ++i) {
    if (a.flags[i] == core::fit::SampleFlag::rejected || a.flags[i] == core::fit::SampleFlag::invalid) continue;
    sum2 += a.residual_incr[i] * a.residual_incr[i];
    ++used;
  }
  if (used < 100) return;
  const double rms = std::sqrt(sum2 / static_cast<double>(used));
  a.residual_rms_incr = rms;
  // Bin means over ~1 s (a whole number of overtone periods does not matter: the
  // residual of the full model has the overtone taken out).
  a.white_bin_s = std::max(1.0, a.span_s / 2000.0);
  std::vector<double> bin_sum;
  std::vector<double> bin_count;
  for (std::size_t i = 0; i < a.residual_incr.size(); ++i) {
    if (a.flags[i] == core::fit::SampleFlag::rejected || a.flags[i] == core::fit::SampleFlag::invalid) continue;
    const auto b = static_cast<std::size_t>((a.t_s[i] - a.t_s.front()) / a.white_bin_s);
    if (b >= bin_sum.size()) {
      bin_sum.resize(b + 1, 0.0);
      bin_count.resize(b + 1, 0.0);
    }
    bin_sum[b] += a.residual_incr[i];
    bin_count[b] += 1.0;
  }
  double z2 = 0.0;
  int bins = 0;
  for (std::size_t b = 0; b < bin_sum.size(); ++b) {
    if (bin_count[b] < 4) continue;
    const double mean = bin_sum[b] / bin_count[b];
    const double expected_sigma = rms / std::sqrt(bin_count[b]);
    z2 += mean * mean / (expected_sigma * expected_sigma);
    ++bins;
  }
  if (bins < 10) return;
  a.white_ratio = std::sqrt(z2 / bins);
  char text[200];
  if (*a.white_ratio <= 1.5) {
    std::snprintf(text, sizeof text,
                  "adequate: residuals averaged over %.3g s scatter %.2f x what white noise would; the sigmas hold",
                  a.white_bin_s, *a.white_ratio);
  } else {
    std::snprintf(text, sizeof text,
                  "correlated residuals: averaged over %.3g s they scatter %.2f x what white noise would; "
                  "the sigmas are optimistic by about that factor",
                  a.white_bin_s, *a.white_ratio);
  }
  a.verdict = text;
}

}  // namespace

double main_term_at(const core::OscillationModel& model, double t_s) {
  return model.mean_incr + model.drift_incr_per_s * t_s + model.main.at(t_s);
}

MeasurementAnalysis analyse_measurement(const MeasurementJournal& journal) {
  MeasurementAnalysis a;
  std::vector<double> sigmas;
  std::optional<std::int64_t> previous_seq;
  double last_t = -std::numeric_limits<double>::infinity();
  for (const JournalSample& s : journal.samples) {
    ++a.samples;
    if (previous_seq && s.seq > *previous_seq + 1) a.seq_gaps += s.seq - *previous_seq - 1;
    previous_seq = s.seq;
    if (s.camera_shift_px) {
      a.max_camera_shift_px = std::max(a.max_camera_shift_px.value_or(0.0), std::abs(*s.camera_shift_px));
    }
    if (s.position_sigma_incr) sigmas.push_back(*s.position_sigma_incr);
    if (!s.position_incr) {
      ++a.reasons[s.reason];
      if (std::isfinite(s.t_s)) a.unread_t_s.push_back(s.t_s);
      continue;
    }
    ++a.with_position;
    // The fit takes increasing times only (gyrod's fitter skips the others too).
    if (!std::isfinite(s.t_s) || !std::isfinite(*s.position_incr) || s.t_s <= last_t) continue;
    last_t = s.t_s;
    a.t_s.push_back(s.t_s);
    a.u_incr.push_back(*s.position_incr);
  }
  if (!sigmas.empty()) {
    std::nth_element(sigmas.begin(), sigmas.begin() + static_cast<std::ptrdiff_t>(sigmas.size() / 2), sigmas.end());
    a.median_position_sigma_incr = sigmas[sigmas.size() / 2];
  }
  if (!a.t_s.empty()) a.span_s = a.t_s.back() - a.t_s.front();
  refit(journal, a);
  if (a.has_model) {
    a.residual_incr.resize(a.t_s.size());
    a.main_residual_incr.resize(a.t_s.size());
    for (std::size_t i = 0; i < a.t_s.size(); ++i) {
      a.residual_incr[i] = a.u_incr[i] - a.model.position_at(a.t_s[i]);
      a.main_residual_incr[i] = a.u_incr[i] - main_term_at(a.model, a.t_s[i]);
      if (a.flags[i] == core::fit::SampleFlag::rejected) ++a.rejected;
    }
  }
  spectrum(a);
  adequacy(a);

  const json& result = journal.result();
  if (const auto target = number(result, "target_sigma_incr")) {
    a.target_sigma_incr = *target;
    a.target_from_journal = true;
  } else if (const auto target_h = number(journal.header, "target_sigma_incr")) {
    a.target_sigma_incr = *target_h;
    a.target_from_journal = true;
  }
  for (const JournalFit& f : journal.fits) {
    const auto mean = number(f.fields, "mean");
    const auto sigma = number(f.fields, "mean_sigma");
    if (mean && sigma) a.running.push_back({f.t_s, *mean, *sigma});
    if (!a.converged_at_s && text(f.fields, "state") == "converged") a.converged_at_s = f.t_s;
  }
  if (journal.summary.is_object()) {
    const auto mean = number(journal.summary, "mean");
    const auto sigma = number(journal.summary, "mean_sigma");
    const auto t = number(journal.summary, "t");
    if (mean && sigma && t && (a.running.empty() || *t > a.running.back().t_s))
      a.running.push_back({*t, *mean, *sigma});
  }
  return a;
}

}  // namespace gyrod::tools::gyroctl::report
