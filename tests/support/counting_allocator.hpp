#pragma once
// Counts heap allocations, for the tests that prove "no allocation per frame" and the
// benches that report allocations per operation. Linking the gyrod_counting_allocator
// object library into an executable replaces that executable's global operator
// new/delete (every form) with ones that count and forward to malloc/free; nothing
// else links it, so the counting stays per executable.
//
// Counts only grow: measure a stretch of code as the difference of two readings.

#include <cstdint>

namespace gyrod::testing {

/// operator new calls so far by every thread of the process, except the calls a
/// thread made inside an UncountedThreadScope.
[[nodiscard]] std::uint64_t allocation_count() noexcept;

/// operator new calls so far by the calling thread (inside UncountedThreadScope too).
[[nodiscard]] std::uint64_t thread_allocation_count() noexcept;

/// While it lives, the calling thread's allocations stay out of allocation_count():
/// a test's own client thread next to the process it counts. Nestable.
class UncountedThreadScope {
 public:
  UncountedThreadScope() noexcept;
  ~UncountedThreadScope();
  UncountedThreadScope(const UncountedThreadScope&) = delete;
  UncountedThreadScope& operator=(const UncountedThreadScope&) = delete;
};

}  // namespace gyrod::testing
