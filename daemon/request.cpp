#include "daemon/request.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <vector>

#include <nlohmann/json.hpp>

namespace gyrod::daemon {

namespace {

using nlohmann::json;

struct Bad {
  std::string message;
};

// At most this many bytes of a client's text go into a message: an ERROR never grows
// with what was sent (a 1 MiB key, 50,000 nested arrays).
constexpr std::size_t kMaxEchoBytes = 40;

// `text` quoted, cut to kMaxEchoBytes at a UTF-8 character boundary.
std::string bounded_quote(std::string_view text) {
  if (text.size() <= kMaxEchoBytes) return "\"" + std::string(text) + "\"";
  std::size_t cut = kMaxEchoBytes;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0u) == 0x80u) --cut;  // not inside a character
  return "\"" + std::string(text.substr(0, cut)) + "...\" (" + std::to_string(text.size()) + " bytes)";
}

// A value as a message shows it: scalars as written, never a whole array or object
// (json::dump() of a deep value recurses once per level: it must never see one).
std::string describe(const json& v) {
  if (v.is_string()) return bounded_quote(v.get_ref<const std::string&>());
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return v.dump();  // a number, a bool or null: short
}

void allow_only(const json& j, std::string_view cls, std::initializer_list<std::string_view> fields) {
  for (const auto& [key, value] : j.items()) {
    if (key == "class" || key == "tag") continue;
    bool known = false;
    for (const auto f : fields) known = known || key == f;
    if (!known) {
      std::string listed;
      for (const auto f : fields) listed += (listed.empty() ? "" : ", ") + std::string(f);
      throw Bad{std::string(cls) + ": unknown field " + bounded_quote(key) + "; " +
                (listed.empty() ? std::string("it takes no fields") : "it takes " + listed)};
    }
  }
}

std::optional<double> number(const json& j, std::string_view cls, const char* name, double min, double max,
                             std::string_view unit) {
  if (!j.contains(name)) return std::nullopt;
  const json& v = j.at(name);
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < min || v.get<double>() > max) {
    char range[64];
    std::snprintf(range, sizeof range, "from %g to %g", min, max);
    throw Bad{std::string(cls) + ": \"" + name + "\" must be a number " + range + " " + std::string(unit) + ", not " +
              describe(v)};
  }
  return v.get<double>();
}

std::optional<Reading> reading(const json& j, std::string_view cls, const char* name, const char* sigma_name,
                               double min, double max, std::string_view unit, bool sigma_required) {
  const auto value = number(j, cls, name, min, max, unit);
  const auto sigma = number(j, cls, sigma_name, 0.0, 1e6, unit);
  if (sigma && *sigma <= 0.0) throw Bad{std::string(cls) + ": \"" + sigma_name + "\" must be > 0"};
  if (sigma && !value) throw Bad{std::string(cls) + ": \"" + sigma_name + "\" needs \"" + name + "\""};
  if (value && !sigma && sigma_required) {
    throw Bad{std::string(cls) + ": \"" + name + "\" needs its sigma \"" + sigma_name + "\""};
  }
  if (!value) return std::nullopt;
  return Reading{*value, sigma};
}

MeasurementMetadata metadata(const json& j, std::string_view cls) {
  MeasurementMetadata m;
  // Total-station readings in gon, [0, 400).
  m.alpha_s_gon = reading(j, cls, "alpha_s", "alpha_s_sigma", 0.0, 400.0, "gon", false);
  m.z_gon = reading(j, cls, "z", "z_sigma", 0.0, 400.0, "gon", false);
  m.w1k_rad_s = reading(j, cls, "w1k", "w1k_sigma", 1e-9, 100.0, "rad/s", true);
  for (const auto* r : {&m.alpha_s_gon, &m.z_gon}) {
    if (*r && (*r)->value >= 400.0) throw Bad{std::string(cls) + ": a direction must be below 400 gon"};
  }
  if (j.contains("note")) {
    const json& note = j.at("note");
    if (!note.is_string() || note.get_ref<const std::string&>().size() > kMaxNoteBytes) {
      throw Bad{std::string(cls) + ": \"note\" must be a string of at most " + std::to_string(kMaxNoteBytes) +
                " bytes"};
    }
    m.notes.push_back(Note{"", note.get<std::string>()});  // gyrod stamps the time when it takes it
  }
  return m;
}

const std::initializer_list<std::string_view> kMetadataFields = {"alpha_s", "alpha_s_sigma", "z",   "z_sigma",
                                                                 "w1k",     "w1k_sigma",     "note"};

