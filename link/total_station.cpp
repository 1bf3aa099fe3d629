#include "link/total_station.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/north/angle_gon.hpp"
#include "link/geocom_rpc.hpp"

namespace gyrod::link {

namespace {

namespace rpc = geocom::rpc;

struct ClassAccuracy {
  int precision_class;
  double arcsec;
};

// TPS_DEVICE_CLASS -> angle accuracy, as GeoCOM's reference lists the classes.
constexpr std::array kClassAccuracy = {
    ClassAccuracy{0, 3.0},    ClassAccuracy{1, 1.5},   ClassAccuracy{2, 1.0},   ClassAccuracy{100, 2.0},
    ClassAccuracy{101, 3.0},  ClassAccuracy{102, 5.0}, ClassAccuracy{103, 1.0}, ClassAccuracy{200, 2.0},
    ClassAccuracy{201, 3.0},  ClassAccuracy{202, 5.0}, ClassAccuracy{203, 1.0}, ClassAccuracy{300, 0.5},
    ClassAccuracy{301, 1.0},  ClassAccuracy{350, 0.5}, ClassAccuracy{500, 1.0}, ClassAccuracy{501, 2.0},
    ClassAccuracy{502, 3.0},  ClassAccuracy{503, 5.0}, ClassAccuracy{504, 6.0}, ClassAccuracy{505, 7.0},
    ClassAccuracy{506, 10.0}, ClassAccuracy{600, 1.0}, ClassAccuracy{601, 2.0}, ClassAccuracy{602, 3.0},
    ClassAccuracy{603, 4.0},  ClassAccuracy{604, 5.0},
};

double gon_of_rad(double rad) {
  return core::north::normalize_direction_gon(rad / core::north::kRadPerGon);
}

}  // namespace

std::optional<double> class_accuracy_arcsec(int precision_class) {
  for (const auto& c : kClassAccuracy) {
    if (c.precision_class == precision_class) return c.arcsec;
  }
  return std::nullopt;
}

AngleResult TotalStation::read_angles(CallOptions options) {
  const std::array<std::string, 1> args{geocom::encode_integer(rpc::kInclinationAuto)};
  AngleResult out;
  out.call = client_.call(rpc::kTmcGetAngle5, args, options);
  if (!out.call.ok()) return out;
  const auto& v = out.call.values;
  const auto hz = v.size() >= 2 ? geocom::parse_double(v[0]) : std::nullopt;
  const auto zenith = v.size() >= 2 ? geocom::parse_double(v[1]) : std::nullopt;
  if (!hz || !zenith || std::abs(*hz) > 10.0 || std::abs(*zenith) > 10.0) {
    out.call.status = CallStatus::garbage;
    out.call.fault = "garbage: TMC_GetAngle5 (2107) answered without two angles in radians";
    return out;
  }
  AngleReading r;
  r.hz_gon = gon_of_rad(*hz);
  r.v_gon = gon_of_rad(*zenith);
  r.latency_s = std::chrono::duration<double>(out.call.replied_at - out.call.sent_at).count();
  r.taken_at = out.call.sent_at + (out.call.replied_at - out.call.sent_at) / 2;
  r.rc = out.call.rc;
  out.reading = r;
  return out;
}

InstrumentInfo TotalStation::identify() {
  InstrumentInfo info;
  const CallOptions once{std::chrono::milliseconds(0), 0};
  if (const CallResult name = client_.call(rpc::kCsvGetInstrumentName, {}, once); name.ok() && !name.values.empty()) {
    info.name = geocom::parse_string(name.values[0]).value_or("");
  }
  if (const CallResult serial = client_.call(rpc::kCsvGetInstrumentNo, {}, once);
      serial.ok() && !serial.values.empty()) {
    info.serial = geocom::parse_integer(serial.values[0]);
  }
  if (const CallResult config = client_.call(rpc::kCsvGetDeviceConfig, {}, once);
      config.ok() && config.values.size() >= 2) {
    if (const auto c = geocom::parse_integer(config.values[0])) {
      info.precision_class = static_cast<int>(*c);
      info.accuracy_arcsec = class_accuracy_arcsec(info.precision_class.value());
    }
    if (const auto type = geocom::parse_integer(config.values[1]))
      info.motorised = (*type & rpc::kDeviceMotorised) != 0;
  }
  return info;
}

CallResult TotalStation::start_velocity_mode(CallOptions options) {
  const std::array<std::string, 1> args{geocom::encode_integer(rpc::kControllerVelocity)};
  return client_.call(rpc::kMotStartController, args, options);
}

CallResult TotalStation::set_hz_velocity(double hz_rad_s, CallOptions options) {
  const double clamped = std::clamp(hz_rad_s, -rpc::kMaxVelocityRadS, rpc::kMaxVelocityRadS);
  const std::array<std::string, 2> args{geocom::encode_double(clamped), geocom::encode_double(0.0)};
  return client_.call(rpc::kMotSetVelocity, args, options);
}

CallResult TotalStation::stop_drive(CallOptions options) {
  const std::array<std::string, 1> args{geocom::encode_integer(rpc::kStopNormal)};
  return client_.call(rpc::kMotStopController, args, options);
}

}  // namespace gyrod::link
