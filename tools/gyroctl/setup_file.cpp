#include "tools/gyroctl/setup_file.hpp"

#include <array>
#include <cmath>

#include <toml++/toml.h>

#include "capture/recording_reader.hpp"
#include "config/config_loader.hpp"
#include "core/error.hpp"
#include "core/near_miss.hpp"
#include "tools/gyroctl/readings_csv.hpp"

namespace gyrod::tools::gyroctl {

namespace {

namespace fs = std::filesystem;
using daemon::Reading;

constexpr std::array kTopKeys = {std::string_view("config"),
                                 std::string_view("state_directory"),
                                 std::string_view("latitude_deg"),
                                 std::string_view("reading_sigma_gon"),
                                 std::string_view("allow_mixed_scale"),
                                 std::string_view("scale"),
                                 std::string_view("pointer"),
                                 std::string_view("measurement")};
constexpr std::array kEntryKeys = {
    std::string_view("source"),        std::string_view("kind"),      std::string_view("alpha_s"),
    std::string_view("alpha_s_sigma"), std::string_view("z"),         std::string_view("z_sigma"),
    std::string_view("w1k"),           std::string_view("w1k_sigma"), std::string_view("readings"),
    std::string_view("note"),          std::string_view("role"),      std::string_view("scale"),
    std::string_view("pointer")};
constexpr std::array kRoles = {std::string_view("tape_zero"), std::string_view("gyro1"), std::string_view("gyro2"),
                               std::string_view("tracking"), std::string_view("azimuth")};

std::string where(const fs::path& file, const toml::node& node) {
  const auto& at = node.source();
  return file.string() + ":" + std::to_string(at.begin.line) + ": ";
}

template <typename Keys>
void only_known(const toml::table& table, const Keys& known, const fs::path& file, const std::string& owner) {
  for (const auto& [key, value] : table) {
    const std::string_view k = key.str();
    if (std::find(known.begin(), known.end(), k) != known.end()) continue;
    std::string message = where(file, value) + owner + "unknown key '" + std::string(k) + "'";
    // A long enough prefix is a near miss too: latitude -> latitude_deg.
    const auto distance = [](std::string_view a, std::string_view b) {
      const bool prefix = a.size() >= 3 && (b.starts_with(a) || a.starts_with(b));
      return prefix ? std::size_t{1} : core::edit_distance(a, b);
    };
    if (const auto near = core::nearest_name(k, known, distance)) {
      message += " (did you mean '" + std::string(*near) + "'?)";
    }
    throw InputError(message + "; docs/gyroctl.md lists the set file's keys");
  }
}

std::optional<double> setup_number(const toml::table& t, std::string_view key, double min, double max,
                                   const fs::path& file, const std::string& owner, std::string_view unit) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto v = n->value<double>();
  if (!v || !std::isfinite(*v) || *v < min || *v > max) {
    throw InputError(where(file, *n) + owner + std::string(key) + " must be a number from " + std::to_string(min) +
                     " to " + std::to_string(max) + " " + std::string(unit));
  }
  return v;
}

std::optional<std::string> text(const toml::table& t, std::string_view key, const fs::path& file,
                                const std::string& owner) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return std::nullopt;
  const auto v = n->value<std::string>();
  if (!v) throw InputError(where(file, *n) + owner + std::string(key) + " must be a string (in quotes)");
  return v;
}

std::optional<Reading> reading(const toml::table& t, std::string_view key, std::string_view sigma_key, double max,
                               const fs::path& file, const std::string& owner, std::string_view unit) {
  const auto value = setup_number(t, key, 0.0, max, file, owner, unit);
  const auto sigma = setup_number(t, sigma_key, 0.0, 1e6, file, owner, unit);
  if (value && max == 400.0 && *value >= 400.0) {
    throw InputError(file.string() + ": " + owner + std::string(key) + " must be below 400 gon");
  }
  if (sigma && !value) {
    throw InputError(file.string() + ": " + owner + std::string(sigma_key) + " needs " + std::string(key));
  }
  if (sigma && *sigma <= 0.0) throw InputError(file.string() + ": " + owner + std::string(sigma_key) + " must be > 0");
  if (!value) return std::nullopt;
  return Reading{*value, sigma};
}

// A native recording knows the [scale] and [pointer] it was measured with.
void apply_recording_header(const fs::path& source, config::Config& c) {
  std::error_code ec;
  if (!fs::is_regular_file(source, ec) || !capture::recording::Reader::is_recording(source.string())) return;
  const nlohmann::json meta = capture::recording::Reader(source).metadata();
  if (!meta.contains("config") || !meta.at("config").is_object()) return;
  const nlohmann::json& recorded = meta.at("config");
  if (recorded.contains("scale") && recorded.at("scale").is_object()) {
    const nlohmann::json& s = recorded.at("scale");
    c.scale.zero_px = s.value("zero_px", c.scale.zero_px);
    c.scale.px_per_incr = s.value("px_per_incr", c.scale.px_per_incr);
    c.scale.sign = s.value("sign", c.scale.sign);
  }
  if (recorded.contains("pointer") && recorded.at("pointer").is_object()) {
    const nlohmann::json& p = recorded.at("pointer");
    if (p.contains("rows") && p.at("rows").is_array() && p.at("rows").size() == 2) {
      c.pointer.rows = {p.at("rows").at(0).get<int>(), p.at("rows").at(1).get<int>()};
    }
    if (p.contains("polarity") && p.at("polarity").is_string()) {
      c.pointer.polarity = p.at("polarity").get<std::string>() == "bright" ? config::PointerConfig::Polarity::bright
                                                                           : config::PointerConfig::Polarity::dark;
    }
  }
}

}  // namespace

