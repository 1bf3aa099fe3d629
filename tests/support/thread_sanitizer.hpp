#pragma once
// Whether this test binary runs under ThreadSanitizer. The TSan stage of CI runs the
// tests labelled "threads" for their threads; a test case of such a binary that checks
// long single-threaded work (a readout's verdict over thousands of frames) costs minutes
// there for no thread coverage, and skips itself with GYROD_SKIP_UNDER_TSAN. The Release
// and ASan+UBSan stages run it in full.

#if defined(__SANITIZE_THREAD__)
#define GYROD_UNDER_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define GYROD_UNDER_THREAD_SANITIZER 1
#endif
#endif

#if defined(GYROD_UNDER_THREAD_SANITIZER)
/// Inside a TEST body: skips it under TSan, with `why` (what it checks that is not threads).
#define GYROD_SKIP_UNDER_TSAN(why) GTEST_SKIP() << "under ThreadSanitizer: " << (why) << "; Release and ASan run it"
#else
#define GYROD_SKIP_UNDER_TSAN(why) static_cast<void>(0)
#endif
