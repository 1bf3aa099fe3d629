#include "config/config_loader.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

#include "config/readout_settings.hpp"
#include "config/source_uri.hpp"
#include "config/toml_section.hpp"
#include "core/error.hpp"

namespace gyrod::config {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A speed is "realtime", "max" or a number.
void read_pacing(TomlSection& section, std::string_view key, Pacing& out) {
  const toml::node* n = section.node(key);
  if (n == nullptr) return;
  try {
    if (const auto* s = n->as_string()) {
      out = parse_pacing(s->get());
    } else if (n->is_number()) {
      out = pacing_factor(n->value<double>().value_or(0.0));
    } else {
      section.problem(key,
                      describe_value(*n) + " is not a speed; expected \"realtime\", \"max\" or a number such as 10");
    }
  } catch (const InputError& e) {
    section.problem(key, e.what());
  }
}

void read_source(TomlSection s, Config& c) {
  std::string uri = to_uri(c.source);
  s.string("uri", uri, "e.g. \"sim\", \"v4l2:/dev/video0\", \"replay:/var/lib/gyrod/rec.gyrec\"",
           [](const std::string& text) -> std::optional<std::string> {
             try {
               (void)parse_source_uri(text);
               return std::nullopt;
             } catch (const InputError& e) {
               return e.what();
             }
           });
  const Pacing speed = c.source.speed;
  const std::string faults = c.source.faults;
  c.source = parse_source_uri(uri);
  c.source.speed = speed;
  c.source.faults = faults;
  read_pacing(s, "speed", c.source.speed);
  // The grammar belongs to capture (capture::parse_fault_plan), which config may not
  // use: gyrod checks it when it starts (exit 2 naming source.faults).
  s.string("faults", c.source.faults, "a drill, e.g. \"unplug@100:0.5\" (docs/config.md)");
  if (!c.source.faults.empty() && c.source.kind == SourceConfig::Kind::v4l2) {
    s.problem("faults",
              "faults are injected by the fake V4L2 device, so only into replay: and sim sources; remove the key "
              "for a camera (unplug the cable for a real drill)");
  }
  s.finish();
}

void read_sim(TomlSection s, Config& c) {
  if (auto i = s.choice("preset", {"gyro", "tape-zero"})) c.sim.preset = *i == 0 ? "gyro" : "tape-zero";
  if (auto i = s.choice("scene", {"clean", "hard"})) c.sim.scene = *i == 0 ? "clean" : "hard";
  auto seed = static_cast<std::int64_t>(c.sim.seed);
  s.integer("seed", seed, 0, std::numeric_limits<std::int64_t>::max(), "random seed of the simulation");
  c.sim.seed = static_cast<std::uint64_t>(seed);
  read_pacing(s, "speed", c.sim.speed);
  s.number("duration_s", c.sim.duration_s, {0.0, 86400.0, true}, "seconds of simulated time");
  s.number("fps", c.sim.fps, {0.1, 1000.0, true}, "simulated frames per second");
  s.finish();
}

// An image-row range [y0, y1): two integers, 0 <= y0 < y1.
void read_row_range(TomlSection& s, std::string_view key, std::string_view what,
                    std::optional<std::array<int, 2>>& out) {
  const toml::node* n = s.node(key);
  if (n == nullptr) return;
  const auto* array = n->as_array();
  const auto* first = array != nullptr && array->size() == 2 ? array->get_as<std::int64_t>(0) : nullptr;
  const auto* second = array != nullptr && array->size() == 2 ? array->get_as<std::int64_t>(1) : nullptr;
  if (first == nullptr || second == nullptr) {
    s.problem(key, describe_value(*n) + " is not a row range; expected two integers [y0, y1], e.g. [240, 330]");
    return;
  }
  const std::int64_t y0 = first->get();
  const std::int64_t y1 = second->get();
  if (y0 < 0 || y1 <= y0 || y1 > 100000) {
    s.problem(key, describe_value(*n) + ": expected 0 <= y0 < y1 (image rows [y0, y1) " + std::string(what) + ")");
    return;
  }
  out = std::array<int, 2>{static_cast<int>(y0), static_cast<int>(y1)};
}

void read_scale(TomlSection s, Config& c) {
  if (auto i = s.choice("mode", {"ticks", "linear"})) c.scale.mode = *i == 0 ? "ticks" : "linear";
  read_row_range(s, "tick_rows", "where every tick shows", c.scale.tick_rows);
  s.number("zero_px", c.scale.zero_px, {-1e6, 1e6}, "image column of scale zero, px");
  s.number("px_per_incr", c.scale.px_per_incr, {0.0, 1e4, true}, "pixels per scale increment, e.g. 15.625");
  std::int64_t sign = c.scale.sign;
  s.integer("sign", sign, -1, 1, "+1 if the scale numbers grow to the right in the image, -1 if to the left");
  if (sign == 0) {
    s.problem("sign", "0 is not a direction; write 1 or -1");
  } else {
    c.scale.sign = static_cast<int>(sign);
  }
  s.boolean("compensate_camera_shift", c.scale.compensate_camera_shift);
  s.finish();
}

void read_pointer(TomlSection s, Config& c) {
  std::optional<std::array<int, 2>> rows;
  read_row_range(s, "rows", "crossing the pointer", rows);
  if (rows) c.pointer.rows = *rows;
  if (auto i = s.choice("polarity", {"dark", "bright"})) {
    c.pointer.polarity = *i == 0 ? PointerConfig::Polarity::dark : PointerConfig::Polarity::bright;
  }
  std::int64_t half_width = c.pointer.tracking_half_width_px;
  s.integer("tracking_half_width_px", half_width, 4, 10000, "px either side of the predicted pointer column");
  c.pointer.tracking_half_width_px = static_cast<int>(half_width);
  s.number("min_contrast_dn", c.pointer.min_contrast_dn, {0.0, 65535.0, true}, "grey levels, DN");
  if (auto i = s.choice("tick_masking", {"auto", "on", "off"})) {
    static constexpr const char* kMasking[] = {"auto", "on", "off"};
    c.pointer.tick_masking = kMasking[*i];
  }
  s.finish();
}

// A prior needs its value and its sigma together.
void read_prior(TomlSection& s, std::string_view value_key, std::string_view sigma_key, const Range& range,
                std::string_view unit, std::optional<Prior>& out) {
  std::optional<double> value;
  std::optional<double> sigma;
  s.number(value_key, value, range, unit);
  s.number(sigma_key, sigma, {0.0, kInf, true, true}, unit);
  if (value && sigma) {
    out = Prior{*value, *sigma};
  } else if (value && !s.has(sigma_key)) {
    s.problem(value_key, "a prior needs its sigma too; add " + s.dotted(sigma_key));
  } else if (sigma && !s.has(value_key)) {
    s.problem(sigma_key, "a prior needs its value too; add " + s.dotted(value_key));
  }
}

void read_fit_kind(TomlSection s, FitKindConfig& k) {
  s.boolean("drift", k.drift);
  s.boolean("overtone", k.overtone);
  read_prior(s, "omega_rad_s", "omega_sigma_rad_s", {0.0, 100.0, true}, "rad/s", k.omega_rad_s);
  read_prior(s, "damping_per_s", "damping_sigma_per_s", {-1.0, 1.0}, "1/s, negative for a decaying oscillation",
             k.damping_per_s);
  s.finish();
}

void read_fit(TomlSection s, Config& c) {
  s.number("target_sigma_incr", c.fit.target_sigma_incr, {0.0, 10.0, true}, "incr");
  s.boolean("robust", c.fit.robust);
  read_fit_kind(s.section("gyro"), c.fit.gyro);
  read_fit_kind(s.section("tape_zero"), c.fit.tape_zero);
  read_fit_kind(s.section("tracking"), c.fit.tracking);
  s.finish();
}

bool valid_group_name(const std::string& name) {
  if (name.empty() || name.size() > 32 || name[0] == '-') return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' ||
           ch == '.';
  });
}

