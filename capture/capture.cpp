#include "capture/capture.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <time.h>
#include <unistd.h>

#include "capture/monotonic_clock.hpp"
#include "capture/payload_check.hpp"
#include "capture/thread_name.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

namespace {

constexpr std::size_t kMaxBuffers = 32;
constexpr std::size_t kMaxRetiredSets = 2;
constexpr auto kWakeInterval = std::chrono::milliseconds(500);  // idle consumer wake-ups
constexpr auto kPopSlice = std::chrono::milliseconds(200);      // see FrameQueue's clock caveat
constexpr auto kSummaryInterval = std::chrono::seconds(10);
constexpr auto kPollBackoffInitial = std::chrono::milliseconds(10);  // poll itself fails (not EINTR) ...
constexpr auto kPollBackoffMax = std::chrono::milliseconds(500);     // ... doubling up to this: never a spin

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

std::string_view to_string(CaptureState state) {
  switch (state) {
    case CaptureState::opening:
      return "opening";
    case CaptureState::streaming:
      return "streaming";
    case CaptureState::stalled:
      return "stalled";
    case CaptureState::device_lost:
      return "device_lost";
    case CaptureState::reopening:
      return "reopening";
    case CaptureState::ended:
      return "ended";
    case CaptureState::stopped:
      return "stopped";
    case CaptureState::failed:
      return "failed";
  }
  return "?";
}

nlohmann::json to_json(const CaptureInfo& info) {
  nlohmann::json j;
  j["source"] = info.source;
  j["backend"] = info.backend;
  j["camera"] = {{"path", info.camera.path},
                 {"driver", info.camera.driver},
                 {"card", info.camera.card},
                 {"bus_info", info.camera.bus_info},
                 {"driver_version", info.camera.version}};
  const auto& f = info.granted.format;
  j["format"] = {{"pixelformat", fourcc_string(f.fourcc)},
                 {"width", f.width_px},
                 {"height", f.height_px},
                 {"bytes_per_line", f.bytes_per_line},
                 {"size_image", f.size_image},
                 {"fps", info.granted.fps},
                 {"buffers", info.buffers},
                 {"driver_timestamps", info.driver_timestamps},
                 {"timestamp_source", to_string(info.timestamp_source)}};
  auto controls = nlohmann::json::array();
  for (const auto& c : info.controls.controls) {
    nlohmann::json x = {{"id", c.id}, {"name", c.name}, {"present", c.present}};
    if (c.before) x["before"] = *c.before;
    if (c.requested) x["requested"] = *c.requested;
    if (c.after) x["after"] = *c.after;
    if (c.error != 0) x["error"] = std::strerror(c.error);
    controls.push_back(std::move(x));
  }
  j["controls"] = std::move(controls);
  j["control_problems"] = info.controls.problems;
  return j;
}

// ---- Capture ------------------------------------------------------------------------------

Capture::Capture(std::unique_ptr<DeviceIo> io, CaptureSettings settings)
    : lease_(std::make_shared<BufferLease>(std::move(io), 4 * kMaxBuffers, kMaxBuffers + 2)),
      io_(lease_->io()),
      settings_(std::move(settings)),
      // Every buffer of the session and of the retired ones still unread, one wake, the end.
      tickets_((kMaxRetiredSets + 1) * kMaxBuffers + 2),
      tracker_(settings_.keep_sequence_numbers) {
  validate(settings_.camera);
  info_.source = settings_.source;
  info_.backend = io_.describe();
  thread_ = std::thread([this] {
    name_this_thread("gyrod-capture", settings_.log);
    run();
  });
}

Capture::~Capture() {
  stop();
}

void Capture::stop() {
  if (!thread_.joinable()) return;
  stop_requested_.store(true);
  lease_->wake();
  thread_.join();
  lease_->close();
}

CaptureCounters Capture::counters() const {
  CaptureCounters c;
  c.delivered = delivered_.load();
  c.sequence_gaps = gaps_.load();
  c.errors = errors_.load();
  c.corrupt = corrupt_capture_.load() + corrupt_decode_.load();
  c.queue_drops = queue_drops_.load();
  c.timestamp_jumps = timestamp_jumps_.load();
  c.lost = c.sequence_gaps + c.errors + c.corrupt + c.queue_drops + c.timestamp_jumps;
  c.stray_buffers = stray_.load();
  c.stalls = stalls_.load();
  c.device_losses = losses_.load();
  c.reopens = reopens_.load();
  return c;
}

CaptureInfo Capture::info() const {
  const std::lock_guard lock(info_mutex_);
  return info_;
}

double Capture::thread_cpu_s() const {
  clockid_t id{};
  if (!thread_.joinable() || pthread_getcpuclockid(const_cast<std::thread&>(thread_).native_handle(), &id) != 0) {
    return 0.0;
  }
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void Capture::set_state(CaptureState state, const std::string& reason) {
  const CaptureState previous = state_.exchange(state);
  if (previous == state) return;
  const LogLevel level =
      state == CaptureState::streaming || state == CaptureState::ended ? LogLevel::notice
      : state == CaptureState::opening || state == CaptureState::reopening || state == CaptureState::stopped
          ? LogLevel::info
          : LogLevel::warning;
  logf(settings_.log, level, "capture %s: %s -> %s: %s", settings_.device_path.c_str(),
       std::string(to_string(previous)).c_str(), std::string(to_string(state)).c_str(), reason.c_str());
  if (settings_.on_state) settings_.on_state(state, reason);
}

void Capture::open_session(bool reopen) {
  auto camera = std::make_unique<V4l2Camera>(io_, settings_.device_path, settings_.log);
  if (reopen) set_state(CaptureState::reopening, "the device is back; configuring it again");
  const GrantedFormat granted = camera->negotiate(settings_.camera);
  const ControlReport controls = camera->lock_controls(settings_.camera.controls);
  for (const auto& p : controls.problems) logf(settings_.log, LogLevel::warning, "camera controls: %s", p.c_str());
  camera->start_streaming(settings_.camera.buffer_count, kMaxBuffers, ++generation_);
  const auto count = static_cast<std::uint32_t>(camera->buffers().size());  // <= kMaxBuffers: the queue's size
  in_driver_.assign(count, true);
  in_driver_count_ = static_cast<int>(count);
  format_ = granted.format;
  tracker_.new_session();
  timestamps_.new_session();
  timestamp_fallback_logged_ = false;
  {
    const std::lock_guard lock(info_mutex_);
    info_.camera = camera->identity();
    info_.granted = granted;
    info_.controls = controls;
    info_.buffers = count;
    info_.valid = true;
  }
  camera_ = std::move(camera);
  last_frame_at_ = Clock::now();
  if (reopen) ++reopens_;
  set_state(CaptureState::streaming, reopen ? "reopened; format and controls applied again" : "streaming");
}

void Capture::lose_session(const std::string& reason) {
  if (!camera_) return;
  camera_->stop_streaming();
  auto buffers = camera_->take_buffers();
  camera_.reset();  // closes the fd; frames still held keep their mappings
  if (buffers && buffers->outstanding() > 0) lease_->retired().push_back(std::move(buffers));
  in_driver_.clear();
  in_driver_count_ = 0;
  ++losses_;
  set_state(CaptureState::device_lost, reason);
}

void Capture::requeue(std::uint32_t index) {
  if (!camera_ || ended_) return;
  const int e = camera_->queue(index);
  if (e == 0) {
    if (in_driver_count_ == 0) last_frame_at_ = Clock::now();  // the driver could not deliver until now
    in_driver_[index] = true;
    ++in_driver_count_;
    return;
  }
  lose_session(std::string("VIDIOC_QBUF failed: ") + std::strerror(e));
}

void Capture::drain_returns() {
  BufferLease::Return r;
  auto& retired = lease_->retired();
  while (lease_->take_return(r)) {
    if (camera_ && r.generation == generation_) {
      camera_->buffers().give_back(r.index);
      requeue(r.index);
      continue;
    }
    for (auto it = retired.begin(); it != retired.end(); ++it) {
      if ((*it)->generation() == r.generation) {
        (*it)->give_back(r.index);
        if ((*it)->outstanding() == 0) retired.erase(it);  // unmaps
        break;
      }
    }
  }
}

void Capture::end_of_stream() {
  ended_ = true;
  set_state(CaptureState::ended, "the source has no more frames");  // before the consumer can see the end
  Ticket end;
  end.kind = Ticket::Kind::end;
  while (!stop_requested_.load() && !tickets_.push(end, std::chrono::milliseconds(100))) drain_returns();
}

void Capture::handle_buffer(const v4l2_buffer& buffer) {
  MappedBuffers& buffers = camera_->buffers();
  const std::uint32_t index = buffer.index;
  if (index >= buffers.size() || !in_driver_[index]) {
    ++stray_;
    if (stray_logged_++ < 5) {
      logf(settings_.log, LogLevel::warning, "capture %s: the driver returned buffer %u, which was not queued; ignored",
           settings_.device_path.c_str(), index);
    }
    return;
  }
  in_driver_[index] = false;
  --in_driver_count_;
  if ((buffer.flags & V4L2_BUF_FLAG_LAST) != 0) {
    end_of_stream();
    return;
  }
  const bool driver_clock = (buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  // The timestamp is checked before anything uses it (timestamp_guard.hpp): converted
  // only if it is in range, and a jump is dropped as a gap, never an overflow.
  std::int64_t raw_us = monotonic_now_us();
  bool convertible = true;
  if (driver_clock) {
    const auto sec = static_cast<std::int64_t>(buffer.timestamp.tv_sec);
    const auto usec = static_cast<std::int64_t>(buffer.timestamp.tv_usec);
    constexpr std::int64_t kMaxSec = kMaxTimestampUs / 1000000;
    convertible = sec >= -kMaxSec && sec <= kMaxSec && usec > -1000000 && usec < 1000000;
    raw_us = convertible ? sec * 1000000 + usec : 0;
  }
  const TimestampGuard::Step checked = timestamps_.next(raw_us, convertible);
  const std::int64_t t_us = checked.t_us;
  if (!driver_clock && !timestamp_fallback_logged_) {
    timestamp_fallback_logged_ = true;
    logf(settings_.log, LogLevel::warning,
         "capture %s: the driver's timestamps are not MONOTONIC (flags 0x%x): using the dequeue time, which "
         "includes the transfer delay",
         settings_.device_path.c_str(), buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK);
    const std::lock_guard lock(info_mutex_);
    info_.driver_timestamps = false;
  }
  const TimestampSource source = driver_clock ? timestamp_source(buffer.flags) : TimestampSource::dequeue_time;
  if (source != last_timestamp_source_) {  // rare: once per session, or a driver that changes its mind
    logf(settings_.log, LogLevel::info, "capture %s: timestamps mark the %s", settings_.device_path.c_str(),
         std::string(to_string(source)).c_str());
    last_timestamp_source_ = source;
    const std::lock_guard lock(info_mutex_);
    info_.timestamp_source = source;
  }
  const auto step =
      tracker_.next(buffer.sequence, static_cast<double>(t_us) * 1e-6, driver_clock == last_clock_driver_);
  last_clock_driver_ = driver_clock;
  if (step.missing > 0) gaps_ += step.missing;
  if (step.anomaly && anomalies_logged_++ < 5) {
    logf(settings_.log, LogLevel::warning, "capture %s: sequence number %u repeats or goes back; taken as the next",
         settings_.device_path.c_str(), buffer.sequence);
  }
  last_frame_at_ = Clock::now();
  if (state_.load() == CaptureState::stalled) set_state(CaptureState::streaming, "frames arrive again");

  if (checked.kind != TimestampGuard::Step::Kind::ok) {
    ++timestamp_jumps_;
    if (timestamp_jumps_logged_++ < 10) {
      if (checked.kind == TimestampGuard::Step::Kind::invalid) {
        logf(settings_.log, LogLevel::warning,
             "capture %s: frame %lld has an impossible timestamp (%lld s); the frame is dropped (a gap)",
             settings_.device_path.c_str(), static_cast<long long>(step.sequence),
             static_cast<long long>(buffer.timestamp.tv_sec));
      } else {
        logf(settings_.log, LogLevel::warning,
             "capture %s: frame %lld's timestamp jumps by %+.6g s; the frame is dropped (a gap) and the timeline "
             "continues",
             settings_.device_path.c_str(), static_cast<long long>(step.sequence), checked.jump_s);
      }
    }
    requeue(index);
    return;
  }

  if ((buffer.flags & V4L2_BUF_FLAG_ERROR) != 0) {
    ++errors_;
    requeue(index);
    return;
  }
  const std::span<const std::uint8_t> bytes(buffers.data(index),
                                            std::min<std::size_t>(buffer.bytesused, buffers.length(index)));
  const PayloadProblem problem = check_payload(format_, bytes, buffers.length(index));
  if (problem != PayloadProblem::none) {
    ++corrupt_capture_;
    requeue(index);
    return;
  }
  if (delivering_stopped_.load()) {
    requeue(index);
    return;
  }
  const int count = static_cast<int>(buffers.size());
  const int reserve = std::min(static_cast<int>(settings_.tuning.reserve_buffers), count - 1);  // lend at least one
  if (settings_.overflow == OverflowPolicy::drop_newest && buffers.outstanding() + reserve >= count) {
    ++queue_drops_;  // processing is behind: keep the driver supplied, keep the timestamps honest
    requeue(index);
    return;
  }
  Ticket ticket;
  ticket.generation = generation_;
  ticket.index = index;
  ticket.first_sequence = tracker_.first_sequence();
  ticket.raw.format = format_;
  ticket.raw.bytes = bytes;
  ticket.raw.flags = buffer.flags;
  ticket.raw.device_sequence = buffer.sequence;
  ticket.raw.driver_timestamp_sec = buffer.timestamp.tv_sec;
  ticket.raw.driver_timestamp_usec = buffer.timestamp.tv_usec;
  ticket.raw.sequence = step.sequence;
  ticket.raw.timestamp_us = t_us;
  ticket.raw.timestamp_source = source;
  buffers.lend(index);
  if (!tickets_.try_push(ticket)) {  // cannot happen: room for all buffers of all sets, one wake and the end
    buffers.give_back(index);
    ++queue_drops_;
    requeue(index);
    return;
  }
  last_ticket_at_ = last_frame_at_;
}

void Capture::dequeue_all(short revents) {
  for (std::size_t i = 0; i <= kMaxBuffers && camera_ && !ended_; ++i) {
    v4l2_buffer buffer{};
    const int e = camera_->dequeue(buffer);
    if (e == 0) {
      handle_buffer(buffer);
      continue;
    }
    if (e == EAGAIN) {
      if ((revents & POLLHUP) != 0) {
        lose_session("the device hung up (POLLHUP)");
      } else if ((revents & POLLERR) != 0 && (revents & POLLIN) == 0 && in_driver_count_ > 0) {
        lose_session("poll reports an error on the device (POLLERR)");
      }
      return;
    }
    if (e == EPIPE) {  // after the last buffer
      end_of_stream();
      return;
    }
    lose_session(std::string("VIDIOC_DQBUF failed: ") + std::strerror(e) +
                 (e == ENODEV ? " (unplugged?)"
                  : e == EIO  ? " (I/O error)"
                              : ""));
    return;
  }
}

void Capture::log_summary(bool force) {
  const auto now = Clock::now();
  if (!force && now - last_summary_at_ < kSummaryInterval) return;
  last_summary_at_ = now;
  const std::int64_t corrupt = corrupt_capture_.load() + corrupt_decode_.load();
  const std::int64_t errors = errors_.load();
  const std::int64_t drops = queue_drops_.load();
  const std::int64_t gaps = gaps_.load();
  if (corrupt == summarised_corrupt_ && errors == summarised_errors_ && drops == summarised_drops_ &&
      gaps == summarised_gaps_) {
    return;
  }
  logf(settings_.log, LogLevel::warning,
       "capture %s: since the last report %lld frames lost in the driver's numbering, %lld error-flagged, %lld "
       "corrupt, %lld dropped because processing fell behind (%lld delivered in all)",
       settings_.device_path.c_str(), static_cast<long long>(gaps - summarised_gaps_),
       static_cast<long long>(errors - summarised_errors_), static_cast<long long>(corrupt - summarised_corrupt_),
       static_cast<long long>(drops - summarised_drops_), static_cast<long long>(delivered_.load()));
  summarised_corrupt_ = corrupt;
  summarised_errors_ = errors;
  summarised_drops_ = drops;
  summarised_gaps_ = gaps;
}

void Capture::run() {
  const auto& tuning = settings_.tuning;
  auto backoff = seconds(tuning.reopen_initial_s);
  auto next_attempt = Clock::now();
  bool ever_opened = false;
  bool failed = false;
  std::string last_error;
  auto poll_backoff = std::chrono::milliseconds(0);
  last_ticket_at_ = last_summary_at_ = Clock::now();
  while (!stop_requested_.load()) {
    loops_.fetch_add(1, std::memory_order_relaxed);
    // Ask the processing thread for a wake-up on release only while the driver is short
    // of buffers; otherwise returns are collected at the next frame. The flag is set
    // before the queue is looked at, and a release pushes before it looks at the flag:
    // both are read-modify-writes of one word, so no return is missed.
    lease_->want_wake_on_return(!camera_ || in_driver_count_ <= static_cast<int>(settings_.tuning.reserve_buffers));
    drain_returns();
    auto now = Clock::now();
    if (!camera_ && !ended_ && !failed && now >= next_attempt && lease_->retired().size() < kMaxRetiredSets) {
      try {
        open_session(ever_opened);
        ever_opened = true;
        backoff = seconds(tuning.reopen_initial_s);
        last_error.clear();
      } catch (const InputError& e) {
        failed = true;
        set_state(CaptureState::failed, e.what());
      } catch (const std::exception& e) {
        camera_.reset();
        if (e.what() != last_error) {
          logf(settings_.log, LogLevel::warning, "capture %s: %s; retrying every %.1f s at most",
               settings_.device_path.c_str(), e.what(), tuning.reopen_max_s);
          last_error = e.what();
        }
        set_state(ever_opened ? CaptureState::device_lost : CaptureState::opening, e.what());
        next_attempt = Clock::now() + backoff;
        backoff = std::min(backoff * 2, seconds(tuning.reopen_max_s));
      }
      now = Clock::now();
    }

    pollfd fds[2] = {{lease_->wake_fd(), POLLIN, 0}, {-1, POLLIN, 0}};
    const bool watch_device = camera_ && !ended_ && in_driver_count_ > 0;
    if (watch_device) fds[1].fd = camera_->fd();
    auto deadline = now + std::chrono::seconds(1);
    if (!camera_ && !ended_ && !failed) deadline = std::min(deadline, next_attempt);
    if (watch_device) {
      const bool stalled = state_.load() == CaptureState::stalled;
      deadline = std::min(deadline, last_frame_at_ + seconds(stalled ? tuning.stall_reopen_s : tuning.stall_timeout_s));
    }
    deadline = std::min(deadline, last_ticket_at_ + kWakeInterval);
    const auto wait_ms =
        std::max<std::int64_t>(0, std::chrono::ceil<std::chrono::milliseconds>(deadline - now).count());
    const int r = io_.poll(fds, watch_device ? 2 : 1, static_cast<int>(wait_ms));
    if (r < 0) {
      const int e = errno;
      if (e == EINTR) continue;
      // Not a signal: the kernel refuses (ENOMEM, ...). Wait, longer each time, before
      // polling again, so a persistent failure is no spin; the buffers stay queued, and if
      // it lasts the stall checks below reopen the device.
      if (poll_backoff.count() == 0) {
        logf(settings_.log, LogLevel::warning, "capture %s: poll failed: %s; retrying with backoff",
             settings_.device_path.c_str(), std::strerror(e));
      }
      poll_backoff = std::clamp(poll_backoff * 2, std::chrono::milliseconds(kPollBackoffInitial),
                                std::chrono::milliseconds(kPollBackoffMax));
      std::this_thread::sleep_for(poll_backoff);
      fds[0].revents = 0;
      fds[1].revents = 0;
    } else if (poll_backoff.count() != 0) {
      logf(settings_.log, LogLevel::info, "capture %s: poll works again", settings_.device_path.c_str());
      poll_backoff = std::chrono::milliseconds(0);
    }
    if ((fds[0].revents & POLLIN) != 0) {
      std::uint64_t value = 0;
      [[maybe_unused]] const auto n = ::read(lease_->wake_fd(), &value, sizeof value);
    }
    if (watch_device && fds[1].revents != 0) dequeue_all(fds[1].revents);
    now = Clock::now();
    if (camera_ && !ended_ && in_driver_count_ > 0) {  // with no buffer queued, silence is not a stall
      const auto quiet = now - last_frame_at_;
      if (quiet >= seconds(tuning.stall_reopen_s)) {
        lose_session("no frame for " + std::to_string(tuning.stall_reopen_s) + " s");
        next_attempt = now;  // reopen at once: a wedged camera often recovers
      } else if (quiet >= seconds(tuning.stall_timeout_s) && state_.load() == CaptureState::streaming) {
        ++stalls_;
        set_state(CaptureState::stalled, "no frame for " + std::to_string(tuning.stall_timeout_s) + " s");
      }
    }
    if (now - last_ticket_at_ >= kWakeInterval) {
      // Lets a waiting consumer look at the state and the clock; one waiting is enough.
      if (!wake_queued_.exchange(true)) {
        Ticket wake;
        wake.kind = Ticket::Kind::wake;
        if (!tickets_.try_push(wake)) wake_queued_.store(false);
      }
      last_ticket_at_ = now;
    }
    log_summary(false);
  }
  log_summary(true);
  if (camera_) {
    camera_->stop_streaming();
    auto buffers = camera_->take_buffers();
    camera_.reset();
    if (buffers && buffers->outstanding() > 0) {
      logf(settings_.log, LogLevel::info,
           "capture %s: stopped while processing still holds %d frames; they stay mapped until released",
           settings_.device_path.c_str(), buffers->outstanding());
      lease_->retired().push_back(std::move(buffers));  // unmapped when the last frame goes
    }
  }
  if (!failed) set_state(CaptureState::stopped, "stopped");
}

// ---- processing side ------------------------------------------------------------------------

PopResult Capture::pop(Frame& frame, std::chrono::milliseconds timeout) {
  frame.release();
  if (consumer_ended_) return PopResult::ended;
  const auto deadline = Clock::now() + timeout;
  Ticket ticket;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now());
    const auto slice = std::clamp(left, std::chrono::microseconds(0), std::chrono::microseconds(kPopSlice));
    if (!tickets_.pop(ticket, slice)) {
      if (Clock::now() >= deadline) return PopResult::timeout;
      continue;
    }
    if (ticket.kind == Ticket::Kind::wake) {
      wake_queued_.store(false);
      if (Clock::now() >= deadline) return PopResult::timeout;
      continue;
    }
    if (ticket.kind == Ticket::Kind::end) {
      consumer_ended_ = true;
      return PopResult::ended;
    }
    frame.lease_ = lease_;  // a reference count, not an allocation
    frame.generation_ = ticket.generation;
    frame.index_ = ticket.index;
    frame.raw_ = ticket.raw;
    int slot = -1;
    if (ticket.raw.format.pixel_format != PixelFormat::grey) {
      slot = lease_->acquire_slot();
      if (slot < 0) {  // more frames held than buffers exist: cannot happen
        ++corrupt_decode_;
        frame.release();
        continue;
      }
      frame.slot_ = slot;
    }
    cv::Mat unused;
    const bool band = ticket.raw.format.pixel_format == PixelFormat::mjpeg;
    const DecodeStatus status =
        decoder_.decode(ticket.raw.format, ticket.raw.bytes, slot >= 0 ? lease_->slot(slot) : unused, frame.grey_,
                        band ? decode_rows_ : codec::RowBands{});
    frame.decoded_rows_ = band ? decode_rows_.clipped(frame.grey_.rows) : codec::RowBands{};
    if (status != DecodeStatus::ok) {
      ++corrupt_decode_;
      frame.release();
      if (Clock::now() >= deadline) return PopResult::timeout;
      continue;
    }
    const std::int64_t delivered = ++delivered_;
    frame.lost_ = ticket.raw.sequence - ticket.first_sequence + 1 - delivered;
    return PopResult::frame;
  }
}

}  // namespace gyrod::capture
