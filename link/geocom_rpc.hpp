#pragma once
// The GeoCOM procedures gyrod calls, by number (facts from Leica's GeoCOM reference as
// GeoComPy and DMPACK list them), and their names for messages.

#include <string_view>

namespace gyrod::link::geocom::rpc {

inline constexpr unsigned kComNullProc = 0;              ///< is anybody there
inline constexpr unsigned kTmcGetAngle5 = 2107;          ///< (inclination mode) -> Hz, V [rad]
inline constexpr unsigned kCsvGetInstrumentNo = 5003;    ///< -> serial number
inline constexpr unsigned kCsvGetInstrumentName = 5004;  ///< -> "name"
inline constexpr unsigned kCsvGetDeviceConfig = 5035;    ///< -> precision class, device type bits
inline constexpr unsigned kMotStartController = 6001;    ///< (mode; 1: constant velocity)
inline constexpr unsigned kMotStopController = 6002;     ///< (mode; 0: slow down normally)
inline constexpr unsigned kMotSetVelocity = 6004;        ///< (Hz, V velocity [rad/s], |v| <= 0.79)

inline constexpr long kInclinationAuto = 1;       ///< TMC_INCLINE_PRG: the instrument decides
inline constexpr long kControllerVelocity = 1;    ///< MOT_MODE: MOT_OCONST
inline constexpr long kStopNormal = 0;            ///< MOT_STOPMODE: slow down with the current acceleration
inline constexpr double kMaxVelocityRadS = 0.79;  ///< MOT_SetVelocity's range
inline constexpr long kDeviceMotorised = 0x4;     ///< TPS_DEVICE_MOT in the device type bits

/// "TMC_GetAngle5"; "RPC 4711" for numbers gyrod does not know.
[[nodiscard]] std::string_view name(unsigned number);

}  // namespace gyrod::link::geocom::rpc
