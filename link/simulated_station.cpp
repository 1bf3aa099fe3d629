#include "link/simulated_station.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <sys/eventfd.h>
#include <termios.h>
#include <unistd.h>

#include "capture/thread_name.hpp"
#include "core/error.hpp"
#include "core/north/angle_gon.hpp"
#include "link/geocom_return_codes.hpp"
#include "link/geocom_rpc.hpp"

namespace gyrod::link {

namespace {

namespace rpc = geocom::rpc;
using capture::LogLevel;

constexpr const char* kFaultNone = "";
constexpr const char* kFaultBusy = "busy";
constexpr const char* kFaultError = "error";
constexpr const char* kFaultWarning = "warning";

}  // namespace

struct SimulatedStation::Pending {
  Clock::time_point due{};
  bool measure = false;  ///< true: take the reading now and queue the reply; false: write `bytes`
  geocom::Request request;
  std::string fault;
  Clock::time_point reply_at{};
  std::string bytes;
};

struct SimulatedStation::Counters {
  std::atomic<std::uint64_t> requests{0}, replies{0}, timeouts{0}, garbage{0}, busy{0}, errors{0}, late{0}, warnings{0},
      unplugs{0}, bad_requests{0}, angle_readings{0};
};

SimulatedStation::SimulatedStation(StationSimSettings settings, Alidade& alidade)
    : settings_(std::move(settings)),
      alidade_(alidade),
      wake_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)),
      random_(settings_.seed),
      counters_(std::make_unique<Counters>()) {
  if (settings_.directory.empty()) throw InputError("simulated total station: no directory for its port's name");
  if (!(settings_.latency_min_s >= 0.0) || settings_.latency_max_s < settings_.latency_min_s) {
    throw InputError("simulated total station: latency_min_s must be >= 0 and <= latency_max_s");
  }
  if (!wake_) throw SystemError("eventfd for the simulated total station", errno);
  path_ = (std::filesystem::path(settings_.directory) / settings_.link_name).string();
  std::sort(settings_.faults.unplugs.begin(), settings_.faults.unplugs.end(),
            [](const UnplugFault& a, const UnplugFault& b) { return a.after_requests < b.after_requests; });
  open_pty();
  thread_ = std::thread([this] { run(); });
}

SimulatedStation::~SimulatedStation() {
  stop_ = true;
  wake();
  if (thread_.joinable()) thread_.join();
  close_pty();
}

void SimulatedStation::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_.get(), &one, sizeof one);
}