void allow_metadata_and(const json& j, std::string_view cls, std::initializer_list<std::string_view> extra) {
  std::vector<std::string_view> fields(kMetadataFields);
  fields.insert(fields.end(), extra);
  for (const auto& [key, value] : j.items()) {
    if (key == "class" || key == "tag") continue;
    if (std::find(fields.begin(), fields.end(), key) == fields.end()) {
      std::string listed;
      for (const auto f : fields) listed += (listed.empty() ? "" : ", ") + std::string(f);
      throw Bad{std::string(cls) + ": unknown field " + bounded_quote(key) + "; it takes " + listed};
    }
  }
}

std::optional<std::string> id_field(const json& j, std::string_view cls, const char* name) {
  if (!j.contains(name)) return std::nullopt;
  const json& v = j.at(name);
  if (!v.is_string() || v.get_ref<const std::string&>().empty() ||
      v.get_ref<const std::string&>().size() > MeasurementId::kCapacity) {
    throw Bad{std::string(cls) + ": \"" + name + "\" must be a result id (RESULTS lists them), not " + describe(v)};
  }
  return v.get<std::string>();
}

std::string file_name(const json& j, std::string_view cls) {
  if (!j.contains("file")) return {};
  const json& v = j.at("file");
  if (!v.is_string() || v.get_ref<const std::string&>().empty() || v.get_ref<const std::string&>().size() > 200) {
    throw Bad{std::string(cls) + ": \"file\" must be a file name of 1 to 200 bytes, e.g. \"mount-check\", not " +
              describe(v)};
  }
  return v.get<std::string>();
}

RecordRequest record_request(const json& j) {
  allow_metadata_and(j, "RECORD", {"enable", "file", "seconds", "frames", "start"});
  RecordRequest r;
  if (j.contains("enable")) {
    if (!j.at("enable").is_boolean()) throw Bad{"RECORD: \"enable\" must be true (start) or false (stop)"};
    r.enable = j.at("enable").get<bool>();
  }
  if (!r.enable) {
    for (const auto& [key, value] : j.items()) {
      if (key != "class" && key != "tag" && key != "enable") {
        throw Bad{"RECORD: {\"enable\": false} stops the recording and takes no other fields, not " +
                  bounded_quote(key)};
      }
    }
    return r;
  }
  r.file = file_name(j, "RECORD");
  r.seconds = number(j, "RECORD", "seconds", 0.0, 7 * 86400.0, "s");
  if (r.seconds && *r.seconds <= 0.0) throw Bad{"RECORD: \"seconds\" must be > 0"};
  if (j.contains("frames")) {
    const json& n = j.at("frames");
    if (!n.is_number_integer() || n.get<std::int64_t>() < 1) {
      throw Bad{"RECORD: \"frames\" must be a positive integer, not " + describe(n)};
    }
    r.frames = n.get<std::int64_t>();
  }
  if (j.contains("start")) {
    const json& k = j.at("start");
    if (!k.is_string() || !config::measurement_kind_from(k.get_ref<const std::string&>())) {
      throw Bad{"RECORD: \"start\" must be a measurement kind: \"tape-zero\", \"gyro\" or \"tracking\""};
    }
    r.start = config::measurement_kind_from(k.get_ref<const std::string&>());
  }
  r.metadata = metadata(j, "RECORD");
  if (!r.start && r.metadata != MeasurementMetadata{}) {
    throw Bad{"RECORD: metadata (alpha_s, z, w1k, note) belongs to the measurement \"start\" begins; add \"start\""};
  }
  return r;
}

