#pragma once
// Faults the simulated total station injects, as probabilities per request and unplugs
// at request counts; also parsed from text for drills and benches:
//   "timeout=0.02,garbage=0.02,busy=0.02,error=0.01,late=0.01,warning=0.01,unplug@500:1.5"
// timeout: the request is swallowed (no reply); garbage: noise, a truncated reply or a
// corrupt header instead of the reply; busy: GRC_TMC_BUSY (transient, the client
// retries); error: GRC_TMC_ANGLE_ERROR (an error the client reports); late: the reply
// comes `late_delay_s` after the request (after the client's timeout: stale); warning:
// GRC_TMC_ACCURACY_GUARANTEE with valid angles; unplug@N:S: after N requests the port
// disappears for S seconds (S 0: until replug()).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gyrod::link {

struct UnplugFault {
  std::uint64_t after_requests = 0;
  double seconds = 1.0;

  bool operator==(const UnplugFault&) const = default;
};

struct StationFaults {
  double timeout = 0.0;
  double garbage = 0.0;
  double busy = 0.0;
  double error = 0.0;
  double late = 0.0;
  double warning = 0.0;
  std::vector<UnplugFault> unplugs;

  bool operator==(const StationFaults&) const = default;
};

/// Throws InputError naming the bad item and the grammar.
[[nodiscard]] StationFaults parse_station_faults(std::string_view text);
[[nodiscard]] std::string to_string(const StationFaults& faults);

}  // namespace gyrod::link
