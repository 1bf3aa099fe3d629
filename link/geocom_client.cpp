#include "link/geocom_client.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <thread>

#include "core/error.hpp"
#include "link/geocom_return_codes.hpp"
#include "link/geocom_rpc.hpp"

namespace gyrod::link {

namespace {

using capture::LogLevel;

std::string rpc_label(unsigned rpc) {
  const std::string_view name = geocom::rpc::name(rpc);
  return std::string(name) + " (" + std::to_string(rpc) + ")";
}

/// A line from the wire, fit for a message: at most 40 characters, others as \xHH.
std::string excerpt(std::string_view line) {
  std::string out;
  for (std::size_t i = 0; i < line.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c >= 0x20 && c <= 0x7e && c != '"' && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  if (line.size() > 40) out += "...";
  return out;
}

std::string seconds_text(std::chrono::milliseconds ms) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", static_cast<double>(ms.count()) / 1000.0);
  return text;
}

std::string describe_loss(const PortResult& r) {
  if (r.error_number != 0) return std::string(r.what) + ": " + std::strerror(r.error_number);
  return r.what;
}

/// What to tell an admin about an open that failed, with the fix.
std::string open_problem(const std::string& device, int baud, const std::exception& e) {
  const auto* system = dynamic_cast<const SystemError*>(&e);
  const int error = system != nullptr ? system->error_number() : 0;
  std::string text = e.what();
  if (error != 0) text += std::string(": ") + std::strerror(error);
  switch (error) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
      return text + " (not plugged in or not paired: waiting for " + device + ")";
    case EACCES:
    case EPERM:
      return text + " (gyrod's user needs the port's group, usually dialout: usermod -aG dialout gyrod)";
    case EBUSY:
      return text + " (another program has the port: ModemManager, gpsd, a terminal? docs/total-station.md)";
    default:
      return text + " (" + std::to_string(baud) + " baud)";
  }
}

}  // namespace

const char* to_string(LinkState state) {
  switch (state) {
    case LinkState::closed:
      return "closed";
    case LinkState::opening:
      return "opening";
    case LinkState::connected:
      return "connected";
    case LinkState::lost:
      return "lost";
  }
  return "?";
}

const char* to_string(CallStatus status) {
  switch (status) {
    case CallStatus::ok:
      return "ok";
    case CallStatus::instrument_error:
      return "instrument-error";
    case CallStatus::timeout:
      return "timeout";
    case CallStatus::garbage:
      return "garbage";
    case CallStatus::port_lost:
      return "port-lost";
    case CallStatus::not_connected:
      return "not-connected";
  }
  return "?";
}

struct GeocomClient::Exchange {
  CallStatus status = CallStatus::timeout;  ///< ok here: a reply came (any rc)
  geocom::Reply reply;
  std::string problem;
  Clock::time_point sent_at{};
  Clock::time_point replied_at{};
};

GeocomClient::GeocomClient(SerialIo& io, LinkSettings settings)
    : io_(io), settings_(std::move(settings)), backoff_(settings_.reconnect_first) {
  if (settings_.device.empty()) throw InputError("total_station.device: empty; give the port, e.g. /dev/ttyUSB0");
  if (!termios_speed(settings_.baud)) {
    throw InputError("total_station.baud: " + std::to_string(settings_.baud) + " is not a serial baud rate");
  }
}

GeocomClient::~GeocomClient() = default;

void GeocomClient::set_problem(std::string problem, LogLevel level) {
  last_problem_ = std::move(problem);
  if (last_problem_ != logged_problem_) {
    capture::logf(settings_.log, level, "total station: %s", last_problem_.c_str());
    logged_problem_ = last_problem_;
  }
}

void GeocomClient::schedule_reconnect() {
  next_connect_ = Clock::now() + backoff_;
  backoff_ = std::min(backoff_ * 2, settings_.reconnect_max);
}

void GeocomClient::lose(const PortResult& result) {
  port_.reset();
  lines_.clear();
  state_ = LinkState::lost;
  ++counters_.port_losses;
  backoff_ = settings_.reconnect_first;
  schedule_reconnect();
  set_problem("lost " + settings_.device + " (" + describe_loss(result) + "); reopening", LogLevel::warning);
}