// READING: {"hz": 307.1234} (now), with "t" (s on the measurement's axis), or an import
// {"readings": [[t, hz], ...]}; "id" names a measurement other than the running one.
ReadingRequest reading_request(const json& j) {
  allow_only(j, "READING", {"id", "t", "hz", "readings"});
  ReadingRequest r;
  r.id = id_field(j, "READING", "id");
  constexpr double kMaxT = 7 * 86400.0;
  if (j.contains("readings")) {
    if (j.contains("hz") || j.contains("t")) {
      throw Bad{"READING: give either \"hz\" (and \"t\") or \"readings\" [[t, hz], ...], not both"};
    }
    const json& list = j.at("readings");
    if (!list.is_array() || list.empty() || list.size() > 500) {
      throw Bad{"READING: \"readings\" must be an array of 1 to 500 pairs [t_s, hz_gon]"};
    }
    for (const json& pair : list) {
      const bool ok = pair.is_array() && pair.size() == 2 && pair[0].is_number() && pair[1].is_number() &&
                      std::isfinite(pair[0].get<double>()) && std::abs(pair[0].get<double>()) <= kMaxT &&
                      std::isfinite(pair[1].get<double>()) && pair[1].get<double>() >= 0.0 &&
                      pair[1].get<double>() < 400.0;
      if (!ok) throw Bad{"READING: each reading is [t_s, hz_gon] with |t_s| <= 604800 and hz in [0, 400) gon"};
      r.readings.push_back(CircleReading{pair[0].get<double>(), pair[1].get<double>()});
    }
    return r;
  }
  const auto hz = number(j, "READING", "hz", 0.0, 400.0, "gon");
  if (!hz || *hz >= 400.0) throw Bad{"READING: \"hz\" (the circle reading, gon in [0, 400)) is required"};
  r.hz_gon = *hz;
  r.t_s = number(j, "READING", "t", -kMaxT, kMaxT, "s");
  return r;
}

HistoryRequest history_request(const json& j) {
  allow_only(j, "HISTORY", {"points"});
  HistoryRequest h;
  if (j.contains("points")) {
    const json& n = j.at("points");
    if (!n.is_number_integer() || n.get<std::int64_t>() < 1 || n.get<std::int64_t>() > kMaxHistoryPoints) {
      throw Bad{"HISTORY: \"points\" must be an integer from 1 to " + std::to_string(kMaxHistoryPoints) + ", not " +
                n.dump()};
    }
    h.points = n.get<std::int64_t>();
  }
  return h;
}

JournalRequest journal_request(const json& j) {
  allow_only(j, "JOURNAL", {"id", "offset"});
  auto id = id_field(j, "JOURNAL", "id");
  if (!id) throw Bad{"JOURNAL: \"id\" is required (RESULTS lists the ids)"};
  JournalRequest r{*id, 0};
  if (j.contains("offset")) {
    const json& n = j.at("offset");
    if (!n.is_number_integer() || n.get<std::int64_t>() < 0) {
      throw Bad{"JOURNAL: \"offset\" must be a byte offset >= 0 (the last reply's next_offset), not " + n.dump()};
    }
    r.offset = n.get<std::uint64_t>();
  }
  return r;
}

