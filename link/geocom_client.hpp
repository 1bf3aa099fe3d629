#pragma once
// A GeoCOM client on one serial port: remote procedure calls with a reply timeout,
// retries, the instrument's return codes named, and the port's loss and return handled
// as the camera's are (docs/capture.md): the port is closed, then reopened by path with
// a backoff from 0.1 s doubling to 1 s, and verified with COM_NullProc before calls go
// out again. Every call ends: with a reply, or with a named fault (timeout, garbage,
// port lost, not connected, an error return code); nothing blocks longer than
// (retries + 1) x (timeout + busy wait), plus one timeout when the call reconnects first
// (COM_NullProc).
//
// Replies carry the transaction id of their request (1..7, cycling); a reply with
// another id is a late answer to an earlier request that timed out, dropped and counted
// as stale, as is anything already waiting on the port when a request goes out.
// One thread uses a client; its counters and state are that thread's.

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "capture/log.hpp"
#include "link/geocom_codec.hpp"
#include "link/serial_port.hpp"

namespace gyrod::link {

struct LinkSettings {
  std::string device;  ///< e.g. /dev/ttyUSB0, /dev/serial/by-id/..., /dev/rfcomm0
  int baud = 19200;
  std::chrono::milliseconds reply_timeout{1000};
  int retries = 2;  ///< further attempts after a timeout, garbage or a busy instrument
  std::chrono::milliseconds busy_wait{100};
  std::chrono::milliseconds reconnect_first{100};
  std::chrono::milliseconds reconnect_max{1000};
  capture::LogSink log;
};

enum class LinkState {
  closed,     ///< not opened yet
  opening,    ///< the port is absent, refused, or the instrument does not answer: retried
  connected,  ///< the instrument answers
  lost,       ///< the port hung up; reopened at the next due attempt
};
[[nodiscard]] const char* to_string(LinkState state);

enum class CallStatus {
  ok,                ///< a reply with GRC_OK or a warning code (`rc` says which)
  instrument_error,  ///< a reply with an error return code (`rc`)
  timeout,           ///< no reply within the timeout, on every attempt
  garbage,           ///< lines that are not GeoCOM replies, on every attempt
  port_lost,         ///< the port hung up during the call
  not_connected,     ///< no port: absent, refused or not answering (`fault` says which)
};
[[nodiscard]] const char* to_string(CallStatus status);

struct CallResult {
  CallStatus status = CallStatus::not_connected;
  unsigned rc = 0;      ///< the procedure's return code (ok, instrument_error)
  unsigned com_rc = 0;  ///< the instrument's communication layer's code
  std::vector<std::string> values;
  int attempts = 0;
  Clock::time_point sent_at{};     ///< the answered attempt's request
  Clock::time_point replied_at{};  ///< its reply
  std::string fault;               ///< the named fault; for ok: the warning, or empty

  [[nodiscard]] bool ok() const { return status == CallStatus::ok; }
};

struct CallOptions {
  std::chrono::milliseconds timeout{0};  ///< 0: the settings' reply_timeout
  int retries = -1;                      ///< -1: the settings'
};

struct LinkCounters {
  std::uint64_t calls = 0;
  std::uint64_t requests = 0;  ///< written, retries included
  std::uint64_t replies = 0;   ///< answered requests
  std::uint64_t timeouts = 0;  ///< requests without a reply in time
  std::uint64_t garbage = 0;   ///< lines that were not a reply
  std::uint64_t stale = 0;     ///< late replies and leftover bytes dropped
  std::uint64_t busy = 0;      ///< transient return codes (the call was retried)
  std::uint64_t warnings = 0;  ///< replies with a warning return code
  std::uint64_t instrument_errors = 0;
  std::uint64_t failed_calls = 0;  ///< calls that ended without a reply (timeout, garbage, lost, not connected)
  std::uint64_t port_losses = 0;
  std::uint64_t connects = 0;  ///< verified opens
  std::uint64_t open_failures = 0;
};

class GeocomClient {
 public:
  GeocomClient(SerialIo& io, LinkSettings settings);
  ~GeocomClient();
  GeocomClient(const GeocomClient&) = delete;
  GeocomClient& operator=(const GeocomClient&) = delete;

  /// Opens and verifies the port if it is not connected and an attempt is due; returns
  /// the state after. Never throws for a missing or refusing port (that is a state).
  LinkState connect_if_due();
  /// One remote procedure call. Connects first if due.
  CallResult call(unsigned rpc, std::span<const std::string> args = {}, CallOptions options = {});
  /// Closes the port (state closed); the next call reopens it.
  void disconnect();

  [[nodiscard]] LinkState state() const { return state_; }
  /// When connect_if_due() will next try (for a caller's sleep).
  [[nodiscard]] Clock::time_point next_connect_at() const { return next_connect_; }
  [[nodiscard]] const LinkCounters& counters() const { return counters_; }
  /// Why the link is not connected, or the latest fault of a call.
  [[nodiscard]] const std::string& last_problem() const { return last_problem_; }
  [[nodiscard]] const LinkSettings& settings() const { return settings_; }

 private:
  struct Exchange;
  Exchange exchange(unsigned rpc, std::span<const std::string> args, std::chrono::milliseconds timeout);
  void lose(const PortResult& result);
  void set_problem(std::string problem, capture::LogLevel level);
  void schedule_reconnect();

  SerialIo& io_;
  LinkSettings settings_;
  std::unique_ptr<SerialPort> port_;
  geocom::LineAssembler lines_;
  LinkState state_ = LinkState::closed;
  Clock::time_point next_connect_{};
  std::chrono::milliseconds backoff_;
  unsigned next_transaction_ = 1;
  bool resync_ = true;  ///< send the clearing LF before the next request
  LinkCounters counters_;
  std::string last_problem_;
  std::string logged_problem_;  ///< open failures are logged once per distinct reason
};

}  // namespace gyrod::link
