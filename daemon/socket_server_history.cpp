// The socket server's HISTORY and JOURNAL replies (docs/protocol.md): what a client that
// connects late needs, the running measurement's swing so far with the current fitted
// curve, and a result's whole journal in parts. Both are answered by the socket thread
// from what it already holds (the history ring it feeds from the frame events) or reads
// (a bounded part of one journal file), so the processing thread does nothing for them.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "daemon/journal_format.hpp"
#include "daemon/journal_part.hpp"
#include "daemon/record_serializer.hpp"
#include "daemon/socket_server.hpp"

namespace gyrod::daemon {

namespace {

constexpr std::size_t kDefaultHistoryPoints = 512;
constexpr std::size_t kMaxJournalPartBytes = 16384;

// Display data: t to 1 ms, positions to 1e-5 incr (the readout's own resolution is
// ~1e-3 incr), which keeps 1024 bins well inside a client's 64 KiB buffer.
double rounded(double x, double unit) {
  return std::round(x / unit) * unit;
}

}  // namespace

void SocketServer::reply_history(Client& c, const HistoryRequest& r, const std::string& tag) {
  const std::size_t points = r.points ? static_cast<std::size_t>(*r.points) : kDefaultHistoryPoints;
  std::vector<HistoryRing::Bin> bins;
  std::size_t used = 0;
  for (std::size_t i = 0; i < history_.size(); ++i) used += history_.bin(i).count > 0 ? 1 : 0;
  const std::size_t group = std::max<std::size_t>(1, (used + points - 1) / points);
  bins.reserve(used / group + 1);
  std::size_t in_group = 0;
  for (std::size_t i = 0; i < history_.size(); ++i) {
    const HistoryRing::Bin& b = history_.bin(i);
    if (b.count == 0) continue;
    if (in_group == 0) {
      bins.push_back(b);
    } else {
      bins.back().merge(b);
    }
    in_group = (in_group + 1) % group;
  }
  const bool running = history_of_ && running_ && running_->id == history_of_->id;
  const FitCurve* curve = nullptr;
  if (running && latest_ && latest_->curve.valid && latest_->measurement == history_of_->id) curve = &latest_->curve;

  scratch_.clear();
  scratch_.begin_object();
  scratch_.field("class", "HISTORY");
  if (!tag.empty()) scratch_.field("tag", tag);
  if (history_of_) {
    write_info_members(scratch_, *history_of_, false);
    scratch_.field("running", running);
  }
  scratch_.field("bin_s", history_.bin_s() * static_cast<double>(group));
  scratch_.field("samples", history_.samples());
  const auto array = [&](const char* name, auto value) {
    scratch_.key(name).begin_array();
    for (const auto& b : bins) scratch_.value(value(b));
    scratch_.end_array();
  };
  array("t", [](const HistoryRing::Bin& b) { return rounded(b.t_s(), 1e-3); });
  array("position", [](const HistoryRing::Bin& b) { return rounded(b.position_incr(), 1e-5); });
  array("min", [](const HistoryRing::Bin& b) { return rounded(b.position_min_incr, 1e-5); });
  array("max", [](const HistoryRing::Bin& b) { return rounded(b.position_max_incr, 1e-5); });
  if (curve != nullptr) {
    array("fit", [curve](const HistoryRing::Bin& b) { return rounded(curve->main_at(b.t_s()), 1e-5); });
    scratch_.key("model").begin_object();
    scratch_.field("mean", curve->mean_incr);
    scratch_.field("drift", curve->drift_incr_per_s);
    scratch_.field("amplitude", curve->amplitude_incr);
    scratch_.field("damping", curve->damping_per_s);
    scratch_.field("omega", curve->omega_rad_s);
    scratch_.field("phase", curve->phase_rad);
    if (curve->overtone) {
      scratch_.field("amplitude2", curve->overtone_amplitude_incr);
      scratch_.field("damping2", curve->overtone_damping_per_s);
      scratch_.field("omega2", curve->overtone_omega_rad_s);
      scratch_.field("phase2", curve->overtone_phase_rad);
    }
    scratch_.end_object();
  }
  if (running && latest_) scratch_.field("state", to_string(latest_->fit.state));
  scratch_.end_object();
  scratch_.end_line();
  if (scratch_.size() > buffer_capacity(c)) {
    reply_error(c,
                "HISTORY: the reply (" + std::to_string(scratch_.size()) +
                    " bytes) is larger than socket.client_buffer_bytes; ask for fewer \"points\"",
                tag);
    return;
  }
  deliver(c, scratch_.view());
}

void SocketServer::reply_journal(Client& c, const JournalRequest& r, const std::string& tag) {
  if (settings_.journal_directory.empty()) {
    reply_error(c, "JOURNAL: this gyrod keeps no journal", tag);
    return;
  }
  const bool known =
      (running_ && running_->id.view() == r.id) ||
      std::any_of(results_.begin(), results_.end(), [&r](const SummaryRecord& s) { return s.info.id.view() == r.id; });
  if (!known || r.id.find('/') != std::string::npos) {
    reply_error(c, "JOURNAL: no measurement with id " + r.id + " (RESULTS lists them)", tag);
    return;
  }
  const std::string path = settings_.journal_directory + "/" + r.id + std::string(journal::kExtension);
  // JSON escaping can grow the text (quotes); a part that does not fit is halved.
  for (std::size_t bytes = std::min(kMaxJournalPartBytes, buffer_capacity(c) / 4); bytes >= 256; bytes /= 2) {
    JournalPart part;
    try {
      part = read_journal_part(path, r.offset, bytes);
    } catch (const SystemError& e) {
      reply_error(c, "JOURNAL: cannot read the journal of " + r.id + ": " + e.what(), tag);
      return;
    }
    scratch_.clear();
    scratch_.begin_object();
    scratch_.field("class", "JOURNAL");
    if (!tag.empty()) scratch_.field("tag", tag);
    scratch_.field("id", r.id);
    scratch_.field("offset", static_cast<std::int64_t>(part.offset));
    scratch_.field("next_offset", static_cast<std::int64_t>(part.next_offset));
    scratch_.field("size", static_cast<std::int64_t>(part.size));
    scratch_.field("data", part.data);
    scratch_.end_object();
    scratch_.end_line();
    if (scratch_.size() <= buffer_capacity(c) / 2) {
      deliver(c, scratch_.view());
      return;
    }
  }
  reply_error(c, "JOURNAL: socket.client_buffer_bytes is too small for a journal part", tag);
}

}  // namespace gyrod::daemon
