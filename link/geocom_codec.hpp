#pragma once
// GeoCOM's ASCII framing, without I/O. Facts from Leica's GeoCOM reference as the public
// implementations document it (GeoComPy, DMPACK); the code is our own:
//   request  [LF]%R1Q,<rpc>[,<tr>]:[<p0>[,<p1>...]]CR LF
//   reply        %R1P,<com_rc>[,<tr>]:<rc>[,<p0>[,<p1>...]]CR LF
// rpc: the procedure's number (TMC_GetAngle5 is 2107); tr: a transaction id the reply
// echoes (0 when the request had none); com_rc: the instrument's communication layer
// (0: ok); rc: the procedure's return code (0: GRC_OK; geocom_return_codes.hpp). Values
// are decimal integers, doubles (angles in radians), strings in double quotes (which may
// hold commas) and bytes as 'hh'. The optional LF before a request clears the
// instrument's receive buffer.
//
// Replies come from a wire: parsing is strict and never throws. A line that is not a
// reply is a value with the problem in words (the client counts it as garbage).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace gyrod::link::geocom {

/// Longest line accepted (the longest reply gyrod asks for is ~120 bytes).
inline constexpr std::size_t kMaxLineBytes = 512;

struct Request {
  unsigned rpc = 0;
  unsigned transaction = 0;  ///< 0: none given
  std::vector<std::string> args;

  bool operator==(const Request&) const = default;
};

struct Reply {
  unsigned com_rc = 0;
  unsigned transaction = 0;
  unsigned rc = 0;
  std::vector<std::string> values;

  bool operator==(const Reply&) const = default;
};

/// The request's bytes, CR LF included; `transaction` 0 leaves the id out.
[[nodiscard]] std::string encode_request(unsigned rpc, unsigned transaction, std::span<const std::string> args,
                                         bool leading_lf = false);
/// The reply's bytes, CR LF included (the simulated instrument's side).
[[nodiscard]] std::string encode_reply(const Reply& reply);

struct ParsedReply {
  std::optional<Reply> reply;
  std::string problem;  ///< why `line` is not a reply; empty when it is
};
/// One line without its CR LF.
[[nodiscard]] ParsedReply parse_reply(std::string_view line);

struct ParsedRequest {
  std::optional<Request> request;
  std::string problem;
};
[[nodiscard]] ParsedRequest parse_request(std::string_view line);

// Values.
/// Fixed notation, up to 12 decimals, no exponent (instruments do not all read one).
[[nodiscard]] std::string encode_double(double value);
[[nodiscard]] std::string encode_integer(long long value);
/// "text"; GeoCOM has no escapes: a double quote or a control character in `text` is
/// replaced by '?'.
[[nodiscard]] std::string encode_string(std::string_view text);
/// Finite doubles only ("4.81789", "-1.5e-05").
[[nodiscard]] std::optional<double> parse_double(std::string_view text);
[[nodiscard]] std::optional<long long> parse_integer(std::string_view text);
/// The text between the double quotes.
[[nodiscard]] std::optional<std::string> parse_string(std::string_view text);

/// Bytes from the wire in, lines out: a line ends with CR LF (a bare LF is accepted);
/// empty lines (the LF before a request) are skipped; a line longer than kMaxLineBytes
/// is dropped up to its end and counted, so garbage cannot grow memory.
class LineAssembler {
 public:
  void feed(std::string_view bytes);
  [[nodiscard]] std::optional<std::string> next_line();
  /// Forgets a partial line and any complete ones not taken yet.
  void clear();
  [[nodiscard]] std::uint64_t overflows() const { return overflows_; }
  [[nodiscard]] bool has_partial() const { return !partial_.empty() || overflowing_; }

 private:
  std::string partial_;
  std::deque<std::string> lines_;
  bool overflowing_ = false;
  std::uint64_t overflows_ = 0;
};

}  // namespace gyrod::link::geocom
