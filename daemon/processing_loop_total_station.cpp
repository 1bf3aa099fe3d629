// The processing loop's side of the total station (daemon/total_station_link.hpp,
// docs/total-station.md): it asks the link for alpha_s when a gyro measurement starts
// and stops (unless alpha_s was typed: typed values win), for z on TARGET, for the
// circle while a tracking run lasts, and applies what comes back as START, ANNOTATE and
// READING would: the journal, the clients and the readings fit see no difference. A
// reading that could not be taken leaves a note on the measurement, so the surveyor
// knows to type it.
#include <algorithm>

#include "daemon/log.hpp"
#include "daemon/measurement_annotation.hpp"
#include "daemon/processing_loop.hpp"

namespace gyrod::daemon {

namespace {
constexpr std::size_t kTypedRemembered = 8;
}

void ProcessingLoop::note_typed(const MeasurementId& id, const MeasurementMetadata& typed) {
  if (!typed.alpha_s_gon || alpha_s_typed(id)) return;
  if (typed_alpha_s_.size() >= kTypedRemembered) typed_alpha_s_.erase(typed_alpha_s_.begin());
  typed_alpha_s_.push_back(id);
}

bool ProcessingLoop::alpha_s_typed(const MeasurementId& id) const {
  return std::find(typed_alpha_s_.begin(), typed_alpha_s_.end(), id) != typed_alpha_s_.end();
}

void ProcessingLoop::link_started(const MeasurementInfo& info, const MeasurementMetadata& typed) {
  note_typed(info.id, typed);
  if (link_ == nullptr) return;
  if (info.kind == MeasurementKind::gyro && !alpha_s_typed(info.id)) {
    link_->submit(LinkJob{LinkJobKind::setting, info.id, "START", 0, {}});
  } else if (info.kind == MeasurementKind::tracking) {
    readings_full_logged_ = false;
    link_->submit(LinkJob{LinkJobKind::tracking_start, info.id, "START", 0, {}});
  }
}

void ProcessingLoop::link_ended(const MeasurementInfo& info, const MeasurementMetadata& typed) {
  note_typed(info.id, typed);
  if (link_ == nullptr) return;
  if (info.kind == MeasurementKind::gyro && !alpha_s_typed(info.id)) {
    link_->submit(LinkJob{LinkJobKind::setting, info.id, "STOP", 0, {}});
  } else if (info.kind == MeasurementKind::tracking) {
    link_->submit(LinkJob{LinkJobKind::tracking_stop, info.id, "STOP", 0, {}});
  }
}

void ProcessingLoop::handle_target(const TargetRequest& request, ClientId client, const std::string& tag) {
  if (link_ == nullptr) {
    reply_error(client, tag,
                "TARGET: no total station ([total_station] enabled = false in gyrod's config); type z instead: "
                "gyroctl annotate ID --z GON");
    return;
  }
  // The socket thread resolved the id (the running or latest gyro measurement).
  link_->submit(LinkJob{LinkJobKind::target, MeasurementId(request.id.value_or("")), "TARGET", client, tag});
}

void ProcessingLoop::service_link() {
  if (link_ == nullptr) return;
  LinkOutcome outcome;
  while (link_->poll(outcome)) on_link_outcome(outcome);
}

void ProcessingLoop::on_link_outcome(LinkOutcome& o) {
  const std::string id(o.id.view());
  if (o.kind == LinkJobKind::tracking_start) {  // one circle reading of a tracking run
    if (!running_ || !(running_->info.id == o.id) || !running_->last_t_s) return;  // ended, or no frame yet
    // On the measurement's axis, as READING without "t": the latest frame's t plus the time since.
    const double t_s =
        *running_->last_t_s + std::chrono::duration<double>(o.taken_at - running_->last_frame_at).count();
    MeasurementMetadata delta;
    delta.readings.push_back(CircleReading{t_s, o.hz_gon});
    if (const std::string problem = annotation_problem(running_->info, delta); !problem.empty()) {
      if (!readings_full_logged_) log::warning("total station: circle reading not stored: %s", problem.c_str());
      readings_full_logged_ = true;
      return;
    }
    apply_annotation(o.id, delta, "READING", 0, "");
    return;
  }
  const bool target = o.kind == LinkJobKind::target;
  if (!o.value_gon) {
    log::warning("total station: measurement %s: %s", id.c_str(), o.problem.c_str());
    if (target) {
      reply_error(o.client, o.tag, "TARGET: " + o.problem + "; type it instead: gyroctl annotate " + id + " --z GON");
      return;
    }
    if (alpha_s_typed(o.id)) return;
    MeasurementMetadata delta;
    delta.notes.push_back(
        Note{{}, "total station: " + o.problem + "; type it: gyroctl annotate " + id + " --alpha-s GON"});
    apply_annotation(o.id, stamped(delta), "ANNOTATE", 0, "");
    return;
  }
  MeasurementMetadata delta;
  if (target) {
    delta.z_gon = o.value_gon;
  } else {
    if (alpha_s_typed(o.id)) {  // typed while the instrument was being read: the typed value wins
      log::info("total station: measurement %s: alpha_s was typed; the instrument's %.5f gon is not stored", id.c_str(),
                o.value_gon->value);
      return;
    }
    delta.alpha_s_gon = o.value_gon;
  }
  if (!o.note.empty()) delta.notes.push_back(Note{{}, o.note});
  log::info("total station: measurement %s: %s = %.5f gon, sigma %.5f gon (%d readings, at %s)", id.c_str(),
            target ? "z" : "alpha_s", o.value_gon->value, o.value_gon->sigma.value_or(0.0), o.readings, o.phase);
  apply_annotation(o.id, stamped(delta), target ? "TARGET" : "ANNOTATE", o.client, o.tag);
}

}  // namespace gyrod::daemon