std::optional<std::string> absolute_path(const std::string& path) {
  if (path.empty() || path[0] != '/') return "not an absolute path; write it from the root, e.g. /var/lib/gyrod";
  return std::nullopt;
}

void read_socket(TomlSection s, Config& c) {
  s.string("path", c.socket.path, "e.g. \"/run/gyrod/gyrod.sock\"", [](const std::string& path) {
    if (auto complaint = absolute_path(path)) return complaint;
    if (path.size() >= 108) return std::optional<std::string>("too long for a Unix socket (at most 107 bytes)");
    return std::optional<std::string>();
  });
  std::int64_t mode = c.socket.mode;
  s.integer("mode", mode, 0, 0777, "permission bits, write them in octal: 0o660");
  if ((mode & 0002) != 0) {
    s.problem("mode", "lets every local user control gyrod; use 0o660 and a group");
  } else {
    c.socket.mode = static_cast<unsigned>(mode);
  }
  s.string("group", c.socket.group, "a group name such as \"gyrod\", or \"\" for the daemon's own group",
           [](const std::string& name) -> std::optional<std::string> {
             if (name.empty() || valid_group_name(name)) return std::nullopt;
             return "not a group name";
           });
  std::int64_t max_clients = c.socket.max_clients;
  s.integer("max_clients", max_clients, 1, 1024, "clients connected at once");
  c.socket.max_clients = static_cast<int>(max_clients);
  auto buffer = static_cast<std::int64_t>(c.socket.client_buffer_bytes);
  s.integer("client_buffer_bytes", buffer, 4096, 64 << 20, "bytes of output queued per client");
  c.socket.client_buffer_bytes = static_cast<std::size_t>(buffer);
  auto line = static_cast<std::int64_t>(c.socket.max_line_bytes);
  s.integer("max_line_bytes", line, 256, 65536, "longest request line, bytes (a request is a flat object)");
  c.socket.max_line_bytes = static_cast<std::size_t>(line);
  if (auto i = s.choice("overflow", {"drop", "disconnect"})) {
    c.socket.overflow = *i == 0 ? SocketConfig::Overflow::drop : SocketConfig::Overflow::disconnect;
  }
  s.number("stall_timeout_s", c.socket.stall_timeout_s, {0.0, 86400.0, true}, "seconds");
  s.number("idle_timeout_s", c.socket.idle_timeout_s, {0.0, 86400.0}, "seconds; 0: never");
  s.number("max_requests_per_s", c.socket.max_requests_per_s, {0.1, 10000.0}, "requests per second and client");
  s.finish();
}