RequestBody body_of(const json& j, const std::string& cls) {
  if (cls == "VERSION") {
    allow_only(j, cls, {});
    return VersionRequest{};
  }
  if (cls == "STATUS") {
    allow_only(j, cls, {});
    return StatusRequest{};
  }
  if (cls == "RESULTS") {
    allow_only(j, cls, {"last", "id"});
    ResultsRequest r;
    if (j.contains("last")) {
      const json& n = j.at("last");
      if (!n.is_number_integer() || n.get<std::int64_t>() < 1) {
        throw Bad{"RESULTS: \"last\" must be a positive integer, not " + describe(n)};
      }
      r.last = n.get<std::int64_t>();
    }
    r.id = id_field(j, cls, "id");
    return r;
  }
  if (cls == "WATCH") {
    allow_only(j, cls, {"enable", "decimate"});
    WatchRequest w;
    if (j.contains("enable")) {
      if (!j.at("enable").is_boolean()) throw Bad{"WATCH: \"enable\" must be true or false"};
      w.enable = j.at("enable").get<bool>();
    }
    if (j.contains("decimate")) {
      const json& d = j.at("decimate");
      if (!d.is_number_integer() || d.get<std::int64_t>() < 1 || d.get<std::int64_t>() > 100000) {
        throw Bad{"WATCH: \"decimate\" must be an integer from 1 (every frame) to 100000, not " + describe(d)};
      }
      w.decimate = d.get<std::int64_t>();
    }
    return w;
  }
  if (cls == "START") {
    allow_metadata_and(j, cls, {"kind"});
    if (!j.contains("kind") || !j.at("kind").is_string() ||
        !config::measurement_kind_from(j.at("kind").get_ref<const std::string&>())) {
      throw Bad{"START: \"kind\" must be \"tape-zero\", \"gyro\" or \"tracking\""};
    }
    return StartRequest{*config::measurement_kind_from(j.at("kind").get_ref<const std::string&>()), metadata(j, cls)};
  }
  if (cls == "STOP") {
    allow_metadata_and(j, cls, {});
    return StopRequest{metadata(j, cls)};
  }
  if (cls == "ANNOTATE") {
    allow_metadata_and(j, cls, {"id"});
    auto id = id_field(j, cls, "id");
    if (!id) throw Bad{"ANNOTATE: \"id\" is required (RESULTS lists the ids)"};
    return AnnotateRequest{*id, metadata(j, cls)};
  }
  if (cls == "EXPORT") {
    allow_only(j, cls, {"tape_zero", "gyro1", "gyro2", "tracking", "azimuth", "ids", "allow_mixed_scale"});
    ExportRequest e;
    if (j.contains("ids")) {
      const json& ids = j.at("ids");
      if (!ids.is_array() || ids.size() > 64) throw Bad{"EXPORT: \"ids\" must be an array of at most 64 result ids"};
      for (const json& id : ids) {
        if (!id.is_string() || id.get_ref<const std::string&>().empty() ||
            id.get_ref<const std::string&>().size() > MeasurementId::kCapacity) {
          throw Bad{"EXPORT: \"ids\" must hold result ids (RESULTS lists them)"};
        }
        e.selection.ids.push_back(id.get<std::string>());
      }
    }
    if (j.contains("allow_mixed_scale")) {
      if (!j.at("allow_mixed_scale").is_boolean()) throw Bad{"EXPORT: \"allow_mixed_scale\" must be true or false"};
      e.selection.allow_mixed_scale = j.at("allow_mixed_scale").get<bool>();
    }
    e.selection.tape_zero = id_field(j, cls, "tape_zero");
    e.selection.gyro1 = id_field(j, cls, "gyro1");
    e.selection.gyro2 = id_field(j, cls, "gyro2");
    e.selection.tracking = id_field(j, cls, "tracking");
    e.selection.azimuth = id_field(j, cls, "azimuth");
    return e;
  }
  if (cls == "READING") return reading_request(j);
  if (cls == "TARGET") {
    allow_only(j, cls, {"id"});
    return TargetRequest{id_field(j, cls, "id")};
  }
  if (cls == "RECORD") return record_request(j);
  if (cls == "HISTORY") return history_request(j);
  if (cls == "JOURNAL") return journal_request(j);
  if (cls == "SNAPSHOT") {
    allow_only(j, cls, {"file"});
    return SnapshotRequest{file_name(j, cls)};
  }
  throw Bad{"unknown class " + bounded_quote(cls) +
            "; requests are VERSION, WATCH, STATUS, START, STOP, ANNOTATE, READING, RESULTS, EXPORT, RECORD, "
            "SNAPSHOT, HISTORY, JOURNAL and TARGET"};
}

// The limits every line is held to before a JSON parser sees it: its length, its
// nesting depth (a request is a flat object) and no NUL byte (nlohmann's lexer takes
// NUL for the end of the input, which would silently drop the rest of the line).
std::optional<std::string> shape_problem(std::string_view line) {
  if (line.size() > kMaxRequestBytes) {
    return "request line of " + std::to_string(line.size()) + " bytes; a request is at most " +
           std::to_string(kMaxRequestBytes) + " bytes";
  }
  std::size_t depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (const char c : line) {
    if (c == '\0') return std::string("a NUL byte in the request line; send plain JSON text, one object per line");
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      if (++depth > kMaxRequestDepth) {
        return "JSON nested more than " + std::to_string(kMaxRequestDepth) +
               " levels deep; a request is a flat object, e.g. {\"class\":\"STATUS\"}";
      }
    } else if ((c == '}' || c == ']') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

}  // namespace

std::variant<Request, RequestError> parse_request(std::string_view line) {
  if (auto problem = shape_problem(line)) return RequestError{std::move(*problem), ""};
  const json j = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    return RequestError{"not a JSON object; send one object per line, e.g. {\"class\":\"STATUS\"}", ""};
  }
  if (!j.is_object())
    return RequestError{"a request is a JSON object with a \"class\", e.g. {\"class\":\"STATUS\"}", ""};
  std::string tag;
  if (j.contains("tag")) {
    if (!j.at("tag").is_string() || j.at("tag").get_ref<const std::string&>().size() > kMaxTagBytes) {
      return RequestError{"\"tag\" must be a string of at most " + std::to_string(kMaxTagBytes) + " bytes", ""};
    }
    tag = j.at("tag").get<std::string>();
  }
  if (!j.contains("class") || !j.at("class").is_string()) {
    return RequestError{"a request needs a \"class\" string, e.g. {\"class\":\"STATUS\"}", tag};
  }
  try {
    return Request{tag, body_of(j, j.at("class").get<std::string>())};
  } catch (const Bad& bad) {
    return RequestError{bad.message, tag};
  }
}

}  // namespace gyrod::daemon
