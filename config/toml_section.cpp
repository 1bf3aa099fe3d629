#include "config/toml_section.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/near_miss.hpp"

namespace gyrod::config {

namespace {

std::string format_number(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

const char* type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

}  // namespace

void Diagnostics::add(const toml::source_region& where, const std::string& what) {
  std::string message = source_name;
  if (where.begin.line > 0) {
    message += ':';
    message += std::to_string(where.begin.line);
    message += ':';
    message += std::to_string(where.begin.column);
  }
  message += ": ";
  message += what;
  messages.push_back(std::move(message));
}

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above_min = min_open ? x > min : x >= min;
  const bool below_max = max_open ? x < max : x <= max;
  return above_min && below_max;
}

std::string Range::describe() const {
  std::string text = min_open ? "> " : ">= ";
  text += format_number(min);
  text += max_open ? " and < " : " and <= ";
  text += format_number(max);
  return text;
}

std::string describe_value(const toml::node& node) {
  std::ostringstream os;
  if (const auto* s = node.as_string()) {
    os << '"' << s->get() << '"';  // as the user most likely wrote it, not toml++'s 'literal'
  } else {
    node.visit([&os](const auto& n) { os << n; });
  }
  std::string text = os.str();
  std::replace(text.begin(), text.end(), '\n', ' ');
  constexpr std::size_t kMax = 60;
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

TomlSection::TomlSection(const toml::table* table, std::string name, Diagnostics& diagnostics)
    : table_(table), name_(std::move(name)), diagnostics_(diagnostics) {}

std::string TomlSection::dotted(std::string_view key) const {
  return name_.empty() ? std::string(key) : name_ + "." + std::string(key);
}

bool TomlSection::has(std::string_view key) const {
  return table_ != nullptr && table_->contains(key);
}

const toml::node* TomlSection::declare(std::string_view key) {
  declared_.emplace_back(key);
  if (diagnostics_.keys != nullptr) diagnostics_.keys->push_back(dotted(key));
  return table_ == nullptr ? nullptr : table_->get(key);
}

void TomlSection::problem(std::string_view key, const std::string& what) {
  const toml::node* n = table_ == nullptr ? nullptr : table_->get(key);
  const toml::source_region where =
      n != nullptr ? n->source() : (table_ != nullptr ? table_->source() : toml::source_region{});
  diagnostics_.add(where, dotted(key) + ": " + what);
}

void TomlSection::bad_type(std::string_view key, const toml::node& node, std::string_view expected,
                           std::string_view hint) {
  std::string what =
      dotted(key) + " = " + describe_value(node) + ": is " + type_name(node) + "; expected " + std::string(expected);
  if (!hint.empty()) what += " (" + std::string(hint) + ")";
  diagnostics_.add(node.source(), what);
}

TomlSection TomlSection::section(std::string_view key) {
  const toml::node* n = declare(key);
  if (n == nullptr) return TomlSection(nullptr, dotted(key), diagnostics_);
  if (!n->is_table()) {
    bad_type(key, *n, "a table", "write it as a section: [" + dotted(key) + "]");
    return TomlSection(nullptr, dotted(key), diagnostics_);
  }
  return TomlSection(n->as_table(), dotted(key), diagnostics_);
}

void TomlSection::number(std::string_view key, double& out, const Range& range, std::string_view hint) {
  std::optional<double> value;
  number(key, value, range, hint);
  if (value) out = *value;
}

void TomlSection::number(std::string_view key, std::optional<double>& out, const Range& range, std::string_view hint) {
  const toml::node* n = declare(key);
  if (n == nullptr) return;
  std::optional<double> value;
  if (const auto* i = n->as_integer()) value = static_cast<double>(i->get());
  if (const auto* f = n->as_floating_point()) value = f->get();
  if (!value) {
    bad_type(key, *n, "a number " + range.describe(), hint);
    return;
  }
  if (!range.contains(*value)) {
    std::string what =
        dotted(key) + " = " + describe_value(*n) + ": out of range; expected a number " + range.describe();
    if (!hint.empty()) what += " (" + std::string(hint) + ")";
    diagnostics_.add(n->source(), what);
    return;
  }
  out = value;
}

void TomlSection::integer(std::string_view key, std::int64_t& out, std::int64_t min, std::int64_t max,
                          std::string_view hint) {
  const toml::node* n = declare(key);
  if (n == nullptr) return;
  const auto* i = n->as_integer();
  const std::string expected = "an integer from " + std::to_string(min) + " to " + std::to_string(max);
  if (i == nullptr) {
    bad_type(key, *n, expected, hint);
    return;
  }
  if (i->get() < min || i->get() > max) {
    std::string what = dotted(key) + " = " + describe_value(*n) + ": out of range; expected " + expected;
    if (!hint.empty()) what += " (" + std::string(hint) + ")";
    diagnostics_.add(n->source(), what);
    return;
  }
  out = i->get();
}

void TomlSection::boolean(std::string_view key, bool& out) {
  std::optional<bool> value;
  boolean(key, value);
  if (value) out = *value;
}

void TomlSection::boolean(std::string_view key, std::optional<bool>& out) {
  const toml::node* n = declare(key);
  if (n == nullptr) return;
  if (const auto* b = n->as_boolean()) {
    out = b->get();
    return;
  }
  bad_type(key, *n, "true or false (without quotes)", "");
}

void TomlSection::string(std::string_view key, std::string& out, std::string_view hint,
                         const std::function<std::optional<std::string>(const std::string&)>& check) {
  const toml::node* n = declare(key);
  if (n == nullptr) return;
  const auto* s = n->as_string();
  if (s == nullptr) {
    bad_type(key, *n, "a string in double quotes", hint);
    return;
  }
  if (check) {
    if (auto complaint = check(s->get())) {
      std::string what = dotted(key) + " = " + describe_value(*n) + ": " + *complaint;
      if (!hint.empty()) what += " (" + std::string(hint) + ")";
      diagnostics_.add(n->source(), what);
      return;
    }
  }
  out = s->get();
}

std::optional<std::size_t> TomlSection::choice(std::string_view key, std::initializer_list<std::string_view> choices) {
  std::string listed;
  for (const auto c : choices) listed += (listed.empty() ? "\"" : ", \"") + std::string(c) + "\"";
  const toml::node* n = declare(key);
  if (n == nullptr) return std::nullopt;
  const auto* s = n->as_string();
  if (s == nullptr) {
    bad_type(key, *n, "one of " + listed, "");
    return std::nullopt;
  }
  std::size_t index = 0;
  for (const auto c : choices) {
    if (s->get() == c) return index;
    ++index;
  }
  diagnostics_.add(n->source(), dotted(key) + " = " + describe_value(*n) + ": not a choice; expected one of " + listed);
  return std::nullopt;
}

const toml::node* TomlSection::node(std::string_view key) {
  return declare(key);
}

void TomlSection::finish() {
  if (table_ == nullptr) return;
  for (const auto& [key, value] : *table_) {
    const std::string_view name = key.str();
    if (std::find(declared_.begin(), declared_.end(), name) != declared_.end()) continue;
    std::string what = dotted(name) + ": unknown key";
    if (const auto closest = core::nearest_name(name, declared_)) {
      what += "; did you mean '" + std::string(*closest) + "'?";
    } else {
      std::string listed;
      for (const auto& d : declared_) listed += (listed.empty() ? "" : ", ") + d;
      what += "; remove it. Keys " + (name_.empty() ? std::string("at the top level") : "of [" + name_ + "]") + ": " +
              (listed.empty() ? std::string("none") : listed);
    }
    diagnostics_.add(key.source().begin.line > 0 ? key.source() : value.source(), what);
  }
}

}  // namespace gyrod::config
