#pragma once
// gyrod's configuration as plain structs: one struct per TOML section of the config file
// (config/gyrod.toml is the commented example; docs/config.md the reference). Every
// field's initialiser is the default a key takes when the file leaves it out. Optional
// keys without a default (priors, the site latitude, LED lines) are std::optional.
// The loader (config/config_loader.hpp) fills these and validates every value; the
// daemon maps them onto the readout, fitter and capture configurations.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/fit/fit_config.hpp"
#include "core/readout/readout_config.hpp"

namespace gyrod::config {

/// What a measurement measures (NOTES.md, "Who uses it and how"): the fitter's type.
using MeasurementKind = core::fit::MeasurementKind;

/// How fast a replay or the simulator delivers frames.
struct Pacing {
  enum class Mode { realtime, max, factor };
  Mode mode = Mode::realtime;
  double factor = 1.0;  ///< speed-up over real time when mode == factor

  bool operator==(const Pacing&) const = default;
};

struct SourceConfig {
  enum class Kind { sim, v4l2, replay };
  Kind kind = Kind::sim;
  std::string path;  ///< the V4L2 device (v4l2) or the recording (replay); empty for sim
  Pacing speed;      ///< pacing of replay sources
  /// Drill and test facility: faults the fake V4L2 device injects into a replay or the
  /// simulator, e.g. "unplug@100:0.5,gap@300:5" (capture/fault_plan.hpp). Empty: none.
  /// A camera cannot be faulted this way (the loader rejects the key for v4l2 sources).
  std::string faults;

  bool operator==(const SourceConfig&) const = default;
};

struct SimConfig {
  std::string preset = "gyro";  ///< "gyro" | "tape-zero" (sim/scene_params.hpp)
  std::string scene = "clean";  ///< "clean" | "hard"
  std::uint64_t seed = 1;
  /// 10x real time: the Table 2 gyro period (~453 s) passes in ~45 s, so a newcomer
  /// sees the mean converge within a minute.
  Pacing speed{Pacing::Mode::factor, 10.0};
  double duration_s = 900.0;  ///< simulated measurement length (seconds of simulated time)
  double fps = 25.0;

  bool operator==(const SimConfig&) const = default;
};

/// The gyro scale in the image (docs/readout.md). mode "ticks": through the ticks seen in
/// every frame, labelled by zero_px (the zero tick is the one nearest it), sign and the
/// nominal px_per_incr; "linear": x_px = zero_px + sign * px_per_incr * u_incr (NOTES.md,
/// section 3.1).
struct ScaleConfig {
  double zero_px = 320.0;
  double px_per_incr = 15.625;
  int sign = +1;
  std::string mode = "ticks";  ///< "ticks" | "linear"
  /// Image rows [y0, y1) where every tick shows; absent: found in each measurement's first frame.
  std::optional<std::array<int, 2>> tick_rows;
  /// Correct readings by the camera shift the tick comb shows (off: only flag it).
  bool compensate_camera_shift = false;

  bool operator==(const ScaleConfig&) const = default;
};

struct PointerConfig {
  using Polarity = core::readout::Polarity;
  std::array<int, 2> rows{240, 330};  ///< half-open image-row range [y0, y1) holding the pointer
  Polarity polarity = Polarity::dark;
  // Optional readout tuning (docs/readout.md).
  int tracking_half_width_px = 12;    ///< half width of the search window around the last position
  double min_contrast_dn = 10.0;      ///< a pointer shallower than this is "no pointer"
  std::string tick_masking = "auto";  ///< "auto" | "on" | "off": leave tick columns out of the profile fit

  bool operator==(const PointerConfig&) const = default;
};

/// A Gaussian prior value ± sigma.
struct Prior {
  double value = 0.0;
  double sigma = 0.0;

  bool operator==(const Prior&) const = default;
};

/// Model options and priors of one measurement kind.
struct FitKindConfig {
  bool drift = false;                  ///< fit an offset drift d*t
  bool overtone = false;               ///< fit the fast overtone A2 e^{lam2 t} cos(w2 t + phi2)
  std::optional<Prior> omega_rad_s;    ///< prior on the main angular frequency
  std::optional<Prior> damping_per_s;  ///< prior on lam (negative for a decaying oscillation)

  bool operator==(const FitKindConfig&) const = default;
};

struct FitConfig {
  double target_sigma_incr = 0.001;  ///< sigma of the mean at which a measurement is "converged"
  bool robust = true;                ///< robust loss against bumps and misreads
  FitKindConfig gyro{false, true, std::nullopt, std::nullopt};
  FitKindConfig tape_zero{true, false, std::nullopt, std::nullopt};
  /// Tracking keeps the scale zero on the pointer: the fast oscillation (w2K) is the
  /// main term on the gyro scale, so no overtone.
  FitKindConfig tracking{false, false, std::nullopt, std::nullopt};

