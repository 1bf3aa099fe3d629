#pragma once
// A small streaming JSON writer for the records gyrod publishes, one line each (NDJSON).
// Why not nlohmann::json for output: building a json object allocates per field; this
// writer appends into one reused buffer, so after warm-up a FRAME record costs no
// allocation (bench/daemon measures it). Numbers use std::to_chars (shortest text that
// reads back to the same double). Strings are escaped, and bytes that are not valid
// UTF-8 become U+FFFD, so every line is valid JSON whatever a client sent us.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace gyrod::daemon {

class JsonWriter {
 public:
  explicit JsonWriter(std::size_t reserve_bytes = 4096);

  /// Empties the buffer, keeping its capacity.
  void clear();

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  /// Starts a member: writes the separator and "key":.
  JsonWriter& key(std::string_view name);

  JsonWriter& value(double x);  ///< a non-finite number is written as null; prefer field() which omits it
  JsonWriter& value(std::int64_t x);
  JsonWriter& value(int x) { return value(static_cast<std::int64_t>(x)); }
  JsonWriter& value(bool b);
  JsonWriter& value(std::string_view s);
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& null();

  // Members. An absent optional or a non-finite number writes nothing: gyrod omits a
  // field without a value rather than writing null (docs/protocol.md).
  JsonWriter& field(std::string_view name, double x);
  JsonWriter& field(std::string_view name, const std::optional<double>& x);
  JsonWriter& field(std::string_view name, std::int64_t x) { return key(name).value(x); }
  JsonWriter& field(std::string_view name, int x) { return key(name).value(x); }
  JsonWriter& field(std::string_view name, bool b) { return key(name).value(b); }
  JsonWriter& field(std::string_view name, std::string_view s) { return key(name).value(s); }
  JsonWriter& field(std::string_view name, const char* s) { return key(name).value(s); }

  /// Appends the newline that ends an NDJSON record.
  void end_line();

  [[nodiscard]] std::string_view view() const { return buffer_; }
  [[nodiscard]] std::size_t size() const { return buffer_.size(); }

 private:
  void separator();
  void append_string(std::string_view s);
  void push();
  void pop();

  std::string buffer_;
  static constexpr std::size_t kMaxDepth = 16;
  std::array<bool, kMaxDepth> first_{};  ///< per nesting level: no member written yet
  std::size_t depth_ = 0;
  bool after_key_ = false;
};

}  // namespace gyrod::daemon