void read_led_line(TomlSection& s, std::string_view key, std::optional<unsigned>& out) {
  std::int64_t offset = -1;
  s.integer(key, offset, 0, 1023, "line offset on the gpiochip (gpioinfo lists them)");
  if (offset >= 0) out = static_cast<unsigned>(offset);
}

void read_leds(TomlSection s, Config& c) {
  s.string("chip", c.leds.chip, "e.g. \"gpiochip0\" or \"/dev/gpiochip0\"; \"\" for no LEDs");
  s.boolean("active_low", c.leds.active_low);
  read_led_line(s, "heartbeat", c.leds.heartbeat);
  read_led_line(s, "pointer", c.leds.pointer);
  read_led_line(s, "converged", c.leds.converged);
  read_led_line(s, "fault", c.leds.fault);
  const std::pair<std::string_view, std::optional<unsigned>> lines[] = {{"heartbeat", c.leds.heartbeat},
                                                                        {"pointer", c.leds.pointer},
                                                                        {"converged", c.leds.converged},
                                                                        {"fault", c.leds.fault}};
  for (std::size_t i = 0; i < std::size(lines); ++i) {
    if (!lines[i].second) continue;
    if (c.leds.chip.empty()) {
      s.problem(lines[i].first, "an LED line needs a chip; set leds.chip, e.g. \"gpiochip0\"");
      break;
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (lines[j].second == lines[i].second) {
        s.problem(lines[i].first, "line " + std::to_string(*lines[i].second) + " is already leds." +
                                      std::string(lines[j].first) + "; give each LED its own line");
      }
    }
  }
  s.finish();
}

void read_journal(TomlSection s, Config& c) {
  s.string("directory", c.journal.directory, "the state directory, e.g. \"/var/lib/gyrod\"", absolute_path);
  s.number("fsync_interval_s", c.journal.fsync_interval_s, {0.0, 1.0, true}, "seconds; at most 1");
  s.finish();
}