Setup read_setup_file(const fs::path& file, const std::optional<config::Config>& base) {
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    const auto& at = e.source();
    const std::string text(e.description());
    if (text.find("File could not be opened") != std::string::npos) {
      throw InputError("cannot read the set file " + file.string() + "; check the path");
    }
    throw InputError(file.string() + ":" + std::to_string(at.begin.line) + ":" + std::to_string(at.begin.column) +
                     ": TOML syntax error: " + text + " (https://toml.io explains the syntax)");
  }
  const fs::path folder = file.parent_path();
  const auto resolve = [&folder](const std::string& p) { return fs::path(p).is_absolute() ? fs::path(p) : folder / p; };
  only_known(root, kTopKeys, file, "");
  Setup setup;
  setup.file = file;
  if (const auto c = text(root, "config", file, "")) setup.config_file = resolve(*c);
  if (const auto d = text(root, "state_directory", file, "")) setup.state_directory = resolve(*d);
  if (const toml::node* n = root.get("allow_mixed_scale")) {
    const auto v = n->value<bool>();
    if (!v) throw InputError(where(file, *n) + "allow_mixed_scale must be true or false");
    setup.allow_mixed_scale = *v;
  }
  config::Config start = base                ? *base
                         : setup.config_file ? config::load_config_file(*setup.config_file)
                                             : config::Config{};
  if (const auto lat = setup_number(root, "latitude_deg", -90.0, 90.0, file, "", "deg")) start.site.latitude_deg = lat;
  if (const auto s = setup_number(root, "reading_sigma_gon", 0.0, 1.0, file, "", "gon"))
    start.site.reading_sigma_gon = *s;

  const toml::node* list = root.get("measurement");
  if (list == nullptr || !list->is_array_of_tables() || list->as_array()->empty()) {
    throw InputError(file.string() +
                     ": no measurements: add one [[measurement]] table per recording, with source and kind");
  }
  const toml::array& entries = *list->as_array();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const toml::table& t = *entries.at(i).as_table();
    const std::string owner = "measurement[" + std::to_string(i + 1) + "]: ";
    only_known(t, kEntryKeys, file, owner);
    SetupEntry e;
    const auto source = text(t, "source", file, owner);
    const auto kind_text = text(t, "kind", file, owner);
    if (!source || !kind_text) {
      throw InputError(where(file, entries.at(i)) + owner +
                       "needs source (the recording, image-sequence directory or video file) and kind "
                       "(tape-zero, gyro or tracking)");
    }
    const auto kind = config::measurement_kind_from(*kind_text);
    if (!kind) {
      throw InputError(where(file, *t.get("kind")) + owner + "kind '" + *kind_text +
                       "' is not tape-zero, gyro or tracking");
    }
    e.source = resolve(*source);
    std::error_code ec;
    if (!fs::exists(e.source, ec)) {
      throw InputError(where(file, *t.get("source")) + owner + "source " + e.source.string() +
                       ": no such file or directory");
    }
    e.label = "measurement[" + std::to_string(i + 1) + "] (" + source->substr(source->find_last_of('/') + 1) + ")";
    e.config = start;
    e.config.measurement.kind = *kind;
    apply_recording_header(e.source, e.config);
    config::apply_display_sections(root, "", file.string(), e.config);
    config::apply_display_sections(t, "measurement[" + std::to_string(i + 1) + "]", file.string(), e.config);
    e.metadata.alpha_s_gon = reading(t, "alpha_s", "alpha_s_sigma", 400.0, file, owner, "gon");
    e.metadata.z_gon = reading(t, "z", "z_sigma", 400.0, file, owner, "gon");
    e.metadata.w1k_rad_s = reading(t, "w1k", "w1k_sigma", 100.0, file, owner, "rad/s");
    if (e.metadata.w1k_rad_s && !e.metadata.w1k_rad_s->sigma) {
      throw InputError(file.string() + ": " + owner + "w1k needs its sigma w1k_sigma");
    }
    if (const auto note = text(t, "note", file, owner)) e.metadata.notes.push_back(daemon::Note{"", *note});
    if (const auto readings = text(t, "readings", file, owner)) {
      if (*kind != config::MeasurementKind::tracking) {
        throw InputError(where(file, *t.get("readings")) + owner +
                         "readings (circle readings) belong to a tracking measurement, not to " + *kind_text);
      }
      e.readings = resolve(*readings);
      e.metadata.readings = read_readings_csv(e.readings);
    }
    if (const auto role = text(t, "role", file, owner)) {
      if (std::find(kRoles.begin(), kRoles.end(), *role) == kRoles.end()) {
        throw InputError(where(file, *t.get("role")) + owner + "role '" + *role +
                         "' is not tape_zero, gyro1, gyro2, tracking or azimuth");
      }
      e.role = *role;
    }
    setup.entries.push_back(std::move(e));
  }
  return setup;
}

}  // namespace gyrod::tools::gyroctl
