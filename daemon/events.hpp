#pragma once
// What flows between gyrod's threads (docs/ARCHITECTURE.md):
//   processing thread --PublishEvent--> socket thread (Handoff; frames may be refused)
//   socket thread     --Command-------> processing thread (Handoff; polled every step)
// The processing thread owns the measurement state; the socket thread keeps a mirror
// of what it needs (running measurement, results list) from these events.

#include <cstdint>
#include <string>
#include <variant>

#include "daemon/records.hpp"
#include "daemon/request.hpp"

namespace gyrod::daemon {

/// Identifies a connected client (never reused while gyrod runs); 0: nobody.
using ClientId = std::uint64_t;

struct FrameEvent {
  FrameRecord frame;
};
struct MeasurementStarted {
  MeasurementInfo info;
  ClientId requester = 0;
  std::string tag;
};
struct MeasurementEnded {
  SummaryRecord summary;
  ClientId requester = 0;
  std::string tag;
};
/// Metadata of a result or of the running measurement changed (ANNOTATE, READING).
struct MeasurementAnnotated {
  MeasurementId id;
  MeasurementMetadata metadata;  ///< the fields to merge into the result's metadata
  ClientId requester = 0;
  std::string tag;
};
/// The fit says something once: to every watcher, never dropped.
struct FitEventPublished {
  FitEventRecord event;
};
/// A reply for one client only (e.g. an ERROR for a START while one is running).
struct DirectReply {
  ClientId client = 0;
  std::string line;  ///< one complete NDJSON line
};

using PublishEvent = std::variant<FrameEvent, MeasurementStarted, MeasurementEnded, MeasurementAnnotated,
                                  FitEventPublished, DirectReply>;

struct Command {
  ClientId client = 0;
  std::string tag;
  std::variant<StartRequest, StopRequest, AnnotateRequest, RecordRequest, SnapshotRequest, ReadingRequest,
               TargetRequest>
      body;
};

}  // namespace gyrod::daemon