void read_camera(TomlSection s, Config& c) {
  if (auto i = s.choice("format", {"GREY", "YUYV", "MJPG"})) {
    static constexpr const char* kFormats[] = {"GREY", "YUYV", "MJPG"};
    c.camera.format = kFormats[*i];
  }
  std::int64_t width = c.camera.width_px;
  std::int64_t height = c.camera.height_px;
  s.integer("width_px", width, 16, 8192, "px");
  s.integer("height_px", height, 16, 8192, "px");
  c.camera.width_px = static_cast<int>(width);
  c.camera.height_px = static_cast<int>(height);
  s.number("fps", c.camera.fps, {0.0, 1000.0, true}, "frames per second");
  s.number("exposure_ms", c.camera.exposure_ms, {0.0, 10000.0, true}, "ms; keep it well below 1000/fps");
  std::int64_t gain = c.camera.gain.value_or(-1);
  s.integer("gain", gain, 0, 1 << 20, "driver units (v4l2-ctl -l shows the range)");
  if (gain >= 0) c.camera.gain = static_cast<int>(gain);
  std::int64_t power_line = c.camera.power_line_hz;
  s.integer("power_line_hz", power_line, 0, 60, "0 (off), 50 or 60");
  if (power_line != 0 && power_line != 50 && power_line != 60) {
    s.problem("power_line_hz", std::to_string(power_line) + " is not a mains frequency; write 0, 50 or 60");
  } else {
    c.camera.power_line_hz = static_cast<int>(power_line);
  }
  std::int64_t white_balance = c.camera.white_balance_k.value_or(-1);
  s.integer("white_balance_k", white_balance, 1000, 15000, "kelvin (v4l2-ctl -l shows the camera's range)");
  if (white_balance >= 0) c.camera.white_balance_k = static_cast<int>(white_balance);
  std::int64_t focus = c.camera.focus.value_or(-1);
  s.integer("focus", focus, 0, 1 << 20, "driver units of focus_absolute");
  if (focus >= 0) c.camera.focus = static_cast<int>(focus);
  s.finish();
}

void read_measurement(TomlSection s, Config& c) {
  s.boolean("autostart", c.measurement.autostart);
  if (auto i = s.choice("kind", {"gyro", "tape-zero", "tracking"})) {
    static constexpr MeasurementKind kKinds[] = {MeasurementKind::gyro, MeasurementKind::tape_zero,
                                                 MeasurementKind::tracking};
    c.measurement.kind = kKinds[*i];
  }
  s.finish();
}

void read_site(TomlSection s, Config& c) {
  s.number("latitude_deg", c.site.latitude_deg, {-90.0, 90.0}, "degrees, north positive");
  s.number("reading_sigma_gon", c.site.reading_sigma_gon, {0.0, 1.0, true}, "gon");
  s.finish();
}

void read_total_station(TomlSection s, Config& c) {
  TotalStationConfig& t = c.total_station;
  s.boolean("enabled", t.enabled);
  s.string("device", t.device, "e.g. \"/dev/ttyUSB0\", \"/dev/serial/by-id/...\", \"/dev/rfcomm0\" or \"sim\"",
           [](const std::string& v) -> std::optional<std::string> {
             if (v == "sim" || (!v.empty() && v.front() == '/')) return std::nullopt;
             return "not a device path; give the absolute path of the serial port";
           });
  std::int64_t baud = t.baud;
  s.integer("baud", baud, 1200, 230400, "the instrument's interface setting, e.g. 19200");
  static constexpr std::int64_t kBauds[] = {1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400};
  if (std::find(std::begin(kBauds), std::end(kBauds), baud) == std::end(kBauds)) {
    s.problem("baud",
              std::to_string(baud) +
                  " is not a serial baud rate; write 1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200 or 230400");
  } else {
    t.baud = static_cast<int>(baud);
  }
  if (s.choice("protocol", {"geocom"})) t.protocol = "geocom";
  s.number("reading_sigma_gon", t.reading_sigma_gon, {0.0, 1.0, true},
           "gon; leave it out to take the instrument's spec, e.g. 0.00015 for 0.5\"");
  std::int64_t readings = t.setting_readings;
  s.integer("setting_readings", readings, 2, 50, "readings averaged for alpha_s and z");
  t.setting_readings = static_cast<int>(readings);
  s.number("tracking_rate_hz", t.tracking_rate_hz, {1.0, 10.0}, "readings per second during tracking, 1 to 10");
  s.number("reply_timeout_s", t.reply_timeout_s, {0.05, 10.0}, "seconds");
  s.finish();
}

