#include "daemon/record_serializer.hpp"

#include "daemon/protocol.hpp"

namespace gyrod::daemon {

namespace {

void write_reading(JsonWriter& w, std::string_view name, std::string_view sigma_name, const std::optional<Reading>& r) {
  if (!r) return;
  w.field(name, r->value);
  w.field(sigma_name, r->sigma);
}

}  // namespace

void write_fit_members(JsonWriter& w, const FitFields& fit) {
  w.field("mean", fit.mean_incr);
  w.field("mean_sigma", fit.mean_sigma_incr);
  w.field("mean_sigma_stat", fit.mean_sigma_stat_incr);
  w.field("mean_sigma_sys", fit.mean_sigma_sys_incr);
  w.field("omega", fit.omega_rad_s);
  w.field("omega_sigma", fit.omega_sigma_rad_s);
  w.field("amplitude", fit.amplitude_incr);
  w.field("amplitude_sigma", fit.amplitude_sigma_incr);
  w.field("damping", fit.damping_per_s);
  w.field("damping_sigma", fit.damping_sigma_per_s);
  w.field("drift", fit.drift_incr_per_s);
  w.field("omega2", fit.omega2_rad_s);
  w.field("omega2_sigma", fit.omega2_sigma_rad_s);
  w.field("residual_rms", fit.residual_rms_incr);
  w.field("time_to_target", fit.time_to_target_s);
  w.field("residual_chi2", fit.residual_chi2);
  w.field("sigma_inflation", fit.sigma_inflation);
  w.field("rejected_recent", fit.rejected_recent);
  if (fit.likely_kind) w.field("likely_kind", core::fit::to_string(*fit.likely_kind));
  w.field("state", to_string(fit.state));
  if (!fit.state_reason.empty()) w.field("state_reason", fit.state_reason.view());
}

void write_fit_event(JsonWriter& w, const FitEventRecord& e) {
  w.begin_object();
  w.field("class", "EVENT");
  w.field("event", e.event);
  if (!e.measurement.empty()) w.field("measurement", e.measurement.view());
  w.field("seq", e.seq);
  w.field("t", e.t_s);
  w.field("since", e.since_s);
  if (e.frames) w.field("frames", *e.frames);
  w.field("message", e.message.view());
  w.end_object();
  w.end_line();
}

void write_frame(JsonWriter& w, const FrameRecord& frame) {
  w.begin_object();
  w.field("class", "FRAME");
  w.field("seq", frame.seq);
  w.field("t", frame.t_s);
  w.field("position", frame.position_incr);
  w.field("position_px", frame.position_px);
  w.field("position_sigma", frame.position_sigma_incr);
  w.field("camera_shift_px", frame.camera_shift_px);
  if (!frame.scale.empty()) w.field("scale", frame.scale);
  if (!frame.scale_reason.empty()) w.field("scale_reason", frame.scale_reason);
  if (!frame.reason.empty()) w.field("reason", frame.reason);
  if (!frame.measurement.empty()) w.field("measurement", frame.measurement.view());
  if (frame.frames_lost) w.field("frames_lost", *frame.frames_lost);
  write_fit_members(w, frame.fit);
  w.end_object();
  w.end_line();
}

void write_info_members(JsonWriter& w, const MeasurementInfo& info, bool with_readings) {
  w.field("id", info.id.view());
  w.field("kind", core::fit::to_string(info.kind));
  w.field("started", info.started_utc);
  write_metadata_members(w, info.metadata, with_readings);
  write_context_members(w, info.context);
  if (info.readings_fit) write_readings_fit_members(w, *info.readings_fit, !info.metadata.w1k_rad_s);
}

void write_metadata_members(JsonWriter& w, const MeasurementMetadata& m, bool with_readings) {
  write_reading(w, "alpha_s", "alpha_s_sigma", m.alpha_s_gon);
  write_reading(w, "z", "z_sigma", m.z_gon);
  write_reading(w, "w1k", "w1k_sigma", m.w1k_rad_s);
  if (!m.notes.empty()) {
    w.field("note", m.note_text());
    w.key("notes").begin_array();
    for (const Note& n : m.notes) {
      w.begin_object();
      if (!n.utc.empty()) w.field("utc", n.utc);
      w.field("text", n.text);
      w.end_object();
    }
    w.end_array();
  }
  if (with_readings && !m.readings.empty()) {
    w.key("circle_readings").begin_array();
    for (const CircleReading& r : m.readings) w.begin_array().value(r.t_s).value(r.hz_gon).end_array();
    w.end_array();
  }
}

void write_context_members(JsonWriter& w, const MeasurementContext& c) {
  w.field("latitude_deg", c.latitude_deg);
  w.field("reading_sigma_gon", c.reading_sigma_gon);
  if (c.scale) {
    w.key("scale").begin_object();
    w.field("zero_px", c.scale->zero_px);
    w.field("px_per_incr", c.scale->px_per_incr);
    w.field("sign", c.scale->sign);
    w.field("compensate_camera_shift", c.scale->compensate_camera_shift);
    w.field("mode", c.scale->mode);
    w.end_object();
  }
  if (!c.source.empty()) w.field("source", c.source);
  if (!c.camera.empty()) w.field("camera", c.camera);
}

void write_readings_fit_members(JsonWriter& w, const ReadingsFitFields& f, bool with_w1k) {
  w.field("readings", f.readings);
  w.field("readings_used", f.used);
  w.field("readings_rejected", f.rejected);
  if (!f.reason.empty()) w.field("readings_reason", f.reason);
  if (with_w1k && f.w1k_rad_s) {
    w.field("w1k", f.w1k_rad_s);
    w.field("w1k_sigma", f.w1k_sigma_rad_s);
    w.field("w1k_source", "readings");
  }
  w.field("readings_mean", f.mean_gon);
  w.field("readings_mean_sigma", f.mean_sigma_gon);
  w.field("readings_amplitude", f.amplitude_gon);
  w.field("readings_damping", f.damping_per_s);
  w.field("readings_residual_rms", f.residual_rms_gon);
}

void write_summary_members(JsonWriter& w, const SummaryRecord& summary) {
  write_info_members(w, summary.info, false);
  w.field("ended", summary.ended_utc);
  w.field("end", to_string(summary.end));
  w.field("t", summary.t_s);
  w.field("frames", summary.frames);
  w.field("frames_lost", summary.frames_lost);
  write_fit_members(w, summary.fit);
}

void write_summary(JsonWriter& w, const SummaryRecord& summary, std::string_view tag) {
  w.begin_object();
  w.field("class", "SUMMARY");
  if (!tag.empty()) w.field("tag", tag);
  write_summary_members(w, summary);
  w.end_object();
  w.end_line();
}

void write_measurement_event(JsonWriter& w, std::string_view event, const MeasurementInfo& info, std::string_view tag) {
  w.begin_object();
  w.field("class", "MEASUREMENT");
  if (!tag.empty()) w.field("tag", tag);
  w.field("event", event);
  write_info_members(w, info, false);
  w.end_object();
  w.end_line();
}

void write_version(JsonWriter& w, std::string_view tag) {
  w.begin_object();
  w.field("class", "VERSION");
  w.field("release", kRelease);
  w.field("proto_major", kProtoMajor);
  w.field("proto_minor", kProtoMinor);
  if (!tag.empty()) w.field("tag", tag);
  w.end_object();
  w.end_line();
}

void write_error(JsonWriter& w, std::string_view message, std::string_view tag) {
  w.begin_object();
  w.field("class", "ERROR");
  w.field("message", message);
  if (!tag.empty()) w.field("tag", tag);
  w.end_object();
  w.end_line();
}

void write_status(JsonWriter& w, const StatusRecord& status, std::string_view tag) {
  w.begin_object();
  w.field("class", "STATUS");
  w.field("release", kRelease);
  w.field("source", status.source);
  w.field("source_state", status.source_state);
  w.field("fps", status.fps);
  w.field("frames", status.frames);
  w.field("frames_lost", status.frames_lost);
  w.field("dropped", status.dropped);
  w.field("clients", status.clients);
  w.field("uptime", status.uptime_s);
  w.field("journal", status.journal_ok ? "ok" : "failing");
  w.field("recovered", status.recovered);
  w.field("total_station", status.total_station.state);
  if (!status.total_station.reason.empty()) w.field("total_station_reason", status.total_station.reason);
  if (!status.total_station.instrument.empty()) {
    w.field("total_station_instrument", status.total_station.instrument);
    w.field("total_station_sigma", status.total_station.reading_sigma_gon);
  }
  if (!tag.empty()) w.field("tag", tag);
  if (status.measurement) {
    w.field("measurement", status.measurement->id.view());
    w.field("kind", core::fit::to_string(status.measurement->kind));
    w.field("started", status.measurement->started_utc);
  }
  if (status.latest) {
    const FrameRecord& f = *status.latest;
    w.field("seq", f.seq);
    w.field("t", f.t_s);
    w.field("position", f.position_incr);
    w.field("position_px", f.position_px);
    w.field("camera_shift_px", f.camera_shift_px);
    if (!f.scale.empty()) w.field("scale", f.scale);
    if (!f.scale_reason.empty()) w.field("scale_reason", f.scale_reason);
    if (!f.scale_model.empty()) w.field("scale_model", f.scale_model);
    w.field("scale_ticks", f.scale_ticks);
    w.field("scale_zero_offset_px", f.scale_zero_offset_px);
    w.field("scale_pitch_ratio", f.scale_pitch_ratio);
    if (!f.reason.empty()) w.field("reason", f.reason);
    write_fit_members(w, f.fit);
  } else {
    w.field("state", to_string(FitState::idle));
  }
  w.end_object();
  w.end_line();
}

void write_watch(JsonWriter& w, bool enable, std::int64_t decimate, std::string_view tag) {
  w.begin_object();
  w.field("class", "WATCH");
  w.field("enable", enable);
  w.field("decimate", decimate);
  if (!tag.empty()) w.field("tag", tag);
  w.end_object();
  w.end_line();
}

void write_dropped(JsonWriter& w, std::int64_t records) {
  w.begin_object();
  w.field("class", "DROPPED");
  w.field("records", records);
  w.end_object();
  w.end_line();
}

}  // namespace gyrod::daemon
