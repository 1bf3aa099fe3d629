#include "daemon/processing_loop.hpp"

#include <algorithm>

#include <sys/stat.h>

#include "daemon/json_writer.hpp"
#include "daemon/log.hpp"
#include "daemon/measurement_annotation.hpp"
#include "daemon/measurement_context.hpp"
#include "daemon/record_serializer.hpp"
#include "daemon/utc_time.hpp"

namespace gyrod::daemon {

namespace {
constexpr std::chrono::milliseconds kStepTimeout{100};  // bounds the reaction to commands and stop
}

ProcessingLoop::ProcessingLoop(const config::Config& config, Pipeline& pipeline, Publisher& publisher, Journal* journal,
                               Handoff<Command>* commands, DaemonStats& stats, Heartbeat& heartbeat,
                               FrameRecorder* recorder, TotalStationLink* total_station)
    : config_(config),
      pipeline_(pipeline),
      publisher_(publisher),
      journal_(journal),
      commands_(commands),
      stats_(stats),
      heartbeat_(heartbeat),
      ids_([journal](const MeasurementId& id) {
        // A file of that name (an earlier run's measurement) takes the id.
        struct stat st {};
        return journal != nullptr && ::lstat(journal->path_of(id).c_str(), &st) == 0;
      }),
      recorder_(recorder),
      link_(total_station) {}

void ProcessingLoop::reply_error(ClientId client, const std::string& tag, const std::string& message) {
  JsonWriter w(512);
  write_error(w, message, tag);
  publisher_.reply(DirectReply{client, std::string(w.view())});
}

bool ProcessingLoop::begin(MeasurementKind kind, const MeasurementMetadata& metadata, ClientId requester,
                           const std::string& tag) {
  if (running_) {
    reply_error(requester, tag,
                "START: measurement " + std::string(running_->info.id.view()) + " is running; STOP it first");
    return false;
  }
  Running r;
  r.info.id = ids_.next(kind, std::chrono::system_clock::now());
  r.info.kind = kind;
  r.info.started_utc = utc_iso8601(std::chrono::system_clock::now());
  r.info.context = measurement_context(config_, pipeline_.capture_metadata());
  annotate(r.info, stamped(metadata));
  // Frames lost after the last frame processed count, whether or not a good frame
  // follows them. Not the capture's live count: it runs ahead of the queue, and frames
  // it lost behind frames still queued for this measurement belong to it.
  r.lost_at_start = source_frames_lost_;
  MeasurementSetup setup{r.info, config_.fit.of(kind), config_.fit.target_sigma_incr, config_.fit.robust};
  pipeline_.begin_measurement(setup);
  if (journal_ != nullptr) journal_->open(r.info);
  publisher_.started(MeasurementStarted{r.info, requester, tag});
  log::info("measurement %.*s (%s) started", static_cast<int>(r.info.id.view().size()), r.info.id.view().data(),
            std::string(core::fit::to_string(kind)).c_str());
  running_ = std::move(r);
  stats_.measuring = true;
  link_started(running_->info, metadata);
  return true;
}

void ProcessingLoop::end(EndReason reason, const MeasurementMetadata& extra, ClientId requester,
                         const std::string& tag) {
  if (!running_) {
    reply_error(requester, tag, "STOP: no measurement is running");
    return;
  }
  Running r = std::move(*running_);
  running_.reset();
  const MeasurementMetadata stamped_extra = stamped(extra);
  annotate(r.info, stamped_extra);
  SummaryRecord s;
  s.info = r.info;
  s.ended_utc = utc_iso8601(std::chrono::system_clock::now());
  s.t_s = r.last_t_s;
  s.frames = r.frames;
  s.frames_lost = r.lost;
  if (const auto lost = pipeline_.source_frames_lost()) {
    s.frames_lost = std::max(s.frames_lost, *lost - r.lost_at_start);  // e.g. corrupt frames at the end
  }
  s.end = reason;
  s.fit = pipeline_.end_measurement();
  link_ended(s.info, extra);
  if (journal_ != nullptr) {
    if (!stamped_extra.empty()) journal_->meta(r.info.id, stamped_extra);
    journal_->close(s);
  }
  log::info("measurement %.*s ended (%s): %lld frames, %lld lost, state %s", static_cast<int>(r.info.id.view().size()),
            r.info.id.view().data(), to_string(reason), static_cast<long long>(s.frames),
            static_cast<long long>(s.frames_lost), to_string(s.fit.state));
  const MeasurementId ended_id = s.info.id;
  publisher_.ended(MeasurementEnded{std::move(s), requester, tag});
  stats_.measuring = false;
  stats_.fit_state = FitState::idle;
  if (tie_ && tie_->id == ended_id) {  // the recording that began it ends with it
    tie_.reset();
    if (recorder_ != nullptr) recorder_->stop_recording(recording_end_of(reason), requester, tag);
  }
}

void ProcessingLoop::handle_commands() {
  if (commands_ == nullptr) return;
  Command command;
  while (commands_->try_pop(command)) {
    std::visit(
        [&](auto& body) {
          using T = std::decay_t<decltype(body)>;
          if constexpr (std::is_same_v<T, StartRequest>) {
            (void)begin(body.kind, body.metadata, command.client, command.tag);
          } else if constexpr (std::is_same_v<T, StopRequest>) {
            end(EndReason::stopped, body.metadata, command.client, command.tag);
          } else if constexpr (std::is_same_v<T, AnnotateRequest>) {
            note_typed(MeasurementId(body.id), body.metadata);
            apply_annotation(MeasurementId(body.id), stamped(body.metadata), "ANNOTATE", command.client, command.tag);
          } else if constexpr (std::is_same_v<T, ReadingRequest>) {
            handle_reading(body, command.client, command.tag);
          } else if constexpr (std::is_same_v<T, RecordRequest>) {
            handle_record(body, command.client, command.tag);
          } else if constexpr (std::is_same_v<T, SnapshotRequest>) {
            handle_snapshot(body, command.client, command.tag);
          } else if constexpr (std::is_same_v<T, TargetRequest>) {
            handle_target(body, command.client, command.tag);
          }
        },
        command.body);
  }
  // A recording stopped by a command stops before the next frame, with its measurement.
  service_recorder();
}

MeasurementMetadata ProcessingLoop::stamped(MeasurementMetadata metadata) const {
  const std::string now = utc_iso8601(std::chrono::system_clock::now());
  for (Note& n : metadata.notes) {
    if (n.utc.empty()) n.utc = now;
  }
  return metadata;
}

void ProcessingLoop::apply_annotation(const MeasurementId& id, const MeasurementMetadata& delta, const char* cls,
                                      ClientId client, const std::string& tag) {
  if (running_ && running_->info.id == id) {
    if (const std::string problem = annotation_problem(running_->info, delta); !problem.empty()) {
      reply_error(client, tag, std::string(cls) + ": " + problem);
      return;
    }
    annotate(running_->info, delta);
  }
  if (journal_ != nullptr) journal_->meta(id, delta);
  publisher_.annotated(MeasurementAnnotated{id, delta, client, tag});
}

void ProcessingLoop::handle_reading(const ReadingRequest& request, ClientId client, const std::string& tag) {
  MeasurementMetadata delta;
  delta.readings = request.readings;
  if (request.readings.empty()) {
    std::optional<double> t_s = request.t_s;
    if (!t_s && running_) {
      // gyrod's clock on the measurement's axis: the latest frame's t plus the time since it came.
      const double since_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - running_->last_frame_at).count();
      t_s = running_->last_t_s.value_or(0.0) + (running_->last_t_s ? since_s : 0.0);
    }
    if (!t_s) {
      reply_error(client, tag, "READING: the measurement has ended: give the reading's \"t\"");
      return;
    }
    delta.readings.push_back(CircleReading{*t_s, request.hz_gon});
  }
  apply_annotation(MeasurementId(request.id.value_or("")), delta, "READING", client, tag);
}