// The values the readout would refuse at start, refused here with their position: the
// readout's own checks (core::readout::check) on the readout's own mapping.
void check_readout(const toml::table* root, const Config& c, Diagnostics& diagnostics) {
  if (root == nullptr) return;
  core::readout::ReadoutConfig readout;
  try {
    readout = readout_settings(c);
  } catch (const InputError&) {
    return;  // a bad word (tick_masking) is reported where it was read
  }
  if (c.source.kind == SourceConfig::Kind::v4l2) readout.image_height_px = c.camera.height_px;
  std::vector<std::string> reported;
  core::readout::check(readout, [&](std::string_view readout_key, std::string_view expected) {
    const std::string key(config_key_of_readout_key(readout_key));
    if (std::find(reported.begin(), reported.end(), key) != reported.end()) return;  // one message per key
    reported.push_back(key);
    for (const auto& m : diagnostics.messages) {
      // The loader's own check said it already ("key = value: ..." or "key: ...").
      if (m.find(" " + key + " ") != std::string::npos || m.find(" " + key + ":") != std::string::npos) return;
    }
    const toml::node* node = root->at_path(key).node();
    const std::string section = key.substr(0, key.find('.'));
    const toml::node* table = root->get(section);
    const toml::source_region where =
        node != nullptr ? node->source() : (table != nullptr ? table->source() : toml::source_region{});
    std::string text = key + ": ";
    if (readout_key == "pointer.tick_mask_half_width_px") {
      text += "too small for the readout's tick mask (" + std::string(readout_key) + " " + std::string(expected) + ")";
    } else {
      text += std::string(expected) + " (the pointer readout's limit)";
    }
    if (key == "pointer.rows") {
      text += "; it is [" + std::to_string(c.pointer.rows[0]) + ", " + std::to_string(c.pointer.rows[1]) + "]";
      if (readout.image_height_px > 0) text += ", camera.height_px " + std::to_string(readout.image_height_px);
    }
    diagnostics.add(where, text);
  });
}

Config read_document(const toml::table* root, Diagnostics& diagnostics) {
  Config c;
  TomlSection top(root, "", diagnostics);
  read_source(top.section("source"), c);
  read_sim(top.section("sim"), c);
  read_scale(top.section("scale"), c);
  read_pointer(top.section("pointer"), c);
  read_fit(top.section("fit"), c);
  read_socket(top.section("socket"), c);
  read_leds(top.section("leds"), c);
  read_journal(top.section("journal"), c);
  read_camera(top.section("camera"), c);
  read_measurement(top.section("measurement"), c);
  read_site(top.section("site"), c);
  read_total_station(top.section("total_station"), c);
  top.finish();
  check_readout(root, c, diagnostics);
  return c;
}

}  // namespace

Config parse_config(std::string_view text, std::string_view source_name) {
  Diagnostics diagnostics{std::string(source_name), {}, nullptr};
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    diagnostics.add(e.source(), "TOML syntax error: " + std::string(e.description()) +
                                    "; fix the file at this position (https://toml.io explains the syntax)");
    throw InputError(diagnostics.messages.front());
  }
  Config c = read_document(&root, diagnostics);
  if (!diagnostics.messages.empty()) {
    std::string all;
    for (const auto& m : diagnostics.messages) all += (all.empty() ? "" : "\n") + m;
    throw InputError(all);
  }
  return c;
}

void apply_display_sections(const toml::table& owner, std::string_view owner_name, std::string_view source_name,
                            Config& config) {
  Diagnostics diagnostics{std::string(source_name), {}, nullptr};
  TomlSection top(&owner, std::string(owner_name), diagnostics);
  read_scale(top.section("scale"), config);
  read_pointer(top.section("pointer"), config);
  if (!diagnostics.messages.empty()) {
    std::string all;
    for (const auto& m : diagnostics.messages) all += (all.empty() ? "" : "\n") + m;
    throw InputError(all);
  }
}

Config load_config_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError("cannot read config file " + path.string() + "; check the path and its permissions");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path.string());
}

std::vector<std::string> known_keys() {
  std::vector<std::string> keys;
  Diagnostics diagnostics{"", {}, &keys};
  (void)read_document(nullptr, diagnostics);
  std::vector<std::string> leaves;
  for (const auto& k : keys) {
    // Keep the leaves: a section name is also the prefix of its keys.
    const bool is_section = std::any_of(keys.begin(), keys.end(), [&k](const std::string& other) {
      return other.size() > k.size() && other.compare(0, k.size(), k) == 0 && other[k.size()] == '.';
    });
    if (!is_section) leaves.push_back(k);
  }
  return leaves;
}

}  // namespace gyrod::config
