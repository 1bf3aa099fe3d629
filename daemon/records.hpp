#pragma once
// The records gyrod publishes on its socket, writes to --stdout and keeps in its
// journal, as plain structs. docs/protocol.md documents each as a table; the field
// names there are the JSON names (record_serializer.hpp). A field without a value is
// an empty optional and is omitted from the JSON, never written as null or as an
// invented number. Per-frame types (FrameRecord and what it holds) are trivially
// copyable, so they travel through the lock-free handoff without allocation.

#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "config/config.hpp"
#include "core/fit/readings_fit.hpp"
#include "daemon/fit_curve.hpp"
#include "daemon/total_station_status.hpp"

namespace gyrod::daemon {

using config::MeasurementKind;

/// The fitter's state; idle: no measurement is running; suspect: a check of the
/// fit against the data failed, never converged while it holds.
enum class FitState { idle, acquiring, estimating, converged, suspect };
[[nodiscard]] const char* to_string(FitState state);
[[nodiscard]] std::optional<FitState> fit_state_from(std::string_view name);

/// A measurement's id, e.g. "20250301-101502-gyro": fixed capacity, no allocation.
class MeasurementId {
 public:
  static constexpr std::size_t kCapacity = 47;
  MeasurementId() = default;
  /// Truncates to kCapacity characters.
  explicit MeasurementId(std::string_view text);
  [[nodiscard]] std::string_view view() const { return {chars_.data(), size_}; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  bool operator==(const MeasurementId& other) const { return view() == other.view(); }

 private:
  std::array<char, kCapacity> chars_{};
  std::uint8_t size_ = 0;
};

/// A fixed-capacity text (no allocation per frame), NUL-terminated.
struct FixedText {
  std::array<char, 224> chars{};
  void assign(std::string_view text);
  [[nodiscard]] std::string_view view() const { return {chars.data()}; }
  [[nodiscard]] bool empty() const { return chars[0] == '\0'; }
  bool operator==(const FixedText& other) const { return view() == other.view(); }
};

/// The running or final estimate of the oscillation fit. JSON names in brackets.
struct FitFields {
  std::optional<double> mean_incr;             ///< [mean] b, the oscillation's mean position
  std::optional<double> mean_sigma_incr;       ///< [mean_sigma] the total: stat and sys in quadrature
  std::optional<double> mean_sigma_stat_incr;  ///< [mean_sigma_stat] the part that averages down with the data
  std::optional<double> mean_sigma_sys_incr;   ///< [mean_sigma_sys] the part that does not (scale map, ...)
  std::optional<double> omega_rad_s;           ///< [omega] angular frequency w
  std::optional<double> omega_sigma_rad_s;     ///< [omega_sigma]
  std::optional<double> amplitude_incr;        ///< [amplitude] A
  std::optional<double> amplitude_sigma_incr;  ///< [amplitude_sigma]
  std::optional<double> damping_per_s;         ///< [damping] lam of model (40), negative when decaying
  std::optional<double> damping_sigma_per_s;   ///< [damping_sigma]
  std::optional<double> drift_incr_per_s;      ///< [drift] d of the drift term, if fitted
  std::optional<double> omega2_rad_s;          ///< [omega2] overtone angular frequency, if fitted
  std::optional<double> omega2_sigma_rad_s;    ///< [omega2_sigma]
  std::optional<double> residual_rms_incr;     ///< [residual_rms]
  std::optional<double> time_to_target_s;      ///< [time_to_target] predicted s until mean_sigma <= target
  std::optional<double> residual_chi2;         ///< [residual_chi2] residual chi2/dof against the readout's sigma
  std::optional<double> sigma_inflation;       ///< [sigma_inflation] factor on the sigmas for correlated residuals
  std::optional<double> rejected_recent;  ///< [rejected_recent] share of the recent frames the robust loss rejected
  std::optional<MeasurementKind> likely_kind;  ///< [likely_kind] the kind the data look like (the wrong kind)
  FitState state = FitState::idle;             ///< [state]
  FixedText state_reason;                      ///< [state_reason] why the state is what it is, in words