void ProcessingLoop::on_frame(PipelineFrame& frame) {
  FrameRecord& record = frame.record;
  source_frames_lost_ = frame.source_frames_lost;
  stats_.frames.fetch_add(1, std::memory_order_relaxed);
  stats_.frames_lost.store(static_cast<std::uint64_t>(frame.source_frames_lost), std::memory_order_relaxed);
  if (record.position_incr) {
    stats_.pointer_seen_ns.store(std::chrono::steady_clock::now().time_since_epoch().count(),
                                 std::memory_order_relaxed);
  }
  if (running_) {
    Running& r = *running_;
    ++r.frames;
    r.lost = std::max(r.lost, frame.source_frames_lost - r.lost_at_start);
    r.last_t_s = record.t_s;
    r.last_frame_at = std::chrono::steady_clock::now();
    record.measurement = r.info.id;
    record.frames_lost = r.lost;
    stats_.fit_state.store(record.fit.state, std::memory_order_relaxed);
    if (journal_ != nullptr) journal_->sample(record);
  } else {
    record.measurement = MeasurementId();
    record.frames_lost.reset();
  }
  publisher_.frame(record);
  if (frame.fit_event && running_) publish_fit_event(*frame.fit_event, running_->info.id);
}

void ProcessingLoop::publish_fit_event(FitEventRecord& event, const MeasurementId& id) {
  // Never silence: on the socket, in the journal and in the log.
  event.measurement = id;
  publisher_.fit_event(event);
  if (journal_ != nullptr) journal_->fit_event(event);
  log::warning("measurement %.*s: fit %s at t = %.1f s: %.*s", static_cast<int>(id.view().size()), id.view().data(),
               event.event, event.t_s.value_or(0.0), static_cast<int>(event.message.view().size()),
               event.message.view().data());
}

void ProcessingLoop::run() {
  if (config_.measurement.autostart_for(config_.source.kind)) begin(config_.measurement.kind, {}, 0, "");
  PipelineFrame frame;
  bool stream_ended = false;
  try {
    while (!stop_.load()) {
      handle_commands();
      service_link();
      const StepResult step = pipeline_.next(kStepTimeout, frame);
      heartbeat_.processing.fetch_add(1, std::memory_order_relaxed);
      stats_.source_state.store(pipeline_.source_state(), std::memory_order_relaxed);
      if (step == StepResult::frame) {
        on_frame(frame);
        service_recorder();  // a recording that reached its limit ends its measurement with this frame
      } else if (step == StepResult::end_of_stream) {
        stream_ended = true;
        break;
      } else {
        service_recorder();
        publisher_.idle();
      }
      if (!publisher_.healthy()) {
        log::error("records can no longer be delivered (the reader of --stdout went away); stopping");
        publisher_failed_ = true;
        break;
      }
    }
  } catch (...) {
    // The pipeline cannot go on: keep what the measurement has.
    if (running_) end(EndReason::source_lost, {}, 0, "");
    finish_recorder(RecordingEnd::source_lost);
    publisher_.idle();
    throw;
  }
  if (running_) end(stream_ended ? EndReason::end_of_stream : EndReason::shutdown, {}, 0, "");
  finish_recorder(stream_ended ? RecordingEnd::end_of_stream : RecordingEnd::shutdown);
  publisher_.idle();
}

}  // namespace gyrod::daemon
