#pragma once
// The instrument's return codes (GRC_*), named: a fault gyrod reports says
// "TMC_BUSY (1293): TMC is busy, no measurement done", not "rc 1293". The table holds
// the general codes and those of the subsystems gyrod calls (TMC angles, MOT drives, COM,
// ANG, AUT); an unknown code is still reported with its number. Facts from Leica's
// GeoCOM reference as GeoComPy and DMPACK list them.

#include <string>
#include <string_view>

namespace gyrod::link::geocom {

enum class CodeClass {
  ok,         ///< GRC_OK
  warning,    ///< the call did what was asked, with a restriction (e.g. angles without full tilt correction)
  transient,  ///< busy or asleep: the same call may succeed a moment later (retried)
  error,      ///< the call failed
};

struct ReturnCode {
  unsigned code = 0;
  std::string_view name;     ///< "TMC_BUSY"
  std::string_view meaning;  ///< what it means, in words
  CodeClass kind = CodeClass::error;
};

/// The entry for `code`, or nullptr if the table does not know it.
[[nodiscard]] const ReturnCode* find_return_code(unsigned code);
/// Its class; unknown codes are errors.
[[nodiscard]] CodeClass classify_return_code(unsigned code);
/// "TMC_BUSY (1293): TMC is busy, no measurement done"; "return code 4711 (unknown)".
[[nodiscard]] std::string describe_return_code(unsigned code);

// The codes gyrod itself tests for.
inline constexpr unsigned kGrcOk = 0;
inline constexpr unsigned kGrcNotImplemented = 5;
inline constexpr unsigned kGrcSysBusy = 13;
inline constexpr unsigned kGrcTmcNoFullCorrection = 1283;
inline constexpr unsigned kGrcTmcAccuracyGuarantee = 1284;
inline constexpr unsigned kGrcTmcAngleOk = 1285;
inline constexpr unsigned kGrcTmcAngleNotFullCorr = 1288;
inline constexpr unsigned kGrcTmcAngleNoAccGuaranty = 1289;
inline constexpr unsigned kGrcTmcAngleError = 1290;
inline constexpr unsigned kGrcTmcBusy = 1293;
inline constexpr unsigned kGrcMotBusy = 1793;
inline constexpr unsigned kGrcMotNotBusy = 1798;
inline constexpr unsigned kGrcComTimedOut = 3077;
inline constexpr unsigned kGrcComServerSleeping = 3108;

}  // namespace gyrod::link::geocom
