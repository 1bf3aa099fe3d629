#include "tools/gyroctl/interrupt_signals.hpp"

#include <cerrno>
#include <cstring>
#include <string>

#include <sys/signalfd.h>
#include <unistd.h>

#include "core/error.hpp"

namespace gyrod::tools::gyroctl {

InterruptSignals::InterruptSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  if (::sigprocmask(SIG_BLOCK, &set, &previous_) != 0) {
    throw SystemError(std::string("sigprocmask: ") + std::strerror(errno), errno);
  }
  fd_ = capture::UniqueFd(::signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK));
  if (!fd_) {
    const int e = errno;
    ::sigprocmask(SIG_SETMASK, &previous_, nullptr);
    throw SystemError(std::string("signalfd: ") + std::strerror(e), e);
  }
}

InterruptSignals::~InterruptSignals() {
  fd_.reset();
  ::sigprocmask(SIG_SETMASK, &previous_, nullptr);
}

int InterruptSignals::take() {
  signalfd_siginfo info{};
  if (::read(fd_.get(), &info, sizeof info) != static_cast<ssize_t>(sizeof info)) return 0;
  return static_cast<int>(info.ssi_signo);
}

}  // namespace gyrod::tools::gyroctl
