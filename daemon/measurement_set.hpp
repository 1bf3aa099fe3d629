#pragma once
// The export of a field set-up's results as the measurement-set file `gyroctl north
// FILE.json` reads: every quantity {"value": x, "sigma": s}. Which
// result feeds which quantity (docs/protocol.md, EXPORT):
//   t_m, w1t            mean and omega of the tape-zero measurement
//   u1, alpha_s1        mean and alpha_s of the gyro measurement at the first setting
//   u2, alpha_s2        the same for the second setting (a different alpha_s)
//   w1, w2              main and overtone frequency of those two (inverse-variance weighted)
//   w1k                 the tracking measurement's w1k: entered, or fitted to its circle readings
//   w2k                 the tracking measurement's omega (the fast oscillation is its
//                       main term: the scale is kept on the pointer)
//   alpha_s_k, u_k      the tracking mean of its readings and its mean on the scale
//                       (the tracking north, which gyroctl north compares with (15))
//   u, alpha_s, z       mean, alpha_s and z of the azimuth measurement
//   latitude_deg, scale_sign   stored with the results when they were measured
//
// The roles cannot be wrong: the azimuth is the gyro result with z, the settings are two
// distinct gyro results without z (at different alpha_s), and no result fills two roles.
// A result that is not converged, was recovered after a crash, or lacks what its role
// needs is refused with the reason, unless its role is named explicitly (then it is
// used and marked in the set). Results measured at different latitudes, with different
// scale signs, or (unless allowed) with different [scale] settings do not make a set.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "daemon/json_writer.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

/// Which results make the set. Roles named explicitly are taken whatever the checks say
/// (and marked in the set); results listed in `ids` take their role from their kind and
/// metadata and must pass the checks; any role left open takes the latest result that
/// suits it and passes the checks (those passed over are reported in `skipped`).
struct ExportSelection {
  std::optional<std::string> tape_zero;
  std::optional<std::string> gyro1;
  std::optional<std::string> gyro2;
  std::optional<std::string> tracking;
  std::optional<std::string> azimuth;
  std::vector<std::string> ids;  ///< listed: roles by kind (tape zero, tracking, gyro with z: azimuth, else a setting)
  bool allow_mixed_scale = false;  ///< results read with different [scale] settings (each calibrated on its own)

  bool operator==(const ExportSelection&) const = default;
};

/// What this gyrod's config says, for results from before the context was stored with them.
struct SiteInfo {
  std::optional<double> latitude_deg;
  int scale_sign = 1;
  double reading_sigma_gon = 0.001;  ///< sigma of an alpha_s or z given without one
};

struct Quantity {
  double value = 0.0;
  double sigma = 0.0;
};

/// One result used, for the set's `meta.results` (provenance).
struct SetMember {
  std::string role;
  std::string id;
  std::string kind;
  std::string started_utc;
  std::string source;
  std::string camera;
  std::string note;
};

struct MeasurementSet {
  std::map<std::string, Quantity> quantities;  ///< "w1", "u1", ... (the north input names)
  std::optional<double> latitude_deg;
  int scale_sign = 1;
  std::optional<ScaleSettings> scale;          ///< the [scale] all results were read with, if one
  std::map<std::string, std::string> sources;  ///< role ("tape_zero", "gyro1", ...) -> result id
  std::vector<std::string> missing;            ///< quantities nothing provided
  std::map<std::string, std::string> marked;   ///< role -> why its result would have been refused (named explicitly)
  std::vector<std::string> skipped;            ///< "ID: why" for results the automatic choice passed over
  std::vector<std::string> notes;              ///< e.g. the latitude came from gyrod's config
  std::vector<SetMember> members;              ///< in role order
};

/// Throws InputError naming the result and the rule: an unknown id, one of the wrong
/// kind for its role, a result in two roles, a gyro result with z as a setting (or one
/// without z as the azimuth), settings at the same alpha_s, a listed result that fails
/// the checks, mixed latitudes, scale signs or (unless allowed) scale settings.
[[nodiscard]] MeasurementSet build_measurement_set(const std::vector<SummaryRecord>& results,
                                                   const ExportSelection& selection, const SiteInfo& site);

/// Why `result` cannot fill `role` ("tape_zero", "gyro1", "gyro2", "tracking",
/// "azimuth") without being named explicitly; "" if it can.
[[nodiscard]] std::string refusal(const SummaryRecord& result, std::string_view role);

/// The EXPORT record's `marked` (role -> why), `skipped` and `notes` members (each only
/// when it has entries), written into an object the caller has opened.
void write_export_notes(JsonWriter& w, const MeasurementSet& set);

/// The measurement-set object itself: what `gyroctl export` writes to FILE.json, with a
/// `meta` object (sources, marked, skipped, the results used) that north ignores.
void write_measurement_set(JsonWriter& w, const MeasurementSet& set);

}  // namespace gyrod::daemon
