#pragma once
// Ctrl-C (SIGINT), SIGTERM and SIGHUP as a readable fd (a signalfd) instead of a
// handler, for the subcommands that wait on gyrod (watch, record): they poll it with
// the socket and end cleanly (restore the terminal, stop a recording, say why).
// Blocked while the object lives, restored after.

#include <signal.h>

#include "capture/unique_fd.hpp"

namespace gyrod::tools::gyroctl {

class InterruptSignals {
 public:
  InterruptSignals();  ///< throws SystemError
  ~InterruptSignals();
  InterruptSignals(const InterruptSignals&) = delete;
  InterruptSignals& operator=(const InterruptSignals&) = delete;

  [[nodiscard]] int fd() const { return fd_.get(); }
  /// The pending signal's number (consumes it), 0 if none.
  int take();

 private:
  sigset_t previous_{};
  capture::UniqueFd fd_;
};

}  // namespace gyrod::tools::gyroctl
