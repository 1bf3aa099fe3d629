#include "tools/gyroctl/north_input_json.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "core/near_miss.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using core::north::InputId;
using core::north::kInputCount;
using core::north::NorthInputs;
using core::north::Quantity;
using nlohmann::json;

constexpr std::string_view kQuantityShape = R"({"value": x, "sigma": s})";

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string unknown_key_message(const std::string& key) {
  std::vector<std::string_view> known;
  for (std::size_t i = 0; i < kInputCount; ++i) known.push_back(core::north::input_name(static_cast<InputId>(i)));
  known.push_back("scale_sign");
  known.push_back("meta");
  // Case-blind, and a long enough prefix is a near miss too: latitude -> latitude_deg.
  const auto distance = [](std::string_view k, std::string_view name) {
    const bool prefix = k.size() >= 3 && (name.starts_with(k) || k.starts_with(name));
    return k == name ? std::size_t{0} : prefix ? std::size_t{1} : core::edit_distance(k, name);
  };
  std::string message = "unknown key '" + key + "'";
  if (const auto best = core::nearest_name(lower(key), known, distance)) {
    message += " (did you mean '" + std::string(*best) + "'?)";
  }
  return message + "; the keys are listed in docs/north.md and in gyroctl north --help";
}

std::string shown(const json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

double number_at(const json& object, const std::string& key, const std::string& path) {
  if (!object.contains(key)) {
    throw InputError(
        path + "." + key + " is missing" +
        (key == "sigma" ? std::string(" (give 0 for an exact value); a quantity is ") : "; a quantity is ") +
        std::string(kQuantityShape));
  }
  const json& v = object.at(key);
  if (!v.is_number()) throw InputError(path + "." + key + " must be a number, not " + shown(v));
  return v.get<double>();
}

Quantity quantity_from(const json& value, const std::string& key) {
  if (!value.is_object()) {
    throw InputError(key + " must be an object " + std::string(kQuantityShape) + ", not " + shown(value));
  }
  for (const auto& [k, v] : value.items()) {
    if (k != "value" && k != "sigma") {
      throw InputError("unknown key '" + key + "." + k + "': a quantity is " + std::string(kQuantityShape));
    }
  }
  return {.value = number_at(value, "value", key), .sigma = number_at(value, "sigma", key)};
}

int scale_sign_from(const json& value) {
  const json* v = &value;
  if (value.is_object()) {
    // {"value": 1, "sigma": 0} is accepted too: a sign has no uncertainty.
    const Quantity q = quantity_from(value, "scale_sign");
    if (q.sigma != 0.0) throw InputError("scale_sign.sigma must be 0: a sign has no uncertainty");
    v = &value.at("value");
  }
  if (!v->is_number() || (v->get<double>() != 1.0 && v->get<double>() != -1.0)) {
    throw InputError(
        "scale_sign must be +1 (gyro scale counts with the total station's circle) or -1 (against it), "
        "not " +
        shown(*v));
  }
  return v->get<double>() > 0.0 ? 1 : -1;
}

// Duplicate keys would silently keep the last value: refuse them while parsing.
json parse_strict(std::string_view text) {
  std::vector<std::set<std::string>> keys_seen;
  std::vector<std::string> path;
  const json::parser_callback_t callback = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        keys_seen.emplace_back();
        break;
      case json::parse_event_t::object_end:
        keys_seen.pop_back();
        break;
      case json::parse_event_t::key: {
        const auto key = parsed.get<std::string>();
        path.resize(keys_seen.size() - 1);
        path.push_back(key);
        if (!keys_seen.back().insert(key).second) {
          std::string full;
          for (const auto& p : path) full += (full.empty() ? "" : ".") + p;
          throw InputError("duplicate key '" + full + "': give each quantity once");
        }
        break;
      }
      default:
        break;
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), callback);
  } catch (const json::exception& e) {  // parse_error; out_of_range for 1e999
    std::string what = e.what();
    if (const auto pos = what.find("] "); pos != std::string::npos) what = what.substr(pos + 2);
    throw InputError("not valid JSON: " + what + " (NaN and Infinity are not JSON numbers)");
  }
}

}  // namespace

MeasurementSetFile parse_measurement_set(std::string_view text) {
  const json document = parse_strict(text);
  if (!document.is_object()) {
    throw InputError("a measurement set is a JSON object of quantities, not " + shown(document));
  }
  MeasurementSetFile file;
  NorthInputs& inputs = file.inputs;
  for (const auto& [key, value] : document.items()) {
    if (key == "meta") {  // free-form provenance: station, date, operator, ...
      if (value.is_object()) file.meta = value;
      continue;
    }
    if (key == "scale_sign") {
      inputs.scale_sign = scale_sign_from(value);
      continue;
    }
    const auto id = core::north::input_from_name(key);
    if (!id) throw InputError(unknown_key_message(key));
    if (*id == InputId::latitude_deg && value.is_number()) {
      inputs.set(*id, {.value = value.get<double>(), .sigma = 0.0});  // a plain number: exact
      continue;
    }
    inputs.set(*id, quantity_from(value, key));
  }
  return file;
}

NorthInputs parse_north_inputs(std::string_view text) {
  return parse_measurement_set(text).inputs;
}

NorthInputs read_north_inputs(const std::filesystem::path& file) {
  return read_measurement_set(file).inputs;
}

MeasurementSetFile read_measurement_set(const std::filesystem::path& file) {
  constexpr std::size_t kMaxBytes = 1 << 20;  // a measurement set is a few kB; /dev/zero is not one
  const bool from_stdin = file == "-";
  const std::string name = from_stdin ? std::string("stdin") : file.string();
  std::error_code ec;
  if (!from_stdin && std::filesystem::is_directory(file, ec)) {
    throw SystemError("cannot read " + name + ": is a directory, not a measurement-set file", EISDIR);
  }
  std::ifstream file_stream;
  if (!from_stdin) {
    file_stream.open(file, std::ios::binary);
    if (!file_stream) {
      const int error = errno;
      throw SystemError("cannot read " + name + ": " + std::generic_category().message(error), error);
    }
  }
  std::istream& in = from_stdin ? std::cin : file_stream;
  std::string text(kMaxBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) {
    const int error = errno;
    throw SystemError("cannot read " + name + ": " + std::generic_category().message(error), error);
  }
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxBytes) throw InputError("larger than 1 MiB: not a measurement set");
  return parse_measurement_set(text);
}

nlohmann::ordered_json north_inputs_to_json(const NorthInputs& inputs, const nlohmann::json& meta) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  if (!meta.empty()) out["meta"] = meta;
  if (inputs.scale_sign) out["scale_sign"] = *inputs.scale_sign;
  for (std::size_t i = 0; i < kInputCount; ++i) {
    if (!inputs.quantities[i]) continue;
    out[std::string(core::north::input_name(static_cast<InputId>(i)))] = {{"value", inputs.quantities[i]->value},
                                                                          {"sigma", inputs.quantities[i]->sigma}};
  }
  return out;
}

}  // namespace gyrod::tools::gyroctl
