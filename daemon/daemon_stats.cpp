#include "daemon/daemon_stats.hpp"

namespace gyrod::daemon {

const char* to_string(SourceState state) {
  switch (state) {
    case SourceState::streaming:
      return "streaming";
    case SourceState::waiting:
      return "waiting";
    case SourceState::ended:
      return "ended";
    case SourceState::failed:
      return "failed";
    case SourceState::starting:
      break;
  }
  return "starting";
}

}  // namespace gyrod::daemon