void GeocomClient::disconnect() {
  port_.reset();
  lines_.clear();
  state_ = LinkState::closed;
  next_connect_ = {};
  backoff_ = settings_.reconnect_first;
}

LinkState GeocomClient::connect_if_due() {
  if (state_ == LinkState::connected) return state_;
  if (Clock::now() < next_connect_) return state_;
  const LinkState before = state_;
  try {
    port_ = std::make_unique<SerialPort>(io_, settings_.device, settings_.baud);
  } catch (const std::exception& e) {
    port_.reset();
    ++counters_.open_failures;
    if (state_ != LinkState::lost) state_ = LinkState::opening;
    schedule_reconnect();
    set_problem(open_problem(settings_.device, settings_.baud, e), LogLevel::warning);
    return state_;
  }
  // The LF clears whatever the instrument's receiver holds; COM_NullProc proves that a
  // GeoCOM instrument answers at this baud rate.
  lines_.clear();
  resync_ = true;
  const Exchange x = exchange(geocom::rpc::kComNullProc, {}, settings_.reply_timeout);
  if (x.status == CallStatus::port_lost) return state_;  // exchange() called lose()
  if (x.status != CallStatus::ok || x.reply.com_rc != 0) {
    port_.reset();
    ++counters_.open_failures;
    if (state_ != LinkState::lost) state_ = LinkState::opening;
    schedule_reconnect();
    const std::string why = x.status == CallStatus::timeout
                                ? "no answer to COM_NullProc within " + seconds_text(settings_.reply_timeout)
                            : x.status == CallStatus::garbage ? "an answer that is not GeoCOM (" + x.problem + ")"
                                                              : "COM_NullProc failed: " + x.problem;
    set_problem(settings_.device + " opened, but " + why + ": is the instrument on, its interface set to GeoCOM at " +
                    std::to_string(settings_.baud) + " baud?",
                LogLevel::warning);
    return state_;
  }
  state_ = LinkState::connected;
  backoff_ = settings_.reconnect_first;
  ++counters_.connects;
  last_problem_.clear();
  logged_problem_.clear();
  capture::logf(settings_.log, LogLevel::notice, "total station: %s %s at %d baud", settings_.device.c_str(),
                before == LinkState::lost ? "back" : "connected", settings_.baud);
  return state_;
}

GeocomClient::Exchange GeocomClient::exchange(unsigned rpc, std::span<const std::string> args,
                                              std::chrono::milliseconds timeout) {
  Exchange x;
  // A late reply to an earlier request (or noise) must not be taken for this one's.
  const PortResult drained = port_->discard_input();
  if (drained.status == PortStatus::lost) {
    lose(drained);
    x.status = CallStatus::port_lost;
    x.problem = describe_loss(drained);
    return x;
  }
  if (drained.bytes > 0 || lines_.has_partial()) ++counters_.stale;
  lines_.clear();
  const unsigned transaction = next_transaction_;
  next_transaction_ = next_transaction_ % 7 + 1;
  const std::string request = geocom::encode_request(rpc, transaction, args, resync_);
  x.sent_at = Clock::now();
  const Deadline deadline = x.sent_at + timeout;
  ++counters_.requests;
  const PortResult written = port_->write_all(request, deadline);
  if (written.status == PortStatus::lost) {
    lose(written);
    x.status = CallStatus::port_lost;
    x.problem = describe_loss(written);
    return x;
  }
  if (written.status == PortStatus::timeout) {
    ++counters_.timeouts;
    resync_ = true;
    x.status = CallStatus::timeout;
    x.problem = "the request could not be sent within " + seconds_text(timeout);
    return x;
  }
  char buffer[256];
  const std::uint64_t overflows_before = lines_.overflows();
  for (;;) {
    while (auto line = lines_.next_line()) {
      geocom::ParsedReply parsed = geocom::parse_reply(*line);
      if (!parsed.reply) {
        ++counters_.garbage;
        resync_ = true;
        x.status = CallStatus::garbage;
        x.problem = "a line that is not a GeoCOM reply (" + parsed.problem + "): \"" + excerpt(*line) + "\"";
        return x;
      }
      if (parsed.reply->transaction != transaction && parsed.reply->transaction != 0) {
        ++counters_.stale;  // the answer to a request that timed out
        continue;
      }
      x.replied_at = Clock::now();
      ++counters_.replies;
      resync_ = false;
      x.status = CallStatus::ok;
      x.reply = std::move(*parsed.reply);
      return x;
    }
    const PortResult got = port_->read_some(buffer, sizeof buffer, deadline);
    if (got.status == PortStatus::lost) {
      lose(got);
      x.status = CallStatus::port_lost;
      x.problem = describe_loss(got);
      return x;
    }
    if (got.status == PortStatus::timeout) {
      resync_ = true;
      if (lines_.has_partial() || lines_.overflows() > overflows_before) {
        ++counters_.garbage;
        x.status = CallStatus::garbage;
        x.problem = "an unterminated or over-long line instead of a reply";
      } else {
        ++counters_.timeouts;
        x.status = CallStatus::timeout;
        x.problem = "no reply within " + seconds_text(timeout);
      }
      return x;
    }
    lines_.feed(std::string_view(buffer, got.bytes));
  }
}

