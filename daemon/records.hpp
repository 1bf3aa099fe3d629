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

#include "config/config.hpp"
#include "daemon/fit_curve.hpp"

namespace gyrod::daemon {

using config::MeasurementKind;

/// The fitter's state (issue 4); idle: no measurement is running.
enum class FitState { idle, acquiring, estimating, converged };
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

/// The running or final estimate of the oscillation fit. JSON names in brackets.
struct FitFields {
  std::optional<double> mean_incr;             ///< [mean] b, the oscillation's mean position
  std::optional<double> mean_sigma_incr;       ///< [mean_sigma]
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
  FitState state = FitState::idle;             ///< [state]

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
  std::string_view reason;                    ///< [reason] why there is no position; static storage only
  std::optional<std::int64_t> frames_lost;    ///< [frames_lost] lost so far in this measurement
  MeasurementId measurement;                  ///< [measurement] id of the running measurement; empty when idle
  FitFields fit;
  FitCurve curve;  ///< the fit's full curve (not in FRAME): HISTORY draws it
};
static_assert(std::is_trivially_copyable_v<FrameRecord>, "FrameRecord travels through the handoff by copy");

/// A total-station reading or an entered quantity with its sigma.
struct Reading {
  double value = 0.0;
  std::optional<double> sigma;

  bool operator==(const Reading&) const = default;
};

/// What the surveyor tells gyrod about a measurement (START, STOP, ANNOTATE).
struct MeasurementMetadata {
  std::optional<Reading> alpha_s_gon;  ///< [alpha_s, alpha_s_sigma] direction of the scale zero, gon
  std::optional<Reading> z_gon;        ///< [z, z_sigma] pointing to the target, gon
  std::optional<Reading> w1k_rad_s;    ///< [w1k, w1k_sigma] tracking: slow frequency from the station readings
  std::optional<std::string> note;     ///< [note] free text

  /// Fields set in `other` replace ours.
  void merge(const MeasurementMetadata& other);
  bool operator==(const MeasurementMetadata&) const = default;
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
};

}  // namespace gyrod::daemon
