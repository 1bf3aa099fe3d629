#include "daemon/socket_server.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include "core/error.hpp"
#include "daemon/log.hpp"
#include "daemon/measurement_annotation.hpp"
#include "daemon/output_buffer.hpp"
#include "daemon/record_serializer.hpp"

namespace gyrod::daemon {

namespace {

constexpr std::uint64_t kListenerKey = 1;
constexpr std::uint64_t kEventsKey = 2;
constexpr std::uint64_t kStopKey = 3;
constexpr std::size_t kMaxEventsPerWake = 1024;     // bounded work per loop iteration
constexpr std::size_t kMaxReadPerWake = 64 * 1024;  // fairness between clients

using Clock = std::chrono::steady_clock;

void add_to_epoll(int epoll, int fd, std::uint32_t events, std::uint64_t key) {
  epoll_event ev{};
  ev.events = events;
  ev.data.u64 = key;
  if (::epoll_ctl(epoll, EPOLL_CTL_ADD, fd, &ev) != 0) throw SystemError("epoll_ctl(ADD)", errno);
}

}  // namespace

struct SocketServer::Client {
  Client(ClientId id_, capture::UniqueFd fd_, const ucred& peer_, std::size_t buffer_bytes, std::size_t max_line)
      : id(id_), fd(std::move(fd_)), peer(peer_), out(buffer_bytes) {
    in.reserve(max_line + 1);
  }