  bool operator==(const FitFields&) const = default;
};

/// One frame's result: the FRAME record.
struct FrameRecord {
  std::int64_t seq = 0;                       ///< [seq] frame number since the source started; gaps: lost frames
  std::optional<double> t_s;                  ///< [t] s since the measurement's first frame; absent when idle
  std::optional<double> position_incr;        ///< [position] pointer on the gyro scale
  std::optional<double> position_px;          ///< [position_px] pointer's image column
  std::optional<double> position_sigma_incr;  ///< [position_sigma] 1-sigma of this frame's position
  std::optional<double> camera_shift_px;      ///< [camera_shift_px] scale's shift in the image since the start
  std::string_view scale;         ///< [scale] "ticks" | "linear": how position was converted; static storage
  std::string_view scale_reason;  ///< [scale_reason] why the tick scale is not converting; static storage
  // The tick scale's reference, for STATUS only (not in FRAME): what was seen against [scale].
  std::string_view scale_model;                ///< [scale_model] "linear" | "rotated" | "radial" | "radial2"
  std::optional<std::int64_t> scale_ticks;     ///< [scale_ticks] ticks in the reference
  std::optional<double> scale_zero_offset_px;  ///< [scale_zero_offset_px] scale.zero_px minus the zero tick seen
  std::optional<double> scale_pitch_ratio;     ///< [scale_pitch_ratio] pitch seen / scale.px_per_incr
  std::string_view reason;                     ///< [reason] why there is no position; static storage only
  std::optional<std::int64_t> frames_lost;     ///< [frames_lost] lost so far in this measurement
  MeasurementId measurement;                   ///< [measurement] id of the running measurement; empty when idle
  FitFields fit;
  FitCurve curve;  ///< the fit's full curve (not in FRAME): HISTORY draws it
};
static_assert(std::is_trivially_copyable_v<FrameRecord>, "FrameRecord travels through the handoff by copy");

/// Something the fit says once, at one frame: the EVENT record.
struct FitEventRecord {
  MeasurementId measurement;      ///< [measurement]
  std::int64_t seq = 0;           ///< [seq] the frame at which it was seen
  std::optional<double> t_s;      ///< [t] s since the measurement's first frame
  const char* event = "";         ///< [event] rejected_run | rejected_run_end | suspect | suspect_end (static storage)
  std::optional<double> since_s;  ///< [since] t at which the condition began
  std::optional<std::int64_t> frames;  ///< [frames] rejected_run*: frames the robust loss rejected in the run
  FixedText message;                   ///< [message] what happened and what to do, in words
};
static_assert(std::is_trivially_copyable_v<FitEventRecord>, "FitEventRecord travels through the handoffs by copy");

/// A total-station reading or an entered quantity with its sigma.
struct Reading {
  double value = 0.0;
  std::optional<double> sigma;

  bool operator==(const Reading&) const = default;
};

/// A note and when it was given (gyrod's clock).
struct Note {
  std::string utc;   ///< [utc] ISO 8601; empty until gyrod stamps it
  std::string text;  ///< [text]

  bool operator==(const Note&) const = default;
};

/// A total-station circle reading during tracking (READING): t on the measurement's axis.
using CircleReading = core::fit::CircleReading;

/// What the surveyor tells gyrod about a measurement (START, STOP, ANNOTATE, READING).
struct MeasurementMetadata {
  std::optional<Reading> alpha_s_gon;   ///< [alpha_s, alpha_s_sigma] direction of the scale zero, gon
  std::optional<Reading> z_gon;         ///< [z, z_sigma] pointing to the target, gon
  std::optional<Reading> w1k_rad_s;     ///< [w1k, w1k_sigma] tracking: slow frequency, entered
  std::vector<Note> notes;              ///< [notes] appended, never replaced ([note]: their texts)
  std::vector<CircleReading> readings;  ///< tracking: circle readings (journal: [circle_readings])

  /// The readings alpha_s, z, w1k in `other` replace ours (a correction); notes and circle
  /// readings are appended.
  void merge(const MeasurementMetadata& other);
  [[nodiscard]] bool empty() const { return *this == MeasurementMetadata{}; }
  /// The notes' texts, "; " between them ([note]).
  [[nodiscard]] std::string note_text() const;
  bool operator==(const MeasurementMetadata&) const = default;
};

/// The px -> incr map a measurement was read with ([scale] of the config).
struct ScaleSettings {
  double zero_px = 0.0;                  ///< [zero_px]
  double px_per_incr = 0.0;              ///< [px_per_incr]
  int sign = 1;                          ///< [sign]
  bool compensate_camera_shift = false;  ///< [compensate_camera_shift]
  std::string mode = "linear";           ///< [mode] scale.mode: "ticks" | "linear" (absent in older journals: linear)

