#include "link/geocom_codec.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace gyrod::link::geocom {

namespace {

bool printable(std::string_view text) {
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) return false;
  }
  return true;
}

/// Decimal digits only, at most 5 of them (GeoCOM's codes and ids are 16-bit).
std::optional<unsigned> parse_code(std::string_view text) {
  if (text.empty() || text.size() > 5) return std::nullopt;
  unsigned value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || value > 65535) return std::nullopt;
  return value;
}

/// Splits at commas outside double quotes; nullopt for an unterminated string.
std::optional<std::vector<std::string>> split_values(std::string_view text) {
  std::vector<std::string> values;
  if (text.empty()) return values;
  std::string current;
  bool quoted = false;
  for (const char c : text) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      values.push_back(std::move(current));
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (quoted) return std::nullopt;
  values.push_back(std::move(current));
  return values;
}

/// "<a>[,<b>]" of a header: the code and the optional transaction id.
bool parse_code_and_transaction(std::string_view text, unsigned& code, unsigned& transaction) {
  const std::size_t comma = text.find(',');
  const auto first = parse_code(text.substr(0, comma));
  if (!first) return false;
  code = *first;
  transaction = 0;
  if (comma == std::string_view::npos) return true;
  const auto second = parse_code(text.substr(comma + 1));
  if (!second) return false;
  transaction = *second;
  return true;
}

std::string join(std::span<const std::string> values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ',';
    out += values[i];
  }
  return out;
}

}  // namespace

std::string encode_request(unsigned rpc, unsigned transaction, std::span<const std::string> args, bool leading_lf) {
  std::string out = leading_lf ? "\n%R1Q," : "%R1Q,";
  out += std::to_string(rpc);
  if (transaction != 0) out.append(",").append(std::to_string(transaction));
  out += ':';
  out += join(args);
  out += "\r\n";
  return out;
}

std::string encode_reply(const Reply& reply) {
  // Appends, not operator+ chains: GCC 12 warns falsely (-Wrestrict) on those.
  std::string out = "%R1P,";
  out.append(std::to_string(reply.com_rc)).append(",").append(std::to_string(reply.transaction));
  out.append(":").append(std::to_string(reply.rc));
  for (const auto& v : reply.values) out.append(",").append(v);
  out += "\r\n";
  return out;
}

ParsedReply parse_reply(std::string_view line) {
  constexpr std::string_view kPrefix = "%R1P,";
  if (line.size() > kMaxLineBytes) return {std::nullopt, "longer than " + std::to_string(kMaxLineBytes) + " bytes"};
  if (!printable(line)) return {std::nullopt, "holds bytes that are not printable ASCII"};
  if (line.substr(0, kPrefix.size()) != kPrefix) return {std::nullopt, "does not start with %R1P,"};
  const std::string_view rest = line.substr(kPrefix.size());
  const std::size_t colon = rest.find(':');
  if (colon == std::string_view::npos) return {std::nullopt, "has no ':' after the header"};
  Reply r;
  if (!parse_code_and_transaction(rest.substr(0, colon), r.com_rc, r.transaction)) {
    return {std::nullopt, "has a bad header (expected <com_rc>,<tr>)"};
  }
  const std::string_view body = rest.substr(colon + 1);
  const std::size_t comma = body.find(',');
  const auto rc = parse_code(body.substr(0, comma));
  if (!rc) return {std::nullopt, "has no return code after ':'"};
  r.rc = *rc;
  if (comma != std::string_view::npos) {
    // Nothing after the comma is one empty value (a reply's empty string field).
    const std::string_view text = body.substr(comma + 1);
    auto values =
        text.empty() ? std::optional<std::vector<std::string>>(std::vector<std::string>{""}) : split_values(text);
    if (!values) return {std::nullopt, "has an unterminated string"};
    r.values = std::move(*values);
  }
  return {std::move(r), ""};
}

ParsedRequest parse_request(std::string_view line) {
  constexpr std::string_view kPrefix = "%R1Q,";
  if (line.size() > kMaxLineBytes) return {std::nullopt, "longer than " + std::to_string(kMaxLineBytes) + " bytes"};
  if (!printable(line)) return {std::nullopt, "holds bytes that are not printable ASCII"};
  if (line.substr(0, kPrefix.size()) != kPrefix) return {std::nullopt, "does not start with %R1Q,"};
  const std::string_view rest = line.substr(kPrefix.size());
  const std::size_t colon = rest.find(':');
  if (colon == std::string_view::npos) return {std::nullopt, "has no ':' after the procedure number"};
  Request q;
  if (!parse_code_and_transaction(rest.substr(0, colon), q.rpc, q.transaction)) {
    return {std::nullopt, "has a bad procedure number"};
  }
  auto args = split_values(rest.substr(colon + 1));
  if (!args) return {std::nullopt, "has an unterminated string"};
  q.args = std::move(*args);
  return {std::move(q), ""};
}

std::string encode_double(double value) {
  if (!std::isfinite(value)) value = 0.0;
  char text[64];
  std::snprintf(text, sizeof text, "%.12f", value);
  std::string out(text);
  while (out.size() > 2 && out.back() == '0' && out[out.size() - 2] != '.') out.pop_back();
  if (out == "-0.0") out = "0.0";
  return out;
}

std::string encode_integer(long long value) {
  return std::to_string(value);
}

std::string encode_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    const bool plain = static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) <= 0x7e && c != '"';
    out += plain ? c : '?';
  }
  out += '"';
  return out;
}

std::optional<double> parse_double(std::string_view text) {
  if (text.empty() || text.size() > 64) return std::nullopt;
  if (text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> parse_integer(std::string_view text) {
  if (text.empty() || text.size() > 20) return std::nullopt;
  if (text.front() == '+') text.remove_prefix(1);
  long long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<std::string> parse_string(std::string_view text) {
  if (text.size() < 2 || text.front() != '"' || text.back() != '"') return std::nullopt;
  const std::string_view inner = text.substr(1, text.size() - 2);
  if (inner.find('"') != std::string_view::npos) return std::nullopt;
  return std::string(inner);
}

void LineAssembler::feed(std::string_view bytes) {
  for (const char c : bytes) {
    if (c == '\n') {
      if (!overflowing_) {
        if (!partial_.empty() && partial_.back() == '\r') partial_.pop_back();
        if (!partial_.empty()) lines_.push_back(std::move(partial_));
      }
      partial_.clear();
      overflowing_ = false;
      continue;
    }
    if (overflowing_) continue;
    if (partial_.size() >= kMaxLineBytes + 1) {  // + 1: room for the CR
      partial_.clear();
      overflowing_ = true;
      ++overflows_;
      continue;
    }
    partial_.push_back(c);
  }
}

std::optional<std::string> LineAssembler::next_line() {
  if (lines_.empty()) return std::nullopt;
  std::string line = std::move(lines_.front());
  lines_.pop_front();
  return line;
}

void LineAssembler::clear() {
  partial_.clear();
  lines_.clear();
  overflowing_ = false;
}

}  // namespace gyrod::link::geocom
