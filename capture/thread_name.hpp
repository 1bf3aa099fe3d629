#pragma once
// Names the calling thread after its job, so that `top -H -p $(pidof gyrod)`, `ps -L`
// and /proc/PID/task/TID/comm tell gyrod's threads apart (a new thread inherits its
// creator's name: without this every one would be "gyrod"). Header-only: two lines
// around pthread_setname_np.

#include <cstring>

#include <pthread.h>

#include "capture/log.hpp"

namespace gyrod::capture {

/// The kernel keeps 15 characters of a thread's name (TASK_COMM_LEN - 1).
inline constexpr std::size_t kMaxThreadNameChars = 15;

/// Names the calling thread `name` (at most kMaxThreadNameChars). Never fatal: a
/// failure is logged to `log` as a warning and the thread runs on under the name it
/// inherited, which changes nothing but what `top -H` shows.
inline void name_this_thread(const char* name, const LogSink& log) {
  const int error = ::pthread_setname_np(::pthread_self(), name);
  if (error != 0) {
    logf(log, LogLevel::warning, "cannot name a thread '%s' (at most %zu characters): %s", name, kMaxThreadNameChars,
         std::strerror(error));
  }
}

}  // namespace gyrod::capture
