#pragma once
// A strict reader for one TOML table: every key the program reads is declared through
// one of the typed getters (which also check the range and name the fix), and finish()
// reports every key of the file that nobody declared. Problems are collected with file,
// line, column and the dotted key, so a config file's errors are reported all at once.

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace gyrod::config {

/// Problems found while reading a document; `keys`, if set, receives every declared key.
struct Diagnostics {
  std::string source_name;
  std::vector<std::string> messages;
  std::vector<std::string>* keys = nullptr;

  /// "FILE:LINE:COL: what" (LINE:COL omitted when the position is unknown).
  void add(const toml::source_region& where, const std::string& what);
};

/// A closed numeric range; bounds are inclusive unless the *_open flags say otherwise.
struct Range {
  double min;
  double max;
  bool min_open = false;
  bool max_open = false;

  [[nodiscard]] bool contains(double x) const;
  [[nodiscard]] std::string describe() const;
};

class TomlSection {
 public:
  /// `table` may be null (section absent): every getter then keeps its default.
  TomlSection(const toml::table* table, std::string name, Diagnostics& diagnostics);

  /// A sub-table, e.g. [fit.gyro]; absent is fine, a non-table value is an error.
  [[nodiscard]] TomlSection section(std::string_view key);

  // Each getter declares `key`, leaves `out` unchanged if the key is absent or its value
  // bad, and records a problem naming the key, the value and `hint` (unit, example).
  void number(std::string_view key, double& out, const Range& range, std::string_view hint);
  void number(std::string_view key, std::optional<double>& out, const Range& range, std::string_view hint);
  void integer(std::string_view key, std::int64_t& out, std::int64_t min, std::int64_t max, std::string_view hint);
  void boolean(std::string_view key, bool& out);
  void boolean(std::string_view key, std::optional<bool>& out);
  void string(std::string_view key, std::string& out, std::string_view hint,
              const std::function<std::optional<std::string>(const std::string&)>& check = {});
  /// One of `choices`; returns the index chosen, or nullopt if absent or bad.
  std::optional<std::size_t> choice(std::string_view key, std::initializer_list<std::string_view> choices);
  /// The raw node for keys with a union type (e.g. a speed: string or number); declares the key.
  const toml::node* node(std::string_view key);
  /// Records a problem at `key` (or at the table if the key is absent).
  void problem(std::string_view key, const std::string& what);

  /// Reports keys present in the file but never declared, with the closest known key.
  void finish();

  [[nodiscard]] std::string dotted(std::string_view key) const;
  [[nodiscard]] bool present() const { return table_ != nullptr; }
  [[nodiscard]] bool has(std::string_view key) const;

 private:
  const toml::node* declare(std::string_view key);
  void bad_type(std::string_view key, const toml::node& node, std::string_view expected, std::string_view hint);

  const toml::table* table_;
  std::string name_;
  Diagnostics& diagnostics_;
  std::vector<std::string> declared_;
};

/// A TOML value as the user wrote it, for messages ("-3", "\"fast\"", "[1, 2]").
[[nodiscard]] std::string describe_value(const toml::node& node);

}  // namespace gyrod::config
