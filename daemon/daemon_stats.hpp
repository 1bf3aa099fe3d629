#pragma once
// Counters the threads share: each is written by one thread and read by the others
// (STATUS, sd_notify STATUS=, the watchdog). Relaxed atomics: they are statistics,
// nothing is synchronised through them.

#include <atomic>
#include <cstdint>

#include "daemon/records.hpp"
#include "daemon/total_station_status.hpp"

namespace gyrod::daemon {

/// The source's state as the pipeline reports it.
enum class SourceState { starting, streaming, waiting, ended, failed };
[[nodiscard]] const char* to_string(SourceState state);

struct DaemonStats {
  std::atomic<std::uint64_t> frames{0};       ///< frames processed since start (processing thread)
  std::atomic<std::uint64_t> frames_lost{0};  ///< lost by the source so far (processing thread)
  std::atomic<double> fps{0.0};               ///< processed frames per second, last second (main thread)
  std::atomic<SourceState> source_state{SourceState::starting};
  std::atomic<std::uint64_t> socket_loops{0};     ///< socket thread's event-loop iterations (watchdog)
  std::atomic<std::uint64_t> journal_dropped{0};  ///< journal records that did not fit the journal queue
  std::atomic<bool> journal_failed{
      false};  ///< now: the journal cannot write, or lost records of the running measurement
  std::atomic<std::uint64_t> recovered{0};          ///< measurements recovered from the journal at start
  std::atomic<FitState> fit_state{FitState::idle};  ///< of the running measurement (processing thread)
  std::atomic<std::uint64_t> clients{0};            ///< connected socket clients (socket thread)
  std::atomic<bool> measuring{false};               ///< a measurement runs (processing thread)
  std::atomic<std::int64_t> pointer_seen_ns{-1};    ///< steady-clock time of the last frame with a pointer
  TotalStationStatusBoard total_station;            ///< the link's thread writes it (daemon/total_station_link.hpp)
};

}  // namespace gyrod::daemon