  [[nodiscard]] const FitKindConfig& of(MeasurementKind kind) const;
  bool operator==(const FitConfig&) const = default;
};

struct SocketConfig {
  enum class Overflow { drop, disconnect };
  std::string path = "/run/gyrod/gyrod.sock";
  unsigned mode = 0660;  ///< permission bits of the socket file
  std::string group;     ///< group owning the socket; empty: the daemon's own group
  int max_clients = 64;
  std::size_t client_buffer_bytes = 65536;  ///< per-client output buffer
  std::size_t max_line_bytes = 4096;        ///< longest request line a client may send
  Overflow overflow = Overflow::drop;       ///< what happens to a client whose buffer is full
  double stall_timeout_s = 30.0;            ///< a client that takes nothing for this long is dropped
  double idle_timeout_s = 60.0;             ///< a client that neither watches nor talks this long is dropped; 0: never
  double max_requests_per_s = 1000.0;       ///< per client, in bursts of up to twice that

  bool operator==(const SocketConfig&) const = default;
};

struct LedConfig {
  std::string chip;  ///< gpiochip name or path ("gpiochip0", "/dev/gpiochip0"); empty: no LEDs
  bool active_low = false;
  std::optional<unsigned> heartbeat;  ///< line offsets on the chip; absent: LED not fitted
  std::optional<unsigned> pointer;
  std::optional<unsigned> converged;
  std::optional<unsigned> fault;

  bool operator==(const LedConfig&) const = default;
};

struct JournalConfig {
  std::string directory = "/var/lib/gyrod";  ///< systemd's StateDirectory=gyrod
  double fsync_interval_s = 1.0;             ///< at most this long between fdatasync calls

  bool operator==(const JournalConfig&) const = default;
};

struct CameraConfig {
  std::string format = "MJPG";  ///< V4L2 fourcc: "GREY" | "YUYV" | "MJPG"
  int width_px = 640;
  int height_px = 480;
  double fps = 25.0;
  std::optional<double> exposure_ms;   ///< manual exposure; absent: leave the driver's value
  std::optional<int> gain;             ///< manual gain in driver units; absent: leave it
  std::optional<int> white_balance_k;  ///< manual white balance temperature; absent: leave it
  std::optional<int> focus;            ///< manual focus (focus_absolute, driver units); absent: leave it
  int power_line_hz = 50;              ///< 0 (off), 50 or 60: anti-flicker filter
  // Auto exposure, exposure priority, auto gain, auto white balance and autofocus are
  // always switched off (capture/camera_controls.hpp): each ruins a measurement.

  bool operator==(const CameraConfig&) const = default;
};

struct MeasurementConfig {
  /// Start a measurement with the first frame. Absent: yes for sim and replay sources,
  /// no for a camera (the surveyor starts it with `gyroctl start`).
  std::optional<bool> autostart;
  MeasurementKind kind = MeasurementKind::gyro;  ///< kind of an automatically started measurement

  [[nodiscard]] bool autostart_for(SourceConfig::Kind source) const;
  bool operator==(const MeasurementConfig&) const = default;
};

struct SiteConfig {
  std::optional<double> latitude_deg;  ///< for the export to `gyroctl north`
  double reading_sigma_gon = 0.001;    ///< sigma of a total-station reading (alpha_s, z) not given one

  bool operator==(const SiteConfig&) const = default;
};

/// The total station on a serial port (docs/total-station.md): gyrod reads
/// alpha_s at START/STOP, z for `gyroctl target` and the circle during tracking runs.
struct TotalStationConfig {
  bool enabled = false;                 ///< off by default: gyrod does not touch a serial port it was not given
  std::string device = "/dev/ttyUSB0";  ///< e.g. /dev/ttyUSB0, /dev/serial/by-id/..., /dev/rfcomm0; "sim": simulated
  int baud = 19200;                     ///< the instrument's interface setting (GeoCOM's default 19200)
  std::string protocol = "geocom";      ///< Leica GeoCOM (the only one today)
  /// sigma of one reading; absent: the instrument's spec (its precision class), else site.reading_sigma_gon
  std::optional<double> reading_sigma_gon;
  int setting_readings = 5;       ///< readings averaged for alpha_s at START and at STOP, and for z
  double tracking_rate_hz = 1.0;  ///< circle readings per second during a tracking run (>= 1)
  double reply_timeout_s = 1.0;   ///< one request's reply timeout (two retries follow)

  bool operator==(const TotalStationConfig&) const = default;
};

struct Config {
  SourceConfig source;
  SimConfig sim;
  ScaleConfig scale;
  PointerConfig pointer;
  FitConfig fit;
  SocketConfig socket;
  LedConfig leds;
  JournalConfig journal;
  CameraConfig camera;
  MeasurementConfig measurement;
  SiteConfig site;
  TotalStationConfig total_station;

  bool operator==(const Config&) const = default;
};

// Names as they appear in the config file and on the socket (a kind's name:
// core::fit::to_string).
[[nodiscard]] std::optional<MeasurementKind> measurement_kind_from(std::string_view name);
[[nodiscard]] const char* to_string(SourceConfig::Kind kind);
[[nodiscard]] std::string to_string(const Pacing& pacing);

}  // namespace gyrod::config
