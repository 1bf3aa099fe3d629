#include "sim/set_up.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"

namespace gyrod::sim {

namespace {

constexpr double kEarthRotationRadS = 7.2921159e-5;  // NOTES.md

// (10), (11): the two frequencies of the coupled equations.
std::pair<double, double> frequencies(double c1c3, double c2, double c4) {
  const double s = c1c3 + c2 + c4;
  const double root2 = s * s / 4.0 - c2 * c4;
  if (!(root2 > 0.0) || !(s / 2.0 - std::sqrt(root2) > 0.0)) {
    throw InputError("instrument: (10), (11) have no two real frequencies for these c1 c3, c2, c4");
  }
  return {std::sqrt(s / 2.0 - std::sqrt(root2)), std::sqrt(s / 2.0 + std::sqrt(root2))};
}

double wrap_direction(double x) {
  x -= 400.0 * std::floor(x / 400.0);
  return x >= 400.0 ? x - 400.0 : x;
}

std::string number(double x) {
  char text[40];
  std::snprintf(text, sizeof text, "%.10g", x);
  return text;
}

}  // namespace

InstrumentTruth truth_of(const Instrument& in) {
  if (!(in.c4_per_s2 > in.c4t_per_s2) || !(in.c4t_per_s2 > 0.0)) {
    throw InputError("instrument: c4 must exceed c4T > 0 (the gyro's directive torque adds to the tape's)");
  }
  InstrumentTruth t;
  std::tie(t.w1_rad_s, t.w2_rad_s) = frequencies(in.c1c3_per_s2, in.c2_per_s2, in.c4_per_s2);
  const double c4k = in.c4_per_s2 - in.c4t_per_s2;  // (19)-(22): the tape untwisted
  std::tie(t.w1k_rad_s, t.w2k_rad_s) = frequencies(in.c1c3_per_s2, in.c2_per_s2, c4k);
  t.w1t_rad_s = std::sqrt(in.c4t_per_s2);
  t.one_plus_kt_kk = in.c4_per_s2 / c4k;  // (33)
  t.kt_kk = t.one_plus_kt_kk - 1.0;
  t.c_gon_per_incr = in.c_gon_per_incr;
  t.c_star_gon_per_incr = t.one_plus_kt_kk * in.c_gon_per_incr;
  const double cos_lat = std::cos(in.latitude_deg * std::numbers::pi / 180.0);
  t.dwe0_gon_per_incr = t.kt_kk * in.c_gon_per_incr * cos_lat;
  t.c3_per_s = c4k / (kEarthRotationRadS * cos_lat);  // (30)
  t.c1_per_s = in.c1c3_per_s2 / t.c3_per_s;
  t.c2_per_s2 = in.c2_per_s2;
  t.c4_per_s2 = in.c4_per_s2;
  t.c4t_per_s2 = in.c4t_per_s2;
  t.alpha_k_gon = wrap_direction(in.north_gon);
  t.w_gon = wrap_direction(in.target_gon - in.north_gon);
  return t;
}

double setting_mean_incr(const Instrument& in, double alpha_s_gon) {
  const InstrumentTruth t = truth_of(in);
  double d = in.north_gon - alpha_s_gon;
  d -= 400.0 * std::round(d / 400.0);
  const double s = in.scale_sign;
  return (d + s * t.kt_kk * in.c_gon_per_incr * in.t_m_incr) / (s * t.one_plus_kt_kk * in.c_gon_per_incr);
}

SceneParams scaled_scene(int width_px, int height_px) {
  SceneParams s;
  const double fx = width_px / 640.0;
  const double fy = height_px / 480.0;
  const auto row = [fy](int y) { return static_cast<int>(std::lround(y * fy)); };
  s.width_px = width_px;
  s.height_px = height_px;
  s.scale.zero_px = width_px / 2.0;
  s.scale.px_per_incr = 15.625 * fx;
  s.digit_top_px = row(s.digit_top_px);
  s.digit_height_px = std::max(6, row(s.digit_height_px));
  s.long_tick_top_px = row(s.long_tick_top_px);
  s.short_tick_top_px = row(s.short_tick_top_px);
  s.tick_bottom_px = row(s.tick_bottom_px);
  s.pointer_top_px = row(s.pointer_top_px);
  s.pointer_bottom_px = row(s.pointer_bottom_px);
  s.pointer_sigma_px = std::max(1.0, s.pointer_sigma_px * fx);
  s.digits = height_px >= 240;  // digits below ~15 px tall are a smudge
  return s;
}

std::vector<SimulatedMeasurement> plan_set_up(const SetUpSpec& spec) {
  const Instrument& in = spec.instrument;
  const InstrumentTruth t = truth_of(in);
  SimulationParams base;
  base.scene = scaled_scene(spec.width_px, spec.height_px);
  base.scene.scale.sign = in.scale_sign;
  base.timing.fps = spec.fps;
  base.timing.jitter_s = 0.002;
  base.timing.exposure_s = std::min(0.02, 0.5 / spec.fps);

  std::vector<SimulatedMeasurement> out;
  const auto add = [&](std::string name, std::string kind, core::OscillationModel signal, double duration_s,
                       std::optional<double> alpha_s, std::optional<double> z, std::string note) {
    SimulatedMeasurement m{std::move(name), std::move(kind), base, alpha_s, z, std::move(note)};
    m.params.signal = signal;
    m.params.timing.duration_s = duration_s;
    m.params.seed = spec.seed * 10 + out.size() + 1;
    out.push_back(std::move(m));
  };
  // Tape zero: the torsion swing about t_m (gyro not spinning).
  core::OscillationModel tape;
  tape.mean_incr = in.t_m_incr;
  tape.main = {.amplitude_incr = 5.7719, .damping_per_s = -5.80e-4, .omega_rad_s = t.w1t_rad_s, .phase_rad = 5.24761};
  add("tape-zero", "tape-zero", tape, spec.tape_duration_s, std::nullopt, std::nullopt, "tape zero");
  // The free gyro: slow swing w1 with the overtone w2, about the setting's mean.
  const auto gyro = [&](double alpha_s, double phase) {
    core::OscillationModel g;
    g.mean_incr = setting_mean_incr(in, alpha_s);
    g.main = {.amplitude_incr = 6.2173, .damping_per_s = -4.46e-6, .omega_rad_s = t.w1_rad_s, .phase_rad = phase};
    g.overtone = {.amplitude_incr = 0.02, .damping_per_s = -2.0e-4, .omega_rad_s = t.w2_rad_s, .phase_rad = 0.7};
    return g;
  };
  add("gyro1", "gyro", gyro(spec.alpha_s1_gon, 5.6145), spec.gyro_duration_s, spec.alpha_s1_gon, std::nullopt,
      "setting 1");
  add("gyro2", "gyro", gyro(spec.alpha_s2_gon, 2.1), spec.gyro_duration_s, spec.alpha_s2_gon, std::nullopt,
      "setting 2");
  // Tracking: the camera sees the fast w2K swing about the operator's mean lag u_k.
  core::OscillationModel track;
  track.mean_incr = spec.tracking_lag_incr;
  track.main = {.amplitude_incr = 0.3, .damping_per_s = -2.0e-3, .omega_rad_s = t.w2k_rad_s, .phase_rad = 1.0};
  add("tracking", "tracking", track, spec.tracking_duration_s, std::nullopt, std::nullopt, "tracking");
  out.back().params.timing.fps = spec.tracking_fps;
  out.back().params.timing.exposure_s = std::min(0.02, 0.5 / spec.tracking_fps);
  add("azimuth", "gyro", gyro(spec.alpha_s_gon, 4.0), spec.gyro_duration_s, spec.alpha_s_gon, in.target_gon,
      "azimuth to the target");
  return out;
}

std::vector<core::fit::CircleReading> set_up_readings(const SetUpSpec& spec) {
  const Instrument& in = spec.instrument;
  const InstrumentTruth t = truth_of(in);
  core::fit::ReadingsSpec r = spec.readings;
  const double s = in.scale_sign;
  r.mean_gon = wrap_direction(in.north_gon + s * t.kt_kk * in.c_gon_per_incr * in.t_m_incr -
                              s * t.one_plus_kt_kk * in.c_gon_per_incr * spec.tracking_lag_incr);
  r.omega_rad_s = t.w1k_rad_s;
  r.seed = spec.seed * 10 + 9;
  return core::fit::make_readings(r);
}

nlohmann::json set_up_truth(const SetUpSpec& spec) {
  const Instrument& in = spec.instrument;
  const InstrumentTruth t = truth_of(in);
  const double s = in.scale_sign;
  const double n = wrap_direction(in.north_gon + s * t.kt_kk * in.c_gon_per_incr * in.t_m_incr -
                                  s * t.one_plus_kt_kk * in.c_gon_per_incr * spec.tracking_lag_incr);
  nlohmann::json j;
  j["instrument"] = {{"c4t_per_s2", in.c4t_per_s2},     {"c4_per_s2", in.c4_per_s2},
                     {"c2_per_s2", in.c2_per_s2},       {"c1c3_per_s2", in.c1c3_per_s2},
                     {"latitude_deg", in.latitude_deg}, {"c_gon_per_incr", in.c_gon_per_incr},
                     {"t_m_incr", in.t_m_incr},         {"north_gon", in.north_gon},
                     {"target_gon", in.target_gon},     {"scale_sign", in.scale_sign}};
  j["inputs"] = {{"w1", t.w1_rad_s},
                 {"w2", t.w2_rad_s},
                 {"w1k", t.w1k_rad_s},
                 {"w2k", t.w2k_rad_s},
                 {"w1t", t.w1t_rad_s},
                 {"t_m", in.t_m_incr},
                 {"alpha_s1", spec.alpha_s1_gon},
                 {"u1", setting_mean_incr(in, spec.alpha_s1_gon)},
                 {"alpha_s2", spec.alpha_s2_gon},
                 {"u2", setting_mean_incr(in, spec.alpha_s2_gon)},
                 {"alpha_s", spec.alpha_s_gon},
                 {"u", setting_mean_incr(in, spec.alpha_s_gon)},
                 {"z", in.target_gon},
                 {"alpha_s_k", n},
                 {"u_k", spec.tracking_lag_incr},
                 {"latitude_deg", in.latitude_deg}};
  j["results"] = {{"one_plus_kt_kk", t.one_plus_kt_kk},
                  {"kt_kk", t.kt_kk},
                  {"c_gon_per_incr", t.c_gon_per_incr},
                  {"c_star_gon_per_incr", t.c_star_gon_per_incr},
                  {"dwe0_gon_per_incr", t.dwe0_gon_per_incr},
                  {"c1_per_s", t.c1_per_s},
                  {"c2_per_s2", t.c2_per_s2},
                  {"c3_per_s", t.c3_per_s},
                  {"c4_per_s2", t.c4_per_s2},
                  {"c4t_per_s2", t.c4t_per_s2},
                  {"alpha_k_gon", t.alpha_k_gon},
                  {"alpha_k_tracking_gon", t.alpha_k_gon},
                  {"alpha_k_difference_gon", 0.0},
                  {"w_gon", t.w_gon}};
  return j;
}

std::string set_up_file_text(const SetUpSpec& spec, const std::string& readings_file) {
  const SceneParams scene = scaled_scene(spec.width_px, spec.height_px);
  std::string out;
  out += "# A simulated set-up (gyrosim --set-up): evaluate it with\n";
  out += "#   gyroctl evaluate setup.toml -o set.json --state-dir results && gyroctl north set.json\n";
  out += "# truth.json holds what north should find.\n";
  out += "latitude_deg = " + number(spec.instrument.latitude_deg) + "\n\n";
  out += "[scale]                     # the simulated display's scale, exactly\n";
  out += "zero_px = " + number(scene.scale.zero_px) + "\n";
  out += "px_per_incr = " + number(scene.scale.px_per_incr) + "\n";
  out += "sign = " + std::to_string(spec.instrument.scale_sign) + "\n\n";
  out += "[pointer]\n";
  out += "rows = [" + std::to_string(scene.pointer_top_px) + ", " + std::to_string(scene.pointer_bottom_px) + "]\n";
  for (const SimulatedMeasurement& m : plan_set_up(spec)) {
    out += "\n[[measurement]]\n";
    out += "source = \"" + m.name + "\"\n";
    out += "kind = \"" + m.kind + "\"\n";
    if (m.alpha_s_gon) out += "alpha_s = " + number(*m.alpha_s_gon) + "\n";
    if (m.z_gon) out += "z = " + number(*m.z_gon) + "\n";
    if (m.kind == "tracking") out += "readings = \"" + readings_file + "\"\n";
    out += "note = \"" + m.note + "\"\n";
  }
  return out;
}

}  // namespace gyrod::sim
