#pragma once
// The GeoCOM procedures gyrod uses, on a GeocomClient: the angles (TMC_GetAngle5), who
// the instrument is (CSV_GetInstrumentName, _No, _DeviceConfig: its precision class
// gives the angle accuracy of its spec), and the drives of a motorised instrument
// (MOT_StartController, MOT_SetVelocity, MOT_StopController). Angles leave here in gon
// (400 per circle), velocities go in as rad/s (GeoCOM's unit).

#include <optional>
#include <string>

#include "link/geocom_client.hpp"

namespace gyrod::link {

struct AngleReading {
  double hz_gon = 0.0;  ///< horizontal circle, [0, 400)
  double v_gon = 0.0;   ///< vertical circle (zenith angle), [0, 400)
  /// Midway between request and reply: the instrument measures in between, so the
  /// stamp is within half the latency (<= 75 ms on a 150 ms link) of the true moment.
  Clock::time_point taken_at{};
  double latency_s = 0.0;  ///< request to reply
  unsigned rc = 0;         ///< a warning return code (angles valid, restricted), or 0
};

struct AngleResult {
  std::optional<AngleReading> reading;
  CallResult call;  ///< why there is no reading (call.fault), or a warning
};

struct InstrumentInfo {
  std::string name;                       ///< CSV_GetInstrumentName, e.g. "TS30"
  std::optional<long long> serial;        ///< CSV_GetInstrumentNo
  std::optional<int> precision_class;     ///< TPS_DEVICE_CLASS of CSV_GetDeviceConfig
  std::optional<double> accuracy_arcsec;  ///< the class's angle accuracy (ISO 17123-3, its spec)
  std::optional<bool> motorised;          ///< TPS_DEVICE_MOT in the device type
};

/// The angle accuracy in arc seconds of a TPS device precision class (GeoCOM's
/// TPS_DEVICE_CLASS: e.g. 203 TPS1200 1", 300 TS30/TM30 0.5"); nullopt for a class
/// whose spec the table does not hold.
[[nodiscard]] std::optional<double> class_accuracy_arcsec(int precision_class);

inline constexpr double kGonPerArcsec = 400.0 / 1296000.0;  ///< 1" = 0.30864 mgon

class TotalStation {
 public:
  explicit TotalStation(GeocomClient& client) : client_(client) {}

  /// One angle measurement (inclination mode automatic).
  [[nodiscard]] AngleResult read_angles(CallOptions options = {});
  /// Name, serial number and precision class; what the instrument does not answer
  /// stays empty.
  [[nodiscard]] InstrumentInfo identify();

  // Drives (motorised instruments): velocity mode, a horizontal velocity, stop.
  [[nodiscard]] CallResult start_velocity_mode(CallOptions options = {});
  /// |hz_rad_s| is clamped to GeoCOM's 0.79 rad/s; V stays still.
  [[nodiscard]] CallResult set_hz_velocity(double hz_rad_s, CallOptions options = {});
  [[nodiscard]] CallResult stop_drive(CallOptions options = {});

  [[nodiscard]] GeocomClient& client() { return client_; }

 private:
  GeocomClient& client_;
};

}  // namespace gyrod::link
