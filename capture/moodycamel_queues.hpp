#pragma once
// The one place that includes moodycamel's lock-free queues (Debian's
// libreaderwriterqueue-dev): capture/frame_queue.hpp and daemon/handoff.hpp both come
// through here, so that every translation unit sees the same ThreadSanitizer
// annotations, whichever header it includes first.
//
// ThreadSanitizer does not understand the standalone fences the queues use; the library
// annotates them for TSan only where __has_feature exists (clang, GCC 14+). GCC 12
// defines __SANITIZE_THREAD__ instead: give it the same annotations, and silence GCC's
// -Wtsan note about the fences, which the annotations now cover.

#if defined(__SANITIZE_THREAD__) && !defined(AE_TSAN_ANNOTATE_RELEASE)
extern "C" void AnnotateHappensBefore(const char*, int, void*);
extern "C" void AnnotateHappensAfter(const char*, int, void*);
namespace gyrod::capture::detail {
inline int tsan_fence_token;
}
#define AE_TSAN_ANNOTATE_RELEASE() \
  AnnotateHappensBefore(__FILE__, __LINE__, static_cast<void*>(&::gyrod::capture::detail::tsan_fence_token))
#define AE_TSAN_ANNOTATE_ACQUIRE() \
  AnnotateHappensAfter(__FILE__, __LINE__, static_cast<void*>(&::gyrod::capture::detail::tsan_fence_token))
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wtsan"
#include <readerwriterqueue/readerwritercircularbuffer.h>
#include <readerwriterqueue/readerwriterqueue.h>
#pragma GCC diagnostic pop
#else
#include <readerwriterqueue/readerwritercircularbuffer.h>
#include <readerwriterqueue/readerwriterqueue.h>
#endif
