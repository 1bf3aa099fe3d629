#include "daemon/total_station_link.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <poll.h>
#include <stdlib.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include "capture/thread_name.hpp"
#include "core/error.hpp"
#include "daemon/log.hpp"
#include "link/alidade.hpp"
#include "link/geocom_client.hpp"
#include "link/kernel_serial_io.hpp"
#include "link/setting_average.hpp"
#include "link/simulated_station.hpp"
#include "link/total_station.hpp"

namespace gyrod::daemon {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kQueue = 64;
constexpr auto kIdleWait = std::chrono::milliseconds(250);

std::string instrument_text(const link::InstrumentInfo& info) {
  std::string text = info.name.empty() ? std::string("GeoCOM instrument") : info.name;
  if (info.serial) {
    text += ' ';
    text += std::to_string(*info.serial);
  }
  return text;
}

std::string mgon_text(double gon) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f mgon", gon * 1000.0);
  return text;
}

}  // namespace

// Not in the anonymous namespace: Worker (a member type) holds one.
/// A private directory for the simulated instrument's port name, removed with it.
class SimulatedStationDirectory {
 public:
  SimulatedStationDirectory() {
    std::string pattern = (std::filesystem::temp_directory_path() / "gyrod-total-station.XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) throw SystemError("mkdtemp for the simulated total station", errno);
    path_ = pattern;
  }
  ~SimulatedStationDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  SimulatedStationDirectory(const SimulatedStationDirectory&) = delete;
  SimulatedStationDirectory& operator=(const SimulatedStationDirectory&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

struct TotalStationLink::Worker {
  Worker(const config::Config& config, TotalStationStatusBoard& status_board, const std::atomic<bool>& stop_flag)
      : settings(config.total_station),
        site_sigma_gon(config.site.reading_sigma_gon),
        board(status_board),
        stop(stop_flag) {
    link::LinkSettings l;
    l.device = settings.device;
    l.baud = settings.baud;
    l.reply_timeout = std::chrono::milliseconds(std::lround(settings.reply_timeout_s * 1000.0));
    l.log = log::write_capture;
    if (settings.device == "sim") {
      directory = std::make_unique<SimulatedStationDirectory>();
      alidade = std::make_unique<link::FixedAlidade>(kSimulatedSettingGon);
      link::StationSimSettings s;
      s.directory = directory->path();
      s.log = log::write_capture;
      station = std::make_unique<link::SimulatedStation>(s, *alidade);
      l.device = station->path();
    }
    client = std::make_unique<link::GeocomClient>(kernel, l);
    tps = std::make_unique<link::TotalStation>(*client);
  }

  /// sigma of one reading: the config's, else the instrument's spec, else the site's.
  [[nodiscard]] double spec_sigma_gon() const {
    if (settings.reading_sigma_gon) return *settings.reading_sigma_gon;
    if (info.accuracy_arcsec) return *info.accuracy_arcsec * link::kGonPerArcsec;
    return site_sigma_gon;
  }

  void publish_status() {
    TotalStationStatus s;
    if (client->state() == link::LinkState::connected) {
      s.state = "connected";
      s.instrument = instrument_text(info);
    } else {
      s.state = "disconnected";
      s.reason = client->last_problem().empty() ? "opening " + settings.device : client->last_problem();
    }
    s.reading_sigma_gon = spec_sigma_gon();
    if (s != shown) {
      board.set(s);
      shown = s;
    }
  }

  /// Connects if due; after a (re)connect asks who the instrument is (its spec).
  bool ensure_connected() {
    const bool was = client->state() == link::LinkState::connected;
    const bool now = client->connect_if_due() == link::LinkState::connected;
    if (now && !was) {
      info = tps->identify();
      log::notice("total station: %s, precision class %d, reading sigma %.5f gon%s", instrument_text(info).c_str(),
                  info.precision_class.value_or(-1), spec_sigma_gon(),
                  settings.reading_sigma_gon ? " (total_station.reading_sigma_gon)" : "");
    }
    return client->state() == link::LinkState::connected;
  }

  /// `count` readings (up to twice as many attempts); the faults of those that failed.
  std::vector<double> read_hz(int count, std::string& fault) {
    std::vector<double> hz;
    for (int attempt = 0; attempt < 2 * count && static_cast<int>(hz.size()) < count; ++attempt) {
      if (stop.load()) {
        fault = "gyrod is stopping";
        break;
      }
      if (!ensure_connected()) {
        fault = "disconnected: " + client->last_problem();
        break;
      }
      const link::AngleResult r = tps->read_angles();
      if (r.reading) {
        hz.push_back(r.reading->hz_gon);
      } else {
        fault = r.call.fault;
      }
    }
    return hz;
  }

  LinkOutcome setting(const LinkJob& job) {
    LinkOutcome out{job.kind, job.id, job.phase, job.client, job.tag, {}, 0, {}, {}, 0.0, {}};
    std::string fault;
    std::vector<double> hz = read_hz(settings.setting_readings, fault);
    const std::string what = job.kind == LinkJobKind::target ? "z" : "alpha_s";
    if (hz.size() < 2) {
      out.problem = what + " not read at " + job.phase + " (" + std::to_string(hz.size()) + " of " +
                    std::to_string(settings.setting_readings) + " readings): " + fault;
      if (job.kind == LinkJobKind::setting && std::string_view(job.phase) == "START") start_readings.clear();
      return out;
    }
    const double spec = spec_sigma_gon();
    if (job.kind == LinkJobKind::setting) {
      if (std::string_view(job.phase) == "START") {
        start_id = job.id;
        start_readings = hz;
      } else if (start_id == job.id && !start_readings.empty()) {
        // alpha_s of the whole measurement: START's and STOP's readings together.
        const auto before = link::average_setting(start_readings, spec);
        const auto after = link::average_setting(hz, spec);
        double moved = after->mean_gon - before->mean_gon;
        moved -= 400.0 * std::round(moved / 400.0);
        if (std::abs(moved) > 3.0 * std::sqrt(2.0) * spec) {
          out.note = "total station: alpha_s at STOP differs from START by " + mgon_text(moved) +
                     " (was the alidade turned?); the mean of both is stored, its sigma includes the difference";
        }
        hz.insert(hz.begin(), start_readings.begin(), start_readings.end());
        start_readings.clear();
      }
    }
    const auto a = link::average_setting(hz, spec);
    out.value_gon = Reading{a->mean_gon, a->sigma_gon};
    out.readings = a->count;
    return out;
  }

  config::TotalStationConfig settings;
  double site_sigma_gon;
  TotalStationStatusBoard& board;
  const std::atomic<bool>& stop;
  TotalStationStatus shown{"", "", "", 0.0};
  link::KernelSerialIo kernel;
  std::unique_ptr<SimulatedStationDirectory> directory;
  std::unique_ptr<link::FixedAlidade> alidade;
  std::unique_ptr<link::SimulatedStation> station;
  std::unique_ptr<link::GeocomClient> client;
  std::unique_ptr<link::TotalStation> tps;
  link::InstrumentInfo info;
  MeasurementId start_id;
  std::vector<double> start_readings;
  std::optional<MeasurementId> tracking;
  Clock::time_point next_tracking_at{};
};

TotalStationLink::TotalStationLink(const config::Config& config, TotalStationStatusBoard& board)
    : worker_(std::make_unique<Worker>(config, board, stop_)),
      jobs_(kQueue),
      outcomes_(kQueue * 4),
      stop_fd_(::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC)) {
  if (!stop_fd_) throw SystemError("eventfd for the total station's thread", errno);
  worker_->publish_status();
  thread_ = std::thread([this] { run(); });
}

TotalStationLink::~TotalStationLink() {
  stop_ = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(stop_fd_.get(), &one, sizeof one);
  if (thread_.joinable()) thread_.join();
}

void TotalStationLink::run() {
  capture::name_this_thread("gyrod-tps", log::write_capture);
  Worker& w = *worker_;
  while (!stop_.load()) {
    try {
      connected_ = w.ensure_connected();
      w.publish_status();
      LinkJob job;
      while (!stop_.load() && jobs_.try_pop(job)) {
        switch (job.kind) {
          case LinkJobKind::setting:
          case LinkJobKind::target:
            outcomes_.push(w.setting(job));
            break;
          case LinkJobKind::tracking_start:
            w.tracking = job.id;
            w.next_tracking_at = Clock::now();
            break;
          case LinkJobKind::tracking_stop:
            if (w.tracking && *w.tracking == job.id) w.tracking.reset();
            break;
        }
        connected_ = w.client->state() == link::LinkState::connected;
        w.publish_status();
      }
      const auto period =
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / w.settings.tracking_rate_hz));
      if (w.tracking && Clock::now() >= w.next_tracking_at) {
        // Keep the rate, but after a stall (a reconnect) start again from now.
        w.next_tracking_at = std::max(w.next_tracking_at + period, Clock::now());
        if (connected_.load()) {
          const link::AngleResult r = w.tps->read_angles();
          if (r.reading) {
            LinkOutcome out;
            out.kind = LinkJobKind::tracking_start;
            out.id = *w.tracking;
            out.hz_gon = r.reading->hz_gon;
            out.taken_at = r.reading->taken_at;
            (void)outcomes_.try_push(std::move(out));  // the processing thread is behind: a reading less
          }
        }
      }
    } catch (const std::exception& e) {
      // A bug or the system, not the instrument (those are states): say so, go on.
      log::error("total station: %s", e.what());
    }
    auto until = Clock::now() + kIdleWait;
    if (!connected_.load()) until = std::min(until, std::max(w.client->next_connect_at(), Clock::now()));
    if (w.tracking) until = std::min(until, w.next_tracking_at);
    const auto wait_ms = std::chrono::ceil<std::chrono::milliseconds>(until - Clock::now()).count();
    std::array<pollfd, 2> fds{{{jobs_.wake_fd(), POLLIN, 0}, {stop_fd_.get(), POLLIN, 0}}};
    if (::poll(fds.data(), fds.size(), static_cast<int>(std::max<long long>(wait_ms, 0))) > 0 &&
        (fds[0].revents & POLLIN) != 0) {
      jobs_.drain_wakeups();
    }
  }
}

}  // namespace gyrod::daemon
