#include "tools/gyroctl/offline_evaluation.hpp"

#include <cerrno>
#include <optional>

#include "config/source_uri.hpp"
#include "core/error.hpp"
#include "daemon/events.hpp"
#include "daemon/handoff.hpp"
#include "daemon/journal.hpp"
#include "daemon/pipeline_factory.hpp"
#include "daemon/processing_loop.hpp"
#include "daemon/publisher.hpp"

namespace gyrod::tools::gyroctl {

namespace {

using namespace gyrod::daemon;

constexpr std::int64_t kProgressEveryFrames = 500;
// Journal events queued for its thread: the replay runs faster than real time.
constexpr std::size_t kJournalQueue = std::size_t{1} << 16;

// Keeps the result and any refusal; passes progress on.
class CollectingPublisher final : public Publisher {
 public:
  explicit CollectingPublisher(const EvaluationProgress& progress) : progress_(progress) {}
  void frame(const FrameRecord& frame) override {
    if (frame.measurement.empty() || !progress_.frames) return;
    if (++frames_ % kProgressEveryFrames == 0) progress_.frames(frames_, frame.t_s.value_or(0.0));
  }
  void started(MeasurementStarted) override {}
  void ended(MeasurementEnded event) override { summary = std::move(event.summary); }
  void annotated(MeasurementAnnotated) override {}
  void fit_event(const FitEventRecord&) override {}  // the SUMMARY carries the fit's verdict
  void reply(DirectReply reply) override { refusals += reply.line; }
  void idle() override {}

  std::optional<SummaryRecord> summary;
  std::string refusals;

 private:
  const EvaluationProgress& progress_;
  std::int64_t frames_ = 0;
};

}  // namespace

SummaryRecord evaluate_recording(const config::Config& base, const std::filesystem::path& source,
                                 const MeasurementMetadata& metadata, const std::filesystem::path& state_directory,
                                 const EvaluationProgress& progress) {
  config::Config config = base;
  config.source = config::parse_source_uri("replay:" + std::filesystem::absolute(source).string());
  config.source.speed = config::Pacing{config::Pacing::Mode::max, 1.0};
  config.measurement.autostart = false;  // begun by the START below, before the first frame
  config.journal.directory = state_directory.string();

  std::unique_ptr<Pipeline> pipeline = make_pipeline(config);
  DaemonStats stats;
  Heartbeat heartbeat;
  CollectingPublisher publisher(progress);
  Handoff<Command> commands(4);
  commands.push(Command{0, "", StartRequest{config.measurement.kind, metadata}});
  {
    Journal journal(config.journal.directory, std::chrono::duration<double>(config.journal.fsync_interval_s), stats,
                    kJournalQueue);
    ProcessingLoop loop(config, *pipeline, publisher, &journal, &commands, stats, heartbeat);
    pipeline->start(heartbeat);
    try {
      loop.run();
    } catch (...) {
      pipeline->stop();
      throw;
    }
    pipeline->stop();
  }  // the journal writes and syncs everything queued
  if (!publisher.refusals.empty()) throw InputError("gyrod's pipeline refused the measurement: " + publisher.refusals);
  if (!publisher.summary) throw InputError(source.string() + ": the replay ended without a measurement");
  if (stats.journal_failed.load()) {
    throw SystemError("the results store " + state_directory.string() + " could not be written", EIO);
  }
  if (stats.journal_dropped.load() > 0) {
    throw SystemError("the journal could not keep up with the replay (" + std::to_string(stats.journal_dropped.load()) +
                          " samples not journaled) in " + state_directory.string(),
                      EIO);
  }
  return *publisher.summary;
}

}  // namespace gyrod::tools::gyroctl