void SimulatedStation::open_pty() {
  termios raw{};
  ::cfmakeraw(&raw);
  raw.c_cflag |= CLOCAL | CREAD;
  ::cfsetispeed(&raw, B19200);
  ::cfsetospeed(&raw, B19200);
  int master = -1;
  int slave = -1;
  char name[256] = {};
  if (::openpty(&master, &slave, name, &raw, nullptr) != 0) throw SystemError("openpty", errno);
  master_.reset(master);
  slave_.reset(slave);
  for (const int fd : {master, slave}) {
    const int flags = ::fcntl(fd, F_GETFD);
    if (flags >= 0) ::fcntl(fd, F_SETFD, flags | FD_CLOEXEC);
  }
  const int flags = ::fcntl(master, F_GETFL);
  if (flags >= 0) ::fcntl(master, F_SETFL, flags | O_NONBLOCK);
  // The stable name: a new link, then rename() over the old one (atomic).
  const std::string temporary = path_ + ".new";
  ::unlink(temporary.c_str());
  if (::symlink(name, temporary.c_str()) != 0 || ::rename(temporary.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    master_.reset();
    slave_.reset();
    throw SystemError("simulated total station: link " + path_ + " -> " + name, error);
  }
  lines_.clear();
  controller_on_ = false;
  plugged_ = true;
  capture::logf(settings_.log, LogLevel::info, "simulated total station on %s (%s)", path_.c_str(), name);
}

void SimulatedStation::close_pty() {
  ::unlink(path_.c_str());
  master_.reset();
  slave_.reset();
  pending_.clear();
  plugged_ = false;
}

void SimulatedStation::unplug(double seconds) {
  unplug_request_ms_ = std::max(0, static_cast<int>(std::lround(seconds * 1000.0)));
  wake();
}

void SimulatedStation::set_faults(const StationFaults& faults) {
  const std::lock_guard lock(faults_mutex_);
  const std::vector<UnplugFault> unplugs = settings_.faults.unplugs;
  settings_.faults = faults;
  settings_.faults.unplugs = unplugs;
}

void SimulatedStation::replug() {
  replug_request_ = true;
  wake();
}

StationSimStats SimulatedStation::stats() const {
  const Counters& c = *counters_;
  return {c.requests.load(), c.replies.load(),      c.timeouts.load(),      c.garbage.load(),
          c.busy.load(),     c.errors.load(),       c.late.load(),          c.warnings.load(),
          c.unplugs.load(),  c.bad_requests.load(), c.angle_readings.load()};
}

std::string SimulatedStation::garbage_reply(const geocom::Request& request) {
  std::uniform_int_distribution<int> kind(0, 3);
  switch (kind(random_)) {
    case 0: {  // line noise
      std::uniform_int_distribution<int> byte(0, 255);
      std::uniform_int_distribution<int> length(3, 60);
      std::string noise;
      for (int i = length(random_); i > 0; --i) {
        const char c = static_cast<char>(byte(random_));
        if (c != '\n') noise.push_back(c);
      }
      return noise + "\r\n";
    }
    case 1:  // a reply cut short: no CR LF, the client waits for the rest in vain
      return "%R1P,0," + std::to_string(request.transaction) + ":0,4.81";
    case 2:  // a corrupt header
      return "%R1P,0," + std::to_string(request.transaction) + "x:0\r\n";
    default:  // a flipped bit in the prefix
      return "%R1p,0," + std::to_string(request.transaction) + ":0\r\n";
  }
}

void SimulatedStation::on_request(const std::string& line, Clock::time_point now) {
  const auto parsed = geocom::parse_request(line);
  if (!parsed.request) {
    counters_->bad_requests.fetch_add(1);
    return;
  }
  const std::uint64_t served = counters_->requests.fetch_add(1) + 1;
  const geocom::Request& request = *parsed.request;
  std::optional<double> unplug_s;
  {
    const std::lock_guard lock(faults_mutex_);
    const auto& unplugs = settings_.faults.unplugs;
    if (next_unplug_ < unplugs.size() && served >= unplugs[next_unplug_].after_requests) {
      unplug_s = unplugs[next_unplug_++].seconds;
    }
  }
  if (unplug_s) {
    // The cable comes out while this request is on its way: no reply.
    unplug_request_ms_ = std::max(0, static_cast<int>(std::lround(*unplug_s * 1000.0)));
    return;
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> latency(settings_.latency_min_s, settings_.latency_max_s);
  double delay_s = latency(random_);
  StationFaults f;
  {
    const std::lock_guard lock(faults_mutex_);
    f = settings_.faults;
  }
  const double u = unit(random_);
  double edge = f.timeout;
  if (u < edge) {
    counters_->timeouts.fetch_add(1);
    return;
  }
  if (u < (edge += f.garbage)) {
    counters_->garbage.fetch_add(1);
    pending_.push_back({now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay_s)),
                        false,
                        {},
                        "",
                        {},
                        garbage_reply(request)});
    return;
  }
  const char* fault = kFaultNone;
  if (u < (edge += f.late)) {
    counters_->late.fetch_add(1);
    delay_s = settings_.late_delay_s;
  } else if (request.rpc == rpc::kTmcGetAngle5) {
    if (u < (edge += f.busy)) {
      fault = kFaultBusy;
    } else if (u < (edge += f.error)) {
      fault = kFaultError;
    } else if (u < (edge += f.warning)) {
      fault = kFaultWarning;
    }
  }
  const auto delay = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay_s));
  pending_.push_back({now + delay / 2, true, request, fault, now + delay, {}});
}

void SimulatedStation::answer(const geocom::Request& request, const std::string& fault, Clock::time_point measured_at,
                              Clock::time_point reply_at) {
  geocom::Reply reply;
  reply.transaction = request.transaction;
  const auto arg_double = [&request](std::size_t i) {
    return i < request.args.size() ? geocom::parse_double(request.args[i]) : std::nullopt;
  };
  switch (request.rpc) {
    case rpc::kComNullProc:
      break;
    case rpc::kTmcGetAngle5: {
      if (fault == kFaultBusy) {
        counters_->busy.fetch_add(1);
        reply.rc = geocom::kGrcTmcBusy;
        break;
      }
      if (fault == kFaultError) {
        counters_->errors.fetch_add(1);
        reply.rc = geocom::kGrcTmcAngleError;
        break;
      }
      if (fault == kFaultWarning) {
        counters_->warnings.fetch_add(1);
        reply.rc = geocom::kGrcTmcAccuracyGuarantee;
      }
      const double truth = alidade_.hz_gon(measured_at);
      last_true_hz_gon_ = truth;
      std::normal_distribution<double> noise(0.0, settings_.noise_gon);
      const double hz = core::north::normalize_direction_gon(truth + noise(random_));
      reply.values = {geocom::encode_double(hz * core::north::kRadPerGon),
                      geocom::encode_double(settings_.v_gon * core::north::kRadPerGon)};
      counters_->angle_readings.fetch_add(1);
      break;
    }
    case rpc::kCsvGetInstrumentName:
      reply.values = {geocom::encode_string(settings_.name)};
      break;
    case rpc::kCsvGetInstrumentNo:
      reply.values = {geocom::encode_integer(settings_.serial)};
      break;
    case rpc::kCsvGetDeviceConfig:
      reply.values = {geocom::encode_integer(settings_.precision_class),
                      geocom::encode_integer(alidade_.motorised() ? rpc::kDeviceMotorised : 0)};
      break;
    case rpc::kMotStartController:
      if (!alidade_.motorised()) {
        reply.rc = geocom::kGrcNotImplemented;
      } else if (controller_on_) {
        reply.rc = geocom::kGrcMotBusy;
      } else if (request.args.empty() || request.args[0] != "1") {
        reply.rc = 2;  // GRC_IVPARAM: only velocity mode is simulated
      } else {
        controller_on_ = true;
      }
      break;
    case rpc::kMotSetVelocity: {
      const auto hz = arg_double(0);
      const auto v = arg_double(1);
      if (!alidade_.motorised()) {
        reply.rc = geocom::kGrcNotImplemented;
      } else if (!controller_on_) {
        reply.rc = 1795;  // GRC_MOT_NOT_CONFIG: the controller was not started
      } else if (!hz || !v || std::abs(*hz) > rpc::kMaxVelocityRadS || std::abs(*v) > rpc::kMaxVelocityRadS) {
        reply.rc = 2;  // GRC_IVPARAM
      } else {
        alidade_.command_velocity(*hz, measured_at);
      }
      break;
    }
    case rpc::kMotStopController:
      if (!alidade_.motorised()) {
        reply.rc = geocom::kGrcNotImplemented;
      } else if (!controller_on_) {
        reply.rc = geocom::kGrcMotNotBusy;
      } else {
        alidade_.command_velocity(0.0, measured_at);
        controller_on_ = false;
      }
      break;
    default:
      reply.com_rc = 3081;  // GRC_COM_PROC_UNAVAIL
      break;
  }
  pending_.push_back({reply_at, false, {}, "", {}, geocom::encode_reply(reply)});
}

