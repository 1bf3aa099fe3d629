#include "link/geocom_return_codes.hpp"

#include <algorithm>
#include <array>

namespace gyrod::link::geocom {

namespace {

using enum CodeClass;

// Sorted by code (find_return_code bisects).
constexpr std::array kCodes = {
    ReturnCode{0, "GRC_OK", "function successfully completed", ok},
    ReturnCode{1, "GRC_UNDEFINED", "unknown error, result unspecified", error},
    ReturnCode{2, "GRC_IVPARAM", "invalid parameter detected, result unspecified", error},
    ReturnCode{3, "GRC_IVRESULT", "invalid result", error},
    ReturnCode{4, "GRC_FATAL", "fatal error", error},
    ReturnCode{5, "GRC_NOT_IMPL", "not implemented on this instrument", error},
    ReturnCode{6, "GRC_TIME_OUT", "function execution timed out, result unspecified", transient},
    ReturnCode{7, "GRC_SET_INCOMPL", "parameter setup for the subsystem is incomplete", error},
    ReturnCode{8, "GRC_ABORT", "function execution has been aborted", error},
    ReturnCode{9, "GRC_NOMEMORY", "fatal error: not enough memory", error},
    ReturnCode{10, "GRC_NOTINIT", "fatal error: subsystem not initialised", error},
    ReturnCode{12, "GRC_SHUT_DOWN", "subsystem is down", error},
    ReturnCode{13, "GRC_SYSBUSY", "system busy, already in use by another process", transient},
    ReturnCode{14, "GRC_HWFAILURE", "fatal error: hardware failure", error},
    ReturnCode{15, "GRC_ABORT_APPL", "execution of the application has been aborted (SHIFT-ESC)", error},
    ReturnCode{16, "GRC_LOW_POWER", "operation aborted: insufficient power supply", error},
    ReturnCode{17, "GRC_IVVERSION", "invalid version of file", error},
    ReturnCode{18, "GRC_BATT_EMPTY", "battery empty", error},
    ReturnCode{20, "GRC_NO_EVENT", "no event pending", error},
    ReturnCode{21, "GRC_OUT_OF_TEMP", "out of temperature range", error},
    ReturnCode{22, "GRC_INSTRUMENT_TILT", "instrument tilted out of range: level it", error},
    ReturnCode{23, "GRC_COM_SETTING", "communication error", error},
    ReturnCode{24, "GRC_NO_ACTION", "input 'do no action'", error},
    ReturnCode{25, "GRC_SLEEP_MODE", "the instrument went to sleep", transient},
    ReturnCode{26, "GRC_NOTOK", "function not successfully completed", error},
    ReturnCode{27, "GRC_NA", "not available", error},
    ReturnCode{28, "GRC_OVERFLOW", "overflow error", error},
    ReturnCode{29, "GRC_STOPPED", "system or subsystem has been stopped", error},
    ReturnCode{257, "GRC_ANG_ERROR", "angles and inclinations not valid", error},
    ReturnCode{258, "GRC_ANG_INCL_ERROR", "inclinations not valid", error},
    ReturnCode{259, "GRC_ANG_BAD_ACC", "value accuracies not reached", error},
    ReturnCode{260, "GRC_ANG_BAD_ANGLE_ACC", "angle accuracies not reached", error},
    ReturnCode{261, "GRC_ANG_BAD_INCLIN_ACC", "inclination accuracies not reached", error},
    ReturnCode{266, "GRC_ANG_WRITE_PROTECTED", "no write access allowed", error},
    ReturnCode{267, "GRC_ANG_OUT_OF_RANGE", "value out of range", error},
    ReturnCode{268, "GRC_ANG_IR_OCCURED", "function aborted by an interrupt", transient},
    ReturnCode{269, "GRC_ANG_HZ_MOVED", "Hz moved during the inclination measurement", transient},
    ReturnCode{270, "GRC_ANG_OS_ERROR", "trouble with the operating system", error},
    ReturnCode{271, "GRC_ANG_DATA_ERROR", "overflow at parameter values", error},
    ReturnCode{273, "GRC_ANG_TIME_OUT", "reading timeout", transient},
    ReturnCode{1283, "GRC_TMC_NO_FULL_CORRECTION", "measurement without full correction", warning},
    ReturnCode{1284, "GRC_TMC_ACCURACY_GUARANTEE", "accuracy can not be guaranteed", warning},
    ReturnCode{1285, "GRC_TMC_ANGLE_OK", "only the angle measurement is valid", warning},
    ReturnCode{1288, "GRC_TMC_ANGLE_NOT_FULL_CORR", "only angles valid, without full correction", warning},
    ReturnCode{1289, "GRC_TMC_ANGLE_NO_ACC_GUARANTY", "only angles valid, accuracy not guaranteed", warning},
    ReturnCode{1290, "GRC_TMC_ANGLE_ERROR", "no angle measurement (check the inclination mode)", error},
    ReturnCode{1291, "GRC_TMC_DIST_PPM", "wrong PPM or MM setting on the EDM", error},
    ReturnCode{1292, "GRC_TMC_DIST_ERROR", "distance measurement not done", error},
    ReturnCode{1293, "GRC_TMC_BUSY", "TMC is busy, no measurement done", transient},
    ReturnCode{1294, "GRC_TMC_SIGNAL_ERROR", "no signal on the EDM", error},
    ReturnCode{1792, "GRC_MOT_UNREADY", "motorisation is not ready", error},
    ReturnCode{1793, "GRC_MOT_BUSY", "motorisation is handling another task", transient},
    ReturnCode{1794, "GRC_MOT_NOT_OCONST", "motorisation is not in velocity mode", error},
    ReturnCode{1795, "GRC_MOT_NOT_CONFIG", "motorisation is in the wrong mode or busy", error},
    ReturnCode{1796, "GRC_MOT_NOT_POSIT", "motorisation is not in posit mode", error},
    ReturnCode{1797, "GRC_MOT_NOT_SERVICE", "motorisation is not in service mode", error},
    ReturnCode{1798, "GRC_MOT_NOT_BUSY", "motorisation is handling no task", error},
    ReturnCode{1799, "GRC_MOT_NOT_LOCK", "motorisation is not in tracking mode", error},
    ReturnCode{1800, "GRC_MOT_NOT_SPIRAL", "motorisation is not in spiral mode", error},
    ReturnCode{1801, "GRC_MOT_V_ENCODER", "vertical encoder or motor error", error},
    ReturnCode{1802, "GRC_MOT_HZ_ENCODER", "horizontal encoder or motor error", error},
    ReturnCode{1803, "GRC_MOT_HZ_V_ENCODER", "horizontal and vertical encoder or motor error", error},
    ReturnCode{3072, "GRC_COM_ERO", "initiate extended runtime operation", error},
    ReturnCode{3073, "GRC_COM_CANT_ENCODE", "cannot encode arguments in the client", error},
    ReturnCode{3074, "GRC_COM_CANT_DECODE", "cannot decode results in the client", error},
    ReturnCode{3075, "GRC_COM_CANT_SEND", "hardware error while sending", error},
    ReturnCode{3076, "GRC_COM_CANT_RECV", "hardware error while receiving", error},
    ReturnCode{3077, "GRC_COM_TIMEDOUT", "request timed out", transient},
    ReturnCode{3078, "GRC_COM_WRONG_FORMAT", "packet format error", error},
    ReturnCode{3079, "GRC_COM_VER_MISMATCH", "version mismatch between client and server", error},
    ReturnCode{3080, "GRC_COM_CANT_DECODE_REQ", "the instrument cannot decode the request's arguments", error},
    ReturnCode{3081, "GRC_COM_PROC_UNAVAIL", "unknown RPC: this instrument does not have the procedure", error},
    ReturnCode{3082, "GRC_COM_CANT_ENCODE_REP", "the instrument cannot encode the results", error},
    ReturnCode{3083, "GRC_COM_SYSTEM_ERR", "unspecified generic system error", error},
    ReturnCode{3085, "GRC_COM_FAILED", "unspecified error", error},
    ReturnCode{3086, "GRC_COM_NO_BINARY", "binary protocol not available", error},
    ReturnCode{3087, "GRC_COM_INTR", "call interrupted", transient},
    ReturnCode{3090, "GRC_COM_REQUIRES_8DBITS", "protocol needs 8-bit encoded characters", error},
    ReturnCode{3093, "GRC_COM_TR_ID_MISMATCH", "transaction id mismatch", error},
    ReturnCode{3094, "GRC_COM_NOT_GEOCOM", "protocol not recognisable", error},
    ReturnCode{3095, "GRC_COM_UNKNOWN_PORT", "invalid port address", error},
    ReturnCode{3099, "GRC_COM_ERO_END", "extended runtime operation is terminating", error},
    ReturnCode{3100, "GRC_COM_OVERRUN", "internal error: data buffer overflow", error},
    ReturnCode{3101, "GRC_COM_SRVR_RX_CHECKSUM_ERRR", "invalid checksum received by the instrument", error},
    ReturnCode{3102, "GRC_COM_CLNT_RX_CHECKSUM_ERRR", "invalid checksum received by the client", error},
    ReturnCode{3103, "GRC_COM_PORT_NOT_AVAILABLE", "port not available", error},
    ReturnCode{3104, "GRC_COM_PORT_NOT_OPEN", "port not opened", error},
    ReturnCode{3105, "GRC_COM_NO_PARTNER", "unable to find the instrument", error},
    ReturnCode{3106, "GRC_COM_ERO_NOT_STARTED", "extended runtime operation could not be started", error},
    ReturnCode{3107, "GRC_COM_CONS_REQ", "attempt to send consecutive requests", error},
    ReturnCode{3108, "GRC_COM_SRVR_IS_SLEEPING", "the instrument has gone to sleep: wait and try again", transient},
    ReturnCode{3109, "GRC_COM_SRVR_IS_OFF", "the instrument has shut down", error},
    ReturnCode{3110, "GRC_COM_NO_CHECKSUM", "no checksum in the ASCII protocol", error},
    ReturnCode{8704, "GRC_AUT_TIMEOUT", "position not reached", error},
    ReturnCode{8705, "GRC_AUT_DETENT_ERROR", "positioning not possible due to a mounted EDM", error},
    ReturnCode{8706, "GRC_AUT_ANGLE_ERROR", "angle measurement error", error},
    ReturnCode{8707, "GRC_AUT_MOTOR_ERROR", "motorisation error", error},
    ReturnCode{8708, "GRC_AUT_INCACC", "position not exactly reached", warning},
};

static_assert(std::is_sorted(kCodes.begin(), kCodes.end(),
                             [](const ReturnCode& a, const ReturnCode& b) { return a.code < b.code; }));

}  // namespace

const ReturnCode* find_return_code(unsigned code) {
  const auto it = std::lower_bound(kCodes.begin(), kCodes.end(), code,
                                   [](const ReturnCode& entry, unsigned c) { return entry.code < c; });
  return it != kCodes.end() && it->code == code ? &*it : nullptr;
}

CodeClass classify_return_code(unsigned code) {
  const ReturnCode* entry = find_return_code(code);
  return entry != nullptr ? entry->kind : CodeClass::error;
}

std::string describe_return_code(unsigned code) {
  const ReturnCode* entry = find_return_code(code);
  if (entry == nullptr) return "return code " + std::to_string(code) + " (unknown to gyrod)";
  return std::string(entry->name) + " (" + std::to_string(code) + "): " + std::string(entry->meaning);
}

}  // namespace gyrod::link::geocom
