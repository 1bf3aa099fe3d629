#pragma once
// The one place measurement ids come from: "<UTC start, compact>-<kind>", or with
// "-2", "-3", ... when that id was handed out before. Every id this allocator issued is
// remembered, and `taken` (the journal: is there a file of that name?) is asked about
// the rest, so two measurements never share an id, however fast START/STOP follow one
// another (several in one second) and whether or not the journal thread has created
// the earlier file yet. Processing thread only.

#include <chrono>
#include <functional>
#include <string>
#include <unordered_set>

#include "daemon/records.hpp"

namespace gyrod::daemon {

class MeasurementIds {
 public:
  /// `taken`, if set, says whether an id is in use outside this allocator (e.g. a
  /// journal file left by an earlier run).
  explicit MeasurementIds(std::function<bool(const MeasurementId&)> taken = {});

  /// A new, never issued id for a measurement of `kind` starting at `now`.
  [[nodiscard]] MeasurementId next(config::MeasurementKind kind, std::chrono::system_clock::time_point now);

 private:
  std::function<bool(const MeasurementId&)> taken_;
  std::unordered_set<std::string> issued_;
};

}  // namespace gyrod::daemon