void SimulatedStation::run() {
  capture::name_this_thread("gyrod-tps-sim", settings_.log);
  char buffer[512];
  while (!stop_.load()) {
    const auto now = Clock::now();
    if (const int ms = unplug_request_ms_.exchange(-1); ms >= 0 && plugged_.load()) {
      close_pty();
      counters_->unplugs.fetch_add(1);
      replug_due_ = ms > 0;
      replug_at_ = now + std::chrono::milliseconds(ms);
      capture::logf(settings_.log, LogLevel::info, "simulated total station unplugged");
    }
    if (!plugged_.load() && (replug_request_.exchange(false) || (replug_due_ && now >= replug_at_))) {
      replug_due_ = false;
      try {
        open_pty();
      } catch (const std::exception& e) {
        capture::logf(settings_.log, LogLevel::error, "simulated total station: %s", e.what());
        replug_due_ = true;
        replug_at_ = now + std::chrono::milliseconds(100);
      }
    }
    // Due actions, in time order.
    std::sort(pending_.begin(), pending_.end(), [](const Pending& a, const Pending& b) { return a.due < b.due; });
    while (!pending_.empty() && pending_.front().due <= Clock::now()) {
      Pending p = std::move(pending_.front());
      pending_.erase(pending_.begin());
      if (p.measure) {
        answer(p.request, p.fault, p.due, p.reply_at);
        std::sort(pending_.begin(), pending_.end(), [](const Pending& a, const Pending& b) { return a.due < b.due; });
      } else if (master_) {
        std::size_t done = 0;
        while (done < p.bytes.size()) {
          const ssize_t n = ::write(master_.get(), p.bytes.data() + done, p.bytes.size() - done);
          if (n <= 0) break;  // the pty's buffer is full or gone: the reply is lost, as on a wire
          done += static_cast<std::size_t>(n);
        }
        counters_->replies.fetch_add(1);
      }
    }
    int timeout_ms = 100;
    if (!pending_.empty()) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(pending_.front().due - Clock::now()).count();
      timeout_ms = static_cast<int>(std::clamp<long long>(left, 0, 100));
    }
    if (replug_due_) {
      const auto left = std::chrono::ceil<std::chrono::milliseconds>(replug_at_ - Clock::now()).count();
      timeout_ms = static_cast<int>(std::clamp<long long>(left, 0, timeout_ms));
    }
    std::array<pollfd, 2> fds{{{wake_.get(), POLLIN, 0}, {master_.get(), POLLIN, 0}}};
    const nfds_t count = master_ ? 2 : 1;
    const int ready = ::poll(fds.data(), count, timeout_ms);
    if (ready <= 0) continue;
    if ((fds[0].revents & POLLIN) != 0) {
      std::uint64_t n = 0;
      [[maybe_unused]] const ssize_t r = ::read(wake_.get(), &n, sizeof n);
    }
    if (count == 2 && (fds[1].revents & POLLIN) != 0) {
      const ssize_t n = ::read(master_.get(), buffer, sizeof buffer);
      if (n > 0) {
        lines_.feed(std::string_view(buffer, static_cast<std::size_t>(n)));
        const auto at = Clock::now();
        while (auto line = lines_.next_line()) on_request(*line, at);
      }
    }
  }
}

}  // namespace gyrod::link
