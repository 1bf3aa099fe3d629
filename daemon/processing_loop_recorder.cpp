// The processing loop's side of RECORD and SNAPSHOT (docs/protocol.md): it hands the
// requests to the recorder (daemon/frame_recorder.hpp) and turns the recorder's events
// into replies. A recording started with "start" and its measurement are tied: the
// measurement begins with the first recorded frame and ends with the last, so a
// `gyrod --replay` of the file reproduces it bit for bit.
#include "daemon/json_writer.hpp"
#include "daemon/processing_loop.hpp"
#include "daemon/record_serializer.hpp"
#include "daemon/recorder_records.hpp"

namespace gyrod::daemon {

namespace {

constexpr std::chrono::milliseconds kRecorderFinish{2000};  // at the end: for the last recording's file

}  // namespace

RecordingEnd ProcessingLoop::recording_end_of(EndReason reason) {
  switch (reason) {
    case EndReason::end_of_stream:
      return RecordingEnd::end_of_stream;
    case EndReason::shutdown:
      return RecordingEnd::shutdown;
    case EndReason::source_lost:
      return RecordingEnd::source_lost;
    case EndReason::stopped:
    case EndReason::recovered:
      break;
  }
  return RecordingEnd::stopped;
}

void ProcessingLoop::handle_record(const RecordRequest& request, ClientId client, const std::string& tag) {
  if (recorder_ == nullptr) {
    reply_error(client, tag, "RECORD: this gyrod cannot record (no state directory, or a source without raw frames)");
    return;
  }
  if (!request.enable) {
    if (!recorder_->recording()) {
      reply_error(client, tag, "RECORD: no recording is running");
      return;
    }
    recorder_->stop_recording(RecordingEnd::stopped, client, tag);
    return;
  }
  if (request.start && running_) {
    reply_error(client, tag,
                "RECORD: \"start\": measurement " + std::string(running_->info.id.view()) +
                    " is running; STOP it first, or record without \"start\"");
    return;
  }
  std::string why;
  if (!recorder_->start_recording(request.file, {request.seconds, request.frames}, client, tag, why)) {
    reply_error(
        client, tag,
        "RECORD: " + why + (recorder_->recording() ? " (stop it with {\"class\":\"RECORD\",\"enable\":false})" : ""));
    return;
  }
  if (request.start) record_start_ = RecordStart{recorder_->recording_job(), *request.start, request.metadata};
}

void ProcessingLoop::handle_snapshot(const SnapshotRequest& request, ClientId client, const std::string& tag) {
  std::string why;
  if (recorder_ == nullptr) {
    reply_error(client, tag,
                "SNAPSHOT: this gyrod cannot write snapshots (no state directory, or a source without raw frames)");
  } else if (!recorder_->take_snapshot(request.file, client, tag, why)) {
    reply_error(client, tag, "SNAPSHOT: " + why);
  }
}

void ProcessingLoop::service_recorder() {
  if (recorder_ == nullptr) return;
  RecorderEvent event;
  while (recorder_->next_event(event)) on_recorder_event(event);
}

void ProcessingLoop::on_recorder_event(const RecorderEvent& e) {
  JsonWriter w(512);
  switch (e.kind) {
    case RecorderEvent::Kind::recording_started: {
      MeasurementId begun;
      if (record_start_ && record_start_->job == e.job) {
        const RecordStart start = std::move(*record_start_);
        record_start_.reset();
        if (running_) {  // started by someone else while the file was being created
          reply_error(e.client, e.tag,
                      "RECORD: measurement " + std::string(running_->info.id.view()) +
                          " started meanwhile; the recording was stopped");
          recorder_->stop_recording(RecordingEnd::stopped);
        } else if (begin(start.kind, start.metadata, e.client, e.tag)) {
          begun = running_->info.id;
          tie_ = Tie{e.job, begun};
        }
      }
      write_recording(w, e, e.tag, begun);
      publisher_.reply(DirectReply{e.client, std::string(w.view())});
      break;
    }
    case RecorderEvent::Kind::recording_refused:
      if (record_start_ && record_start_->job == e.job) record_start_.reset();
      reply_error(e.client, e.tag, "RECORD: " + e.message);
      break;
    case RecorderEvent::Kind::recording_stopping:
      if (tie_ && tie_->job == e.job) {  // its measurement ends with its last frame
        const MeasurementId id = tie_->id;
        tie_.reset();
        if (running_ && running_->info.id == id) end(EndReason::stopped, {}, e.client, "");
      }
      break;
    case RecorderEvent::Kind::recording_ended:
      write_recording(w, e, e.tag);
      publisher_.reply(DirectReply{e.client, std::string(w.view())});
      if (e.stop_client != 0 && e.stop_client != e.client) {
        w.clear();
        write_recording(w, e, e.stop_tag);
        publisher_.reply(DirectReply{e.stop_client, std::string(w.view())});
      }
      break;
    case RecorderEvent::Kind::snapshot_written:
      write_snapshot(w, e, e.tag);
      publisher_.reply(DirectReply{e.client, std::string(w.view())});
      break;
    case RecorderEvent::Kind::snapshot_failed:
      reply_error(e.client, e.tag, "SNAPSHOT: " + e.message);
      break;
  }
}

void ProcessingLoop::finish_recorder(RecordingEnd end) {
  if (recorder_ == nullptr) return;
  record_start_.reset();  // nothing begins any more
  recorder_->finish(end, kRecorderFinish, [this](const RecorderEvent& e) { on_recorder_event(e); });
}

}  // namespace gyrod::daemon
