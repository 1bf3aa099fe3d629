#include "link/geocom_rpc.hpp"

namespace gyrod::link::geocom::rpc {

std::string_view name(unsigned number) {
  switch (number) {
    case kComNullProc:
      return "COM_NullProc";
    case kTmcGetAngle5:
      return "TMC_GetAngle5";
    case kCsvGetInstrumentNo:
      return "CSV_GetInstrumentNo";
    case kCsvGetInstrumentName:
      return "CSV_GetInstrumentName";
    case kCsvGetDeviceConfig:
      return "CSV_GetDeviceConfig";
    case kMotStartController:
      return "MOT_StartController";
    case kMotStopController:
      return "MOT_StopController";
    case kMotSetVelocity:
      return "MOT_SetVelocity";
    default:
      return "RPC";
  }
}

}  // namespace gyrod::link::geocom::rpc
