#include "daemon/json_writer.hpp"

#include <charconv>
#include <cmath>

namespace gyrod::daemon {

namespace {

// Length of the valid UTF-8 sequence starting at s[i], or 0 if it is not valid.
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto byte = [&s](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  std::size_t length = 0;
  unsigned min_code = 0;
  unsigned code = 0;
  if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
    code = lead & 0x1Fu;
    min_code = 0x80;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    code = lead & 0x0Fu;
    min_code = 0x800;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    code = lead & 0x07u;
    min_code = 0x10000;
  } else {
    return 0;
  }
  if (i + length > s.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
    code = (code << 6) | (byte(i + k) & 0x3Fu);
  }
  if (code < min_code || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return length;
}

}  // namespace

JsonWriter::JsonWriter(std::size_t reserve_bytes) {
  buffer_.reserve(reserve_bytes);
}

void JsonWriter::clear() {
  buffer_.clear();
  depth_ = 0;
  after_key_ = false;
}

void JsonWriter::separator() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (depth_ > 0) {
    if (!first_[depth_ - 1]) buffer_ += ',';
    first_[depth_ - 1] = false;
  }
}

void JsonWriter::push() {
  if (depth_ < kMaxDepth) first_[depth_] = true;
  ++depth_;
}

void JsonWriter::pop() {
  if (depth_ > 0) --depth_;
}

JsonWriter& JsonWriter::begin_object() {
  separator();
  buffer_ += '{';
  push();
  return *this;
}

JsonWriter& JsonWriter::end_object() {
  buffer_ += '}';
  pop();
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  separator();
  buffer_ += '[';
  push();
  return *this;
}

JsonWriter& JsonWriter::end_array() {
  buffer_ += ']';
  pop();
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  separator();
  append_string(name);
  buffer_ += ':';
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::null() {
  separator();
  buffer_ += "null";
  return *this;
}

JsonWriter& JsonWriter::value(double x) {
  if (!std::isfinite(x)) return null();
  separator();
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, x);
  buffer_.append(text, result.ptr);
  return *this;
}

JsonWriter& JsonWriter::value(std::int64_t x) {
  separator();
  char text[24];
  const auto result = std::to_chars(text, text + sizeof text, x);
  buffer_.append(text, result.ptr);
  return *this;
}

JsonWriter& JsonWriter::value(bool b) {
  separator();
  buffer_ += b ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::value(std::string_view s) {
  separator();
  append_string(s);
  return *this;
}

void JsonWriter::append_string(std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  buffer_ += '"';
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '"' || c == '\\') {
      buffer_ += '\\';
      buffer_ += static_cast<char>(c);
    } else if (c == '\n') {
      buffer_ += "\\n";
    } else if (c == '\t') {
      buffer_ += "\\t";
    } else if (c == '\r') {
      buffer_ += "\\r";
    } else if (c < 0x20 || c == 0x7F) {
      buffer_ += "\\u00";
      buffer_ += kHex[c >> 4];
      buffer_ += kHex[c & 0xF];
    } else if (c < 0x80) {
      buffer_ += static_cast<char>(c);
    } else if (const std::size_t n = utf8_sequence_length(s, i); n > 0) {
      buffer_.append(s.data() + i, n);
      i += n - 1;
    } else {
      buffer_ += "\xEF\xBF\xBD";  // U+FFFD for a byte that is not valid UTF-8
    }
  }
  buffer_ += '"';
}

JsonWriter& JsonWriter::field(std::string_view name, double x) {
  if (!std::isfinite(x)) return *this;
  return key(name).value(x);
}

JsonWriter& JsonWriter::field(std::string_view name, const std::optional<double>& x) {
  if (!x || !std::isfinite(*x)) return *this;
  return key(name).value(*x);
}

void JsonWriter::end_line() {
  buffer_ += '\n';
}

}  // namespace gyrod::daemon
