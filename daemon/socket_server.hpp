#pragma once
// The socket server: one thread, one epoll loop, any number of clients (up to
// socket.max_clients). It takes PublishEvents from the processing thread through a
// lock-free handoff and fans each record out to the clients that want it; it turns
// client requests into replies (VERSION, WATCH, STATUS, RESULTS, EXPORT) or into
// Commands for the processing thread (START, STOP, ANNOTATE, READING, RECORD, SNAPSHOT).
//
// A client never holds anything up: sockets are non-blocking; every client has a
// bounded output buffer; a record that does not fit is dropped for that client and
// counted (a DROPPED record tells it how many, once it reads again), or the client is
// disconnected (socket.overflow = "disconnect"); a client that takes nothing for
// socket.stall_timeout_s is disconnected. Every resource a client can make gyrod spend
// is bounded: request lines (socket.max_line_bytes), requests per second
// (socket.max_requests_per_s, beyond it an ERROR), connections that do nothing
// (socket.idle_timeout_s) and annotations per result (kMaxAnnotationsPerResult);
// anything malformed gets an ERROR record. Peer credentials (SO_PEERCRED) are logged
// at connect.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "capture/unique_fd.hpp"
#include "config/config.hpp"
#include "daemon/daemon_stats.hpp"
#include "daemon/events.hpp"
#include "daemon/handoff.hpp"
#include "daemon/history_ring.hpp"
#include "daemon/json_writer.hpp"
#include "daemon/measurement_set.hpp"
#include "daemon/socket_listener.hpp"

namespace gyrod::daemon {

/// ANNOTATEs one result takes in all (each adds a META line of at most ~1.3 kB to its
/// journal file): the most a client can make a finished result's file grow.
inline constexpr std::int64_t kMaxAnnotationsPerResult = 100;

struct SocketServerSettings {
  config::SocketConfig socket;
  SiteInfo site;
  std::string source;                  ///< the source as STATUS names it
  std::string journal_directory = {};  ///< STATE/journal, for JOURNAL; empty: no journal
  /// Longest sleep of the event loop (stall checks; the watchdog sees the loop turn).
  std::chrono::milliseconds idle_timeout{500};
  /// Annotations each result already has (META lines in its journal file), by id.
  std::unordered_map<std::string, std::int64_t> annotations{};
};

class SocketServer {
 public:
  /// Binds the socket (throws as SocketListener does). `results` and `running` seed the
  /// server's view (from the journal); it follows the processing thread's events after.
  SocketServer(SocketServerSettings settings, Handoff<PublishEvent>& events, Handoff<Command>& commands,
               DaemonStats& stats, std::vector<SummaryRecord> results);
  ~SocketServer();
  SocketServer(const SocketServer&) = delete;
  SocketServer& operator=(const SocketServer&) = delete;

  /// The event loop; returns after request_stop(), once the remaining events are
  /// delivered and clients had up to `flush_timeout` to take their output.
  void run(std::chrono::milliseconds flush_timeout = std::chrono::milliseconds(1000));
  /// From any thread.
  void request_stop();

  [[nodiscard]] const std::string& path() const { return listener_.path(); }

 private:
  struct Client;

  void accept_clients();
  void read_from(Client& c);
  /// The request rate limit: true if `c` may send another request now.
  bool admit_request(Client& c, std::chrono::steady_clock::time_point now);
  void handle_line(Client& c, std::string_view line);
  void handle_annotate(Client& c, AnnotateRequest& body, const std::string& tag);
  /// Counts one more ANNOTATE or READING of `id`; false (and an ERROR sent) past the bound.
  bool count_annotation(Client& c, const std::string& id, std::string_view cls, const std::string& tag);
  void handle_events();
  void handle(const FrameEvent& e);
  void handle(const MeasurementStarted& e);
  void handle(const MeasurementEnded& e);
  void handle(const MeasurementAnnotated& e);
  void handle(const FitEventPublished& e);
  void handle(const DirectReply& e);
  void reply_status(Client& c, const std::string& tag);
  void reply_results(Client& c, const ResultsRequest& r, const std::string& tag);
  void reply_export(Client& c, const ExportRequest& r, const std::string& tag);
  // HISTORY and JOURNAL (socket_server_history.cpp).
  void reply_history(Client& c, const HistoryRequest& r, const std::string& tag);
  void reply_journal(Client& c, const JournalRequest& r, const std::string& tag);
  [[nodiscard]] static std::size_t buffer_capacity(const Client& c);
  void forward(Client& c, Command command);
  /// The running measurement's or a result's info, or nullptr.
  [[nodiscard]] const MeasurementInfo* find_info(std::string_view id) const;
  /// Why ANNOTATE (or READING) with `delta` cannot apply to `id`, or "".
  [[nodiscard]] std::string annotation_check(const std::string& id, const MeasurementMetadata& delta,
                                             std::string_view cls) const;
  /// As annotation_check for a READING; fills in the running measurement's id when none is given.
  [[nodiscard]] std::string reading_check(ReadingRequest& r) const;
  /// For TARGET: a gyro measurement, the running or latest one when none is given.
  [[nodiscard]] std::string target_check(TargetRequest& r) const;
  void reply_error(Client& c, std::string_view message, std::string_view tag);

  /// Queues a complete line for `c`, or drops it (counted) or marks `c` for disconnect.
  bool deliver(Client& c, std::string_view line);
  /// Queues a DROPPED notice if it fits with `room_for` more bytes.
  void notify_dropped(Client& c, std::size_t room_for);
  /// The line in writer_ to every watcher, and to `requester` with its tag (via `tagged`).
  void broadcast_to_watchers(std::string_view line, ClientId requester, std::string_view tagged);
  void flush(Client& c, std::chrono::steady_clock::time_point now);
  void update_interest(Client& c);
  void close_client(ClientId id, const char* reason);
  void reap(std::chrono::steady_clock::time_point now);
  [[nodiscard]] Client* find(ClientId id);

  SocketServerSettings settings_;
  Handoff<PublishEvent>& events_;
  Handoff<Command>& commands_;
  DaemonStats& stats_;
  SocketListener listener_;
  capture::UniqueFd epoll_;
  capture::UniqueFd stop_fd_;
  std::atomic<bool> stop_requested_{false};
  bool more_events_ = false;
  std::optional<std::chrono::steady_clock::time_point> accept_paused_until_;  ///< after EMFILE

  std::unordered_map<ClientId, std::unique_ptr<Client>> clients_;
  ClientId next_id_ = 16;  ///< ids below are the listener, the wakeup fds

  std::vector<SummaryRecord> results_;
  std::unordered_map<std::string, std::int64_t> annotations_;  ///< per result id, see kMaxAnnotationsPerResult
  std::optional<MeasurementInfo> running_;
  std::optional<FrameRecord> latest_;
  HistoryRing history_;  ///< the running (or last) measurement's positions
  std::optional<MeasurementInfo> history_of_;
  std::chrono::steady_clock::time_point started_;

  JsonWriter writer_;   ///< the record being fanned out
  JsonWriter scratch_;  ///< replies and notices, so writer_'s line survives
};

}  // namespace gyrod::daemon