  bool operator==(const ScaleSettings&) const = default;
};

/// Where and how a measurement was taken, stored with it when it starts, so that its
/// export does not depend on the gyrod that answers later (docs/protocol.md).
struct MeasurementContext {
  std::optional<double> latitude_deg;       ///< [latitude_deg] site.latitude_deg
  std::optional<double> reading_sigma_gon;  ///< [reading_sigma_gon] site.reading_sigma_gon
  std::optional<ScaleSettings> scale;       ///< [scale] absent: a result from before gyrod stored it
  std::string source;                       ///< [source] e.g. "v4l2:/dev/video0", "replay:/data/a.gyrodrec", "sim"
  std::string camera;                       ///< [camera] the camera's identity (card, bus), if known

  bool operator==(const MeasurementContext&) const = default;
};

/// The readings fit of a tracking measurement (core/fit/readings_fit.hpp), derived from
/// its readings whenever they change.
struct ReadingsFitFields {
  std::int64_t readings = 0;               ///< [readings]
  std::int64_t used = 0;                   ///< [readings_used]
  std::int64_t rejected = 0;               ///< [readings_rejected] blunders left out
  std::string reason;                      ///< [readings_reason] why w1k is not determined; empty: it is
  std::optional<double> w1k_rad_s;         ///< [w1k] unless one was entered
  std::optional<double> w1k_sigma_rad_s;   ///< [w1k_sigma]
  std::optional<double> mean_gon;          ///< [readings_mean] N, the tracking mean
  std::optional<double> mean_sigma_gon;    ///< [readings_mean_sigma]
  std::optional<double> amplitude_gon;     ///< [readings_amplitude]
  std::optional<double> damping_per_s;     ///< [readings_damping]
  std::optional<double> residual_rms_gon;  ///< [readings_residual_rms]

  bool operator==(const ReadingsFitFields&) const = default;
};

/// How a measurement ended.
enum class EndReason { stopped, end_of_stream, shutdown, source_lost, recovered };
[[nodiscard]] const char* to_string(EndReason reason);
[[nodiscard]] std::optional<EndReason> end_reason_from(std::string_view name);

/// A measurement's header: the MEASUREMENT record (event "started").
struct MeasurementInfo {
  MeasurementId id;                              ///< [id]
  MeasurementKind kind = MeasurementKind::gyro;  ///< [kind]
  std::string started_utc;                       ///< [started] ISO 8601, UTC
  MeasurementMetadata metadata;
  MeasurementContext context;
  std::optional<ReadingsFitFields> readings_fit;  ///< with readings: their fit (daemon/measurement_annotation.hpp)

  bool operator==(const MeasurementInfo&) const = default;
};

/// The end of a measurement: the SUMMARY record, and an entry of RESULTS.
struct SummaryRecord {
  MeasurementInfo info;
  std::string ended_utc;               ///< [ended]
  std::optional<double> t_s;           ///< [t] duration: t of the last frame
  std::int64_t frames = 0;             ///< [frames] frames in the measurement
  std::int64_t frames_lost = 0;        ///< [frames_lost] frames lost (gaps, errors, queue drops)
  EndReason end = EndReason::stopped;  ///< [end]
  FitFields fit;

  bool operator==(const SummaryRecord&) const = default;
};

/// The STATUS record: what gyrod is doing now.
struct StatusRecord {
  std::string source;                          ///< [source] e.g. "sim", "v4l2:/dev/video0"
  std::string source_state;                    ///< [source_state] starting | streaming | waiting | ended | failed
  double fps = 0.0;                            ///< [fps] frames processed per second, last second
  std::int64_t frames = 0;                     ///< [frames] frames processed since gyrod started
  std::int64_t frames_lost = 0;                ///< [frames_lost] frames the source lost since gyrod started
  std::int64_t dropped = 0;                    ///< [dropped] frames not published (handoff to the socket full)
  std::int64_t clients = 0;                    ///< [clients] connected clients
  double uptime_s = 0.0;                       ///< [uptime] s since gyrod started
  bool journal_ok = true;                      ///< [journal] "ok" | "failing"
  std::int64_t recovered = 0;                  ///< [recovered] measurements recovered from the journal at start
  std::optional<MeasurementInfo> measurement;  ///< the running measurement ([measurement], [kind], ...)
  std::optional<FrameRecord> latest;           ///< the latest frame ([seq], [t], [position], fit fields)
  TotalStationStatus total_station;  ///< [total_station] off | connected | disconnected, [total_station_reason], ...
};

}  // namespace gyrod::daemon