  ClientId id;
  capture::UniqueFd fd;
  ucred peer;
  OutputBuffer out;
  std::string in;
  bool discarding = false;  ///< skipping the rest of an over-long line
  bool read_closed = false;
  bool watching = false;
  std::int64_t decimate = 1;
  std::uint64_t frames_offered = 0;
  std::int64_t dropped_pending = 0;  ///< dropped since the last DROPPED notice
  std::int64_t dropped_total = 0;
  std::uint32_t interest = 0;
  std::optional<Clock::time_point> waiting_since;  ///< output pending and no progress since
  const char* close_reason = nullptr;              ///< set: close at the next reap
  Clock::time_point last_activity = Clock::now();  ///< a request came or output went out
  bool awaiting_recording = false;                 ///< its last request started a recording: it waits for the end
  // The request rate limit: a token bucket (socket.max_requests_per_s, bursts of twice that).
  double request_tokens = 0.0;
  Clock::time_point tokens_at = Clock::now();
  bool refusing = false;  ///< over the limit and told so: further requests are ignored until tokens return
  std::int64_t refused = 0;
};

SocketServer::SocketServer(SocketServerSettings settings, Handoff<PublishEvent>& events, Handoff<Command>& commands,
                           DaemonStats& stats, std::vector<SummaryRecord> results)
    : settings_(std::move(settings)),
      events_(events),
      commands_(commands),
      stats_(stats),
      listener_(settings_.socket),
      epoll_(::epoll_create1(EPOLL_CLOEXEC)),
      stop_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
      results_(std::move(results)),
      annotations_(settings_.annotations),
      started_(Clock::now()) {
  if (!epoll_) throw SystemError("epoll_create1", errno);
  if (!stop_fd_) throw SystemError("eventfd", errno);
  add_to_epoll(epoll_.get(), listener_.fd(), EPOLLIN, kListenerKey);
  add_to_epoll(epoll_.get(), events_.wake_fd(), EPOLLIN, kEventsKey);
  add_to_epoll(epoll_.get(), stop_fd_.get(), EPOLLIN, kStopKey);
}

SocketServer::~SocketServer() = default;

void SocketServer::request_stop() {
  stop_requested_ = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(stop_fd_.get(), &one, sizeof one);
}

std::size_t SocketServer::buffer_capacity(const Client& c) {
  return c.out.capacity();
}

SocketServer::Client* SocketServer::find(ClientId id) {
  const auto it = clients_.find(id);
  return it == clients_.end() ? nullptr : it->second.get();
}

void SocketServer::run(std::chrono::milliseconds flush_timeout) {
  constexpr int kMaxReady = 64;
  epoll_event ready[kMaxReady];
  while (!stop_requested_.load()) {
    const int n = ::epoll_wait(epoll_.get(), ready, kMaxReady,
                               more_events_ ? 0 : static_cast<int>(settings_.idle_timeout.count()));
    if (n < 0 && errno != EINTR) throw SystemError("epoll_wait", errno);
    const auto now = Clock::now();
    for (int i = 0; i < n; ++i) {
      const std::uint64_t key = ready[i].data.u64;
      if (key == kListenerKey) {
        accept_clients();
      } else if (key == kEventsKey) {
        events_.drain_wakeups();
        more_events_ = true;
      } else if (key == kStopKey) {
        // handled by the loop condition
      } else if (Client* c = find(key)) {
        if ((ready[i].events & (EPOLLERR | EPOLLHUP)) != 0 && (ready[i].events & EPOLLIN) == 0) {
          c->close_reason = "connection closed";
          continue;
        }
        if ((ready[i].events & EPOLLIN) != 0) read_from(*c);
        // Replies go out at once; otherwise only when the socket can take more.
        if ((ready[i].events & EPOLLIN) != 0 || (ready[i].events & EPOLLOUT) != 0) flush(*c, now);
      }
    }
    if (more_events_) handle_events();
    reap(Clock::now());
    stats_.socket_loops.fetch_add(1, std::memory_order_relaxed);
  }

  // Shutdown: deliver what the processing thread published last (e.g. the SUMMARY of
  // a measurement ended by the shutdown), then give clients a moment to take it.
  while (events_.size_approx() > 0) handle_events();
  const auto deadline = Clock::now() + flush_timeout;
  for (;;) {
    bool pending = false;
    for (auto& [id, c] : clients_) {
      flush(*c, Clock::now());
      pending = pending || (!c->out.empty() && c->close_reason == nullptr);
    }
    reap(Clock::now());
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (!pending || left <= 0) break;
    (void)::epoll_wait(epoll_.get(), ready, kMaxReady, static_cast<int>(std::min<long long>(left, 50)));
  }
  std::vector<ClientId> ids;
  for (const auto& [id, c] : clients_) ids.push_back(id);
  for (const ClientId id : ids) close_client(id, "gyrod is stopping");
}

void SocketServer::accept_clients() {
  for (;;) {
    capture::UniqueFd fd(::accept4(listener_.fd(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
    if (!fd) {
      if (errno == EAGAIN || errno == EINTR) return;
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
        // Out of descriptors or memory: the listener stays readable, so stop watching
        // it for a second instead of spinning on it.
        log::warning("cannot accept a client: %s; not accepting for 1 s", std::strerror(errno));
        ::epoll_ctl(epoll_.get(), EPOLL_CTL_DEL, listener_.fd(), nullptr);
        accept_paused_until_ = Clock::now() + std::chrono::seconds(1);
        return;
      }
      log::warning("accept: %s", std::strerror(errno));
      return;
    }
    ucred peer{};
    socklen_t length = sizeof peer;
    if (::getsockopt(fd.get(), SOL_SOCKET, SO_PEERCRED, &peer, &length) != 0)
      peer = ucred{-1, static_cast<uid_t>(-1), static_cast<gid_t>(-1)};
    if (clients_.size() >= static_cast<std::size_t>(settings_.socket.max_clients)) {
      scratch_.clear();
      write_error(scratch_, "too many clients (socket.max_clients = " + std::to_string(settings_.socket.max_clients) +
                                "); try again later");
      [[maybe_unused]] const ssize_t sent =
          ::send(fd.get(), scratch_.view().data(), scratch_.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      log::warning("refused a client (pid %d, uid %u): %d clients already connected", peer.pid, peer.uid,
                   settings_.socket.max_clients);
      continue;
    }
    const ClientId id = next_id_++;
    auto client = std::make_unique<Client>(id, std::move(fd), peer, settings_.socket.client_buffer_bytes,
                                           settings_.socket.max_line_bytes);
    client->interest = EPOLLIN | EPOLLRDHUP;
    client->request_tokens = 2.0 * settings_.socket.max_requests_per_s;
    add_to_epoll(epoll_.get(), client->fd.get(), client->interest, id);
    log::info("client %llu connected: pid %d, uid %u, gid %u", static_cast<unsigned long long>(id), peer.pid, peer.uid,
              peer.gid);
    Client& c = *client;
    clients_.emplace(id, std::move(client));
    stats_.clients.store(clients_.size(), std::memory_order_relaxed);
    scratch_.clear();
    write_version(scratch_);
    deliver(c, scratch_.view());
    flush(c, Clock::now());
  }
}

void SocketServer::read_from(Client& c) {
  char chunk[16384];
  std::size_t total = 0;
  while (total < kMaxReadPerWake && c.close_reason == nullptr) {
    const ssize_t n = ::recv(c.fd.get(), chunk, sizeof chunk, MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) return;
      c.close_reason = errno == ECONNRESET ? "connection reset by the client" : "read error";
      return;
    }
    if (n == 0) {
      // The client shut down its side; it may still read our replies.
      c.read_closed = true;
      if (!c.in.empty() && !c.discarding) handle_line(c, c.in);
      c.in.clear();
      update_interest(c);
      if (c.out.empty() && !c.watching) c.close_reason = "client closed the connection";
      return;
    }
    total += static_cast<std::size_t>(n);
    std::string_view data(chunk, static_cast<std::size_t>(n));
    while (!data.empty() && c.close_reason == nullptr) {
      const auto newline = data.find('\n');
      const std::string_view piece = data.substr(0, newline);
      if (!c.discarding) {
        if (c.in.size() + piece.size() > settings_.socket.max_line_bytes) {
          reply_error(c,
                      "request line longer than " + std::to_string(settings_.socket.max_line_bytes) +
                          " bytes (socket.max_line_bytes); it was ignored",
                      "");
          c.in.clear();
          c.discarding = true;
        } else {
          c.in.append(piece);
        }
      }
      if (newline == std::string_view::npos) break;
      data.remove_prefix(newline + 1);
      if (!c.discarding) {
        std::string_view line = c.in;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (!line.empty() && admit_request(c, Clock::now())) handle_line(c, line);
      }
      c.in.clear();
      c.discarding = false;
    }
  }
}

bool SocketServer::admit_request(Client& c, Clock::time_point now) {
  c.last_activity = now;
  const double rate = settings_.socket.max_requests_per_s;
  const double burst = std::max(1.0, 2.0 * rate);
  c.request_tokens =
      std::min(burst, c.request_tokens + rate * std::chrono::duration<double>(now - c.tokens_at).count());
  c.tokens_at = now;
  if (c.request_tokens >= 1.0) {
    c.request_tokens -= 1.0;
    c.refusing = false;
    return true;
  }
  // Over the limit: one ERROR per burst, not one per line (that would be output the
  // client makes gyrod write); the requests are ignored, counted and logged.
  ++c.refused;
  if (!c.refusing) {
    c.refusing = true;
    char text[200];
    std::snprintf(text, sizeof text,
                  "too many requests: at most %g per second (socket.max_requests_per_s); this one and any more "
                  "in the next second are ignored",
                  rate);
    reply_error(c, text, "");
    log::warning("client %llu (pid %d, uid %u) sends more than %g requests per second; %lld ignored so far",
                 static_cast<unsigned long long>(c.id), c.peer.pid, c.peer.uid, rate,
                 static_cast<long long>(c.refused));
  }
  return false;
}

void SocketServer::reply_error(Client& c, std::string_view message, std::string_view tag) {
  scratch_.clear();
  write_error(scratch_, message, tag);
  deliver(c, scratch_.view());
}

void SocketServer::handle_line(Client& c, std::string_view line) {
  auto parsed = parse_request(line);
  if (auto* error = std::get_if<RequestError>(&parsed)) {
    reply_error(c, error->message, error->tag);
    return;
  }
  auto& request = std::get<Request>(parsed);
  const std::string& tag = request.tag;
  c.awaiting_recording = false;
  std::visit(
      [&](auto& body) {
        using T = std::decay_t<decltype(body)>;
        if constexpr (std::is_same_v<T, VersionRequest>) {
          scratch_.clear();
          write_version(scratch_, tag);
          deliver(c, scratch_.view());
        } else if constexpr (std::is_same_v<T, WatchRequest>) {
          c.watching = body.enable.value_or(true);
          if (body.decimate) c.decimate = *body.decimate;
          c.frames_offered = 0;
          scratch_.clear();
          write_watch(scratch_, c.watching, c.decimate, tag);
          deliver(c, scratch_.view());
        } else if constexpr (std::is_same_v<T, StatusRequest>) {
          reply_status(c, tag);
        } else if constexpr (std::is_same_v<T, ResultsRequest>) {
          reply_results(c, body, tag);
        } else if constexpr (std::is_same_v<T, ExportRequest>) {
          reply_export(c, body, tag);
        } else if constexpr (std::is_same_v<T, HistoryRequest>) {
          reply_history(c, body, tag);
        } else if constexpr (std::is_same_v<T, JournalRequest>) {
          reply_journal(c, body, tag);
        } else if constexpr (std::is_same_v<T, AnnotateRequest>) {
          handle_annotate(c, body, tag);
        } else if constexpr (std::is_same_v<T, ReadingRequest>) {
          if (const std::string problem = reading_check(body); !problem.empty()) {
            reply_error(c, problem, tag);
            return;
          }
          if (!count_annotation(c, *body.id, "READING", tag)) return;
          forward(c, Command{c.id, tag, std::move(body)});
        } else if constexpr (std::is_same_v<T, TargetRequest>) {
          if (const std::string problem = target_check(body); !problem.empty()) {
            reply_error(c, problem, tag);
            return;
          }
          if (!count_annotation(c, *body.id, "TARGET", tag)) return;
          forward(c, Command{c.id, tag, std::move(body)});
        } else if constexpr (std::is_same_v<T, RecordRequest>) {
          c.awaiting_recording = body.enable;  // it waits for RECORDING "ended": not idle
          forward(c, Command{c.id, tag, std::move(body)});
        } else {
          forward(c, Command{c.id, tag, std::move(body)});
        }
      },
      request.body);
}

void SocketServer::handle_annotate(Client& c, AnnotateRequest& body, const std::string& tag) {
  if (const std::string problem = annotation_check(body.id, body.metadata, "ANNOTATE"); !problem.empty()) {
    reply_error(c, problem, tag);
    return;
  }
  if (!count_annotation(c, body.id, "ANNOTATE", tag)) return;
  forward(c, Command{c.id, tag, std::move(body)});
}

bool SocketServer::count_annotation(Client& c, const std::string& id, std::string_view cls, const std::string& tag) {
  // ANNOTATE and READING both append to a result's journal: one bound for both.
  std::int64_t& count = annotations_[id];
  if (count >= kMaxAnnotationsPerResult) {
    reply_error(c,
                std::string(cls) + ": " + id + " already has " + std::to_string(count) +
                    " annotations and readings, the most one result takes; its metadata is as RESULTS shows",
                tag);
    return false;
  }
  ++count;
  return true;
}

const MeasurementInfo* SocketServer::find_info(std::string_view id) const {
  if (running_ && running_->id.view() == id) return &*running_;
  for (const auto& r : results_) {
    if (r.info.id.view() == id) return &r.info;
  }
  return nullptr;
}

std::string SocketServer::annotation_check(const std::string& id, const MeasurementMetadata& delta,
                                           std::string_view cls) const {
  const MeasurementInfo* info = find_info(id);
  if (info == nullptr) return std::string(cls) + ": no measurement with id " + id + " (RESULTS lists them)";
  const std::string problem = annotation_problem(*info, delta);
  return problem.empty() ? problem : std::string(cls) + ": " + problem;
}

std::string SocketServer::reading_check(ReadingRequest& r) const {
  if (!r.id) {
    if (!running_) return "READING: no measurement is running; give the tracking result's \"id\"";
    r.id = std::string(running_->id.view());
  }
  const bool running = running_ && running_->id.view() == *r.id;
  if (!running && r.readings.empty() && !r.t_s) {
    return "READING: " + *r.id + " has ended: give the reading's \"t\" (s since its start), or import them";
  }
  MeasurementMetadata delta;
  delta.readings = r.readings;
  if (r.readings.empty() && r.t_s) delta.readings.push_back(CircleReading{*r.t_s, r.hz_gon});
  if (r.readings.empty() && !r.t_s) delta.readings.push_back(CircleReading{1e300, r.hz_gon});  // stamped later
  return annotation_check(*r.id, delta, "READING");
}

std::string SocketServer::target_check(TargetRequest& r) const {
  if (!r.id) {
    // The running gyro measurement, else the latest gyro result.
    if (running_ && running_->kind == MeasurementKind::gyro) {
      r.id = std::string(running_->id.view());
    } else {
      for (auto it = results_.rbegin(); it != results_.rend() && !r.id; ++it) {
        if (it->info.kind == MeasurementKind::gyro) r.id = std::string(it->info.id.view());
      }
    }
    if (!r.id) return "TARGET: no gyro measurement to attach z to; start one (gyroctl start gyro) or give its \"id\"";
  }
  const MeasurementInfo* info = find_info(*r.id);
  if (info == nullptr) return "TARGET: no measurement with id " + *r.id + " (RESULTS lists them)";
  if (info->kind != MeasurementKind::gyro) {
    return "TARGET: " + *r.id + " is a " + std::string(core::fit::to_string(info->kind)) +
           " measurement; z belongs to a gyro one";
  }
  return {};
}

void SocketServer::forward(Client& c, Command command) {
  const std::string tag = command.tag;
  if (!commands_.try_push(std::move(command))) {
    reply_error(c, "gyrod is busy with earlier requests; send it again in a moment", tag);
  }
}

void SocketServer::reply_status(Client& c, const std::string& tag) {
  StatusRecord s;
  s.source = settings_.source;
  s.source_state = to_string(stats_.source_state.load(std::memory_order_relaxed));
  s.fps = stats_.fps.load(std::memory_order_relaxed);
  s.frames = static_cast<std::int64_t>(stats_.frames.load(std::memory_order_relaxed));
  s.frames_lost = static_cast<std::int64_t>(stats_.frames_lost.load(std::memory_order_relaxed));
  s.dropped = static_cast<std::int64_t>(events_.refused());
  s.clients = static_cast<std::int64_t>(clients_.size());
  s.uptime_s = std::chrono::duration<double>(Clock::now() - started_).count();
  s.journal_ok = !stats_.journal_failed.load(std::memory_order_relaxed);
  s.recovered = static_cast<std::int64_t>(stats_.recovered.load(std::memory_order_relaxed));
  s.measurement = running_;
  s.latest = latest_;
  s.total_station = stats_.total_station.get();
  scratch_.clear();
  write_status(scratch_, s, tag);
  deliver(c, scratch_.view());
}

void SocketServer::reply_results(Client& c, const ResultsRequest& r, const std::string& tag) {
  std::size_t first = 0;
  if (r.last && static_cast<std::size_t>(*r.last) < results_.size()) {
    first = results_.size() - static_cast<std::size_t>(*r.last);
  }
  scratch_.clear();
  scratch_.begin_object();
  scratch_.field("class", "RESULTS");
  if (!tag.empty()) scratch_.field("tag", tag);
  scratch_.key("results").begin_array();
  std::size_t count = 0;
  for (std::size_t i = first; i < results_.size(); ++i) {
    if (r.id && results_[i].info.id.view() != *r.id) continue;
    scratch_.begin_object();
    write_summary_members(scratch_, results_[i]);
    scratch_.end_object();
    ++count;
  }
  scratch_.end_array();
  scratch_.end_object();
  scratch_.end_line();
  if (r.id && count == 0) {
    reply_error(c, "RESULTS: no result with id " + *r.id, tag);
    return;
  }
  if (scratch_.size() > c.out.capacity()) {
    reply_error(c,
                "RESULTS: the reply (" + std::to_string(scratch_.size()) +
                    " bytes) is larger than socket.client_buffer_bytes; ask for fewer with \"last\"",
                tag);
    return;
  }
  deliver(c, scratch_.view());
}

void SocketServer::reply_export(Client& c, const ExportRequest& r, const std::string& tag) {
  MeasurementSet set;
  try {
    set = build_measurement_set(results_, r.selection, settings_.site);
  } catch (const InputError& e) {
    reply_error(c, std::string("EXPORT: ") + e.what(), tag);
    return;
  }
  scratch_.clear();
  scratch_.begin_object();
  scratch_.field("class", "EXPORT");
  if (!tag.empty()) scratch_.field("tag", tag);
  scratch_.key("set");
  write_measurement_set(scratch_, set);
  scratch_.key("sources").begin_object();
  for (const auto& [role, id] : set.sources) scratch_.field(role, id);
  scratch_.end_object();
  scratch_.key("missing").begin_array();
  for (const auto& name : set.missing) scratch_.value(name);
  scratch_.end_array();
  write_export_notes(scratch_, set);
  scratch_.end_object();
  scratch_.end_line();
  deliver(c, scratch_.view());
}

void SocketServer::handle_events() {
  PublishEvent event;
  std::size_t handled = 0;
  while (handled < kMaxEventsPerWake && events_.try_pop(event)) {
    std::visit([this](const auto& e) { handle(e); }, event);
    ++handled;
  }
  more_events_ = handled == kMaxEventsPerWake;
  const auto now = Clock::now();
  for (auto& [id, c] : clients_) {
    if (!c->out.empty()) flush(*c, now);
  }
}

void SocketServer::handle(const FrameEvent& e) {
  latest_ = e.frame;
  if (e.frame.t_s && e.frame.position_incr) history_.add(*e.frame.t_s, *e.frame.position_incr);
  writer_.clear();
  write_frame(writer_, e.frame);
  for (auto& [id, c] : clients_) {
    if (!c->watching || c->close_reason != nullptr) continue;
    if (c->frames_offered++ % static_cast<std::uint64_t>(c->decimate) == 0) deliver(*c, writer_.view());
  }
}

void SocketServer::broadcast_to_watchers(std::string_view line, ClientId requester, std::string_view tagged) {
  for (auto& [id, c] : clients_) {
    if (id == requester) {
      deliver(*c, tagged.empty() ? line : tagged);
    } else if (c->watching) {
      deliver(*c, line);
    }
  }
}

void SocketServer::handle(const MeasurementStarted& e) {
  running_ = e.info;
  latest_.reset();
  history_.clear();
  history_of_ = e.info;
  writer_.clear();
  write_measurement_event(writer_, "started", e.info);
  scratch_.clear();
  if (!e.tag.empty()) write_measurement_event(scratch_, "started", e.info, e.tag);
  broadcast_to_watchers(writer_.view(), e.requester, scratch_.view());
}

void SocketServer::handle(const MeasurementEnded& e) {
  running_.reset();
  results_.push_back(e.summary);
  writer_.clear();
  write_summary(writer_, e.summary);
  scratch_.clear();
  if (!e.tag.empty()) write_summary(scratch_, e.summary, e.tag);
  broadcast_to_watchers(writer_.view(), e.requester, scratch_.view());
}

void SocketServer::handle(const MeasurementAnnotated& e) {
  MeasurementInfo* info = nullptr;
  if (running_ && running_->id == e.id) info = &*running_;
  for (auto& r : results_) {
    if (r.info.id == e.id) info = &r.info;
  }
  if (info == nullptr) return;
  annotate(*info, e.metadata);
  writer_.clear();
  write_measurement_event(writer_, "annotated", *info);
  scratch_.clear();
  if (!e.tag.empty()) write_measurement_event(scratch_, "annotated", *info, e.tag);
  broadcast_to_watchers(writer_.view(), e.requester, scratch_.view());
}

void SocketServer::handle(const FitEventPublished& e) {
  writer_.clear();
  write_fit_event(writer_, e.event);
  broadcast_to_watchers(writer_.view(), 0, {});
}

void SocketServer::handle(const DirectReply& e) {
  if (Client* c = find(e.client)) deliver(*c, e.line);
}

void SocketServer::notify_dropped(Client& c, std::size_t room_for) {
  if (c.dropped_pending == 0) return;
  char text[64];
  const int n = std::snprintf(text, sizeof text, "{\"class\":\"DROPPED\",\"records\":%lld}\n",
                              static_cast<long long>(c.dropped_pending));
  if (n > 0 && c.out.free() >= static_cast<std::size_t>(n) + room_for &&
      c.out.append(std::string_view(text, static_cast<std::size_t>(n)))) {
    c.dropped_pending = 0;
  }
}

bool SocketServer::deliver(Client& c, std::string_view line) {
  if (c.close_reason != nullptr) return false;
  // Tell the client what it missed before the next record, if both fit now.
  notify_dropped(c, line.size());
  if (c.dropped_pending == 0 && c.out.append(line)) return true;
  // Full: hand what we have to the kernel first (a burst of events fills the buffer
  // before the loop gets to flush it), then try again.
  flush(c, Clock::now());
  if (c.close_reason != nullptr) return false;
  notify_dropped(c, line.size());
  if (c.dropped_pending == 0 && c.out.append(line)) return true;
  if (settings_.socket.overflow == config::SocketConfig::Overflow::disconnect) {
    c.close_reason = "too slow: output buffer full (socket.overflow = \"disconnect\")";
    return false;
  }
  ++c.dropped_pending;
  ++c.dropped_total;
  return false;
}

void SocketServer::flush(Client& c, Clock::time_point now) {
  if (c.close_reason != nullptr && c.out.empty()) return;
  bool progress = false;
  while (!c.out.empty()) {
    const std::string_view pending = c.out.pending();
    const ssize_t n = ::send(c.fd.get(), pending.data(), pending.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      c.out.consume(static_cast<std::size_t>(n));
      progress = true;
      c.last_activity = now;
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) break;
    c.close_reason = "write failed (client gone)";
    c.out.consume(c.out.size());
    return;
  }
  if (progress && c.dropped_pending > 0) {
    // The client reads again: tell it now what it missed, not only with the next record.
    notify_dropped(c, 0);
    if (!c.out.empty()) {
      flush(c, now);
      return;
    }
  }
  if (c.out.empty()) {
    c.waiting_since.reset();
    if (c.read_closed && !c.watching && c.close_reason == nullptr) c.close_reason = "client closed the connection";
  } else if (progress || !c.waiting_since) {
    c.waiting_since = now;
  }
  update_interest(c);
}

void SocketServer::update_interest(Client& c) {
  std::uint32_t wanted = c.read_closed ? 0u : (EPOLLIN | EPOLLRDHUP);
  if (!c.out.empty()) wanted |= EPOLLOUT;
  if (wanted == c.interest) return;
  epoll_event ev{};
  ev.events = wanted;
  ev.data.u64 = c.id;
  if (::epoll_ctl(epoll_.get(), EPOLL_CTL_MOD, c.fd.get(), &ev) == 0) c.interest = wanted;
}

void SocketServer::reap(Clock::time_point now) {
  if (accept_paused_until_ && now >= *accept_paused_until_) {
    accept_paused_until_.reset();
    add_to_epoll(epoll_.get(), listener_.fd(), EPOLLIN, kListenerKey);
  }
  const auto stall = std::chrono::duration<double>(settings_.socket.stall_timeout_s);
  const auto idle = std::chrono::duration<double>(settings_.socket.idle_timeout_s);
  std::vector<std::pair<ClientId, const char*>> closing;
  for (auto& [id, c] : clients_) {
    if (c->close_reason == nullptr && c->waiting_since && now - *c->waiting_since > stall) {
      c->close_reason = "stalled: took no output for socket.stall_timeout_s";
    }
    // A connection that does nothing must not hold a client slot for ever.
    if (c->close_reason == nullptr && idle.count() > 0 && !c->watching && !c->awaiting_recording && c->out.empty() &&
        now - c->last_activity > idle) {
      char text[160];
      std::snprintf(text, sizeof text,
                    "idle for %g s (socket.idle_timeout_s): disconnected; connect again when you need gyrod",
                    settings_.socket.idle_timeout_s);
      reply_error(*c, text, "");
      flush(*c, now);
      c->close_reason = "idle for socket.idle_timeout_s";
    }
    if (c->close_reason != nullptr) closing.emplace_back(id, c->close_reason);
  }
  for (const auto& [id, reason] : closing) close_client(id, reason);
}

void SocketServer::close_client(ClientId id, const char* reason) {
  const auto it = clients_.find(id);
  if (it == clients_.end()) return;
  Client& c = *it->second;
  ::epoll_ctl(epoll_.get(), EPOLL_CTL_DEL, c.fd.get(), nullptr);
  log::info("client %llu (pid %d, uid %u) disconnected: %s; %lld records dropped for it",
            static_cast<unsigned long long>(id), c.peer.pid, c.peer.uid, reason,
            static_cast<long long>(c.dropped_total));
  clients_.erase(it);
  stats_.clients.store(clients_.size(), std::memory_order_relaxed);
}

}  // namespace gyrod::daemon
