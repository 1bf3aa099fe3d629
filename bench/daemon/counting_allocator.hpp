#pragma once
// Replaces the global operator new/delete of the benchmark binary with ones that
// count every heap allocation, so a benchmark can report allocations per frame.

#include <cstdint>

namespace gyrod::bench {

/// Heap allocations (operator new) of the whole process so far.
[[nodiscard]] std::uint64_t allocation_count();

}  // namespace gyrod::bench