CallResult GeocomClient::call(unsigned rpc, std::span<const std::string> args, CallOptions options) {
  ++counters_.calls;
  CallResult result;
  const auto timeout = options.timeout.count() > 0 ? options.timeout : settings_.reply_timeout;
  const int retries = options.retries >= 0 ? options.retries : settings_.retries;
  if (connect_if_due() != LinkState::connected) {
    ++counters_.failed_calls;
    result.status = CallStatus::not_connected;
    result.fault = "not connected: " + last_problem_;
    return result;
  }
  std::string problem;
  for (int attempt = 0; attempt <= retries; ++attempt) {
    ++result.attempts;
    Exchange x = exchange(rpc, args, timeout);
    result.sent_at = x.sent_at;
    if (x.status == CallStatus::port_lost) {
      result.status = CallStatus::port_lost;
      problem = "port lost during " + rpc_label(rpc) + ": " + x.problem;
      break;
    }
    if (x.status != CallStatus::ok) {
      result.status = x.status;
      problem = std::string(to_string(x.status)) + ": " + x.problem + " to " + rpc_label(rpc);
      continue;
    }
    result.replied_at = x.replied_at;
    result.com_rc = x.reply.com_rc;
    result.rc = x.reply.rc;
    // The communication layer's code comes first: with it nonzero the procedure did not run.
    const unsigned code = x.reply.com_rc != 0 ? x.reply.com_rc : x.reply.rc;
    switch (geocom::classify_return_code(code)) {
      case geocom::CodeClass::ok:
        result.status = CallStatus::ok;
        result.values = std::move(x.reply.values);
        return result;
      case geocom::CodeClass::warning:
        ++counters_.warnings;
        result.status = CallStatus::ok;
        result.values = std::move(x.reply.values);
        result.fault = geocom::describe_return_code(code);
        return result;
      case geocom::CodeClass::transient:
        ++counters_.busy;
        result.status = CallStatus::instrument_error;
        problem = rpc_label(rpc) + ": " + geocom::describe_return_code(code);
        if (attempt < retries) std::this_thread::sleep_for(settings_.busy_wait);
        continue;
      case geocom::CodeClass::error:
        ++counters_.instrument_errors;
        result.status = CallStatus::instrument_error;
        result.fault = rpc_label(rpc) + ": " + geocom::describe_return_code(code);
        last_problem_ = result.fault;
        return result;
    }
  }
  if (result.status == CallStatus::instrument_error) {
    ++counters_.instrument_errors;  // still busy after every retry
  } else {
    ++counters_.failed_calls;
  }
  result.fault = problem + (result.attempts > 1 ? " (" + std::to_string(result.attempts) + " attempts)" : "");
  last_problem_ = result.fault;
  return result;
}

}  // namespace gyrod::link
