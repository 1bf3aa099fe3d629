#pragma once
// The export of a field set-up's results as the measurement-set file `gyroctl north
// FILE.json` reads (issue 5): every quantity {"value": x, "sigma": s}. Which result
// feeds which quantity (docs/protocol.md, EXPORT):
//   t_m                 mean of the tape-zero measurement
//   u1, alpha_s1        mean and alpha_s of the first gyro measurement at a setting
//   u2, alpha_s2        the same for the second setting (a different alpha_s)
//   w1, w2              main and overtone frequency of those gyro measurements
//                       (inverse-variance weighted mean of the two)
//   w1k                 the tracking measurement's w1k (entered: station readings)
//   w2k                 the tracking measurement's omega (the fast oscillation is its
//                       main term: the scale is kept on the pointer)
//   u, alpha_s, z       mean, alpha_s and z of the azimuth measurement (a gyro
//                       measurement with z)
//   latitude_deg, scale_sign   from the config ([site], [scale])
// Without an explicit choice, the latest suitable result of each role is used.
// A quantity nothing provides is left out and listed in `missing`.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "daemon/json_writer.hpp"
#include "daemon/records.hpp"

namespace gyrod::daemon {

/// Result ids chosen for each role; empty: the latest suitable one.
struct ExportSelection {
  std::optional<std::string> tape_zero;
  std::optional<std::string> gyro1;
  std::optional<std::string> gyro2;
  std::optional<std::string> tracking;
  std::optional<std::string> azimuth;

  bool operator==(const ExportSelection&) const = default;
};

struct SiteInfo {
  std::optional<double> latitude_deg;
  int scale_sign = 1;
  double reading_sigma_gon = 0.001;  ///< sigma of an alpha_s or z given without one
};

struct Quantity {
  double value = 0.0;
  double sigma = 0.0;
};

struct MeasurementSet {
  std::map<std::string, Quantity> quantities;  ///< "w1", "u1", ... (issue 5's names)
  std::optional<double> latitude_deg;
  int scale_sign = 1;
  std::map<std::string, std::string> sources;  ///< role ("tape_zero", "gyro1", ...) -> result id
  std::vector<std::string> missing;            ///< quantities nothing provided
};

/// Throws InputError if a selected id is unknown or of the wrong kind.
[[nodiscard]] MeasurementSet build_measurement_set(const std::vector<SummaryRecord>& results,
                                                   const ExportSelection& selection, const SiteInfo& site);

/// The measurement-set object itself: what `gyroctl export` writes to FILE.json.
void write_measurement_set(JsonWriter& w, const MeasurementSet& set);

}  // namespace gyrod::daemon
