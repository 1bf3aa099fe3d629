// The counting allocator counts what the allocation tests rely on: every form of
// operator new, per thread and per process, and leaves an uncounted thread out of the
// process's count only.
#include "tests/support/counting_allocator.hpp"

#include <cstdint>
#include <memory>
#include <new>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace gyrod::testing {
namespace {

struct alignas(64) Aligned {
  char bytes[64];
};

// Makes `p` escape, so that the compiler cannot elide the allocation (it may drop a
// new/delete pair it sees through).
void escape(const void* p) {
  asm volatile("" : : "g"(p) : "memory");
}

// Allocations counted while `work` runs: {by the process, by this thread}.
template <typename Work>
std::pair<std::uint64_t, std::uint64_t> counted(Work&& work) {
  const std::uint64_t process = allocation_count();
  const std::uint64_t thread = thread_allocation_count();
  work();
  return {allocation_count() - process, thread_allocation_count() - thread};
}

TEST(CountingAllocator, CountsEveryFormOfNewOnThisThread) {
  const auto [process, thread] = counted([] {
    auto one = std::make_unique<int>(1);
    auto many = std::make_unique<int[]>(100);
    auto aligned = std::make_unique<Aligned>();
    std::unique_ptr<int> nothrow(new (std::nothrow) int(2));
    auto aligned_many = std::make_unique<Aligned[]>(3);
    for (const void* p : {static_cast<const void*>(one.get()), static_cast<const void*>(many.get()),
                          static_cast<const void*>(aligned.get()), static_cast<const void*>(nothrow.get()),
                          static_cast<const void*>(aligned_many.get())}) {
      ASSERT_NE(p, nullptr);
      escape(p);
    }
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(aligned.get()) % alignof(Aligned), 0u);
  });
  EXPECT_EQ(thread, 5u);
  EXPECT_GE(process, 5u);
}

TEST(CountingAllocator, OtherThreadsCountForTheProcessNotForThisThread) {
  std::uint64_t other = 0;
  const auto [process, thread] = counted([&] {
    std::thread([&] {
      const std::uint64_t before = thread_allocation_count();
      const std::vector<int> v(1000, 1);
      escape(v.data());
      other = thread_allocation_count() - before;
    }).join();
  });
  EXPECT_EQ(other, 1u);
  EXPECT_EQ(thread, 1u) << "std::thread's state, allocated by its creator";
  EXPECT_EQ(process, thread + other);
}

TEST(CountingAllocator, AnUncountedThreadIsLeftOutOfTheProcessCountOnly) {
  const auto [process, thread] = counted([] {
    const UncountedThreadScope outer;
    const UncountedThreadScope inner;  // nested
    const std::vector<int> v(10, 1);
    escape(v.data());
  });
  EXPECT_EQ(thread, 1u);
  EXPECT_EQ(process, 0u);
  EXPECT_EQ(counted([] {
              const std::vector<int> v(10, 1);
              escape(v.data());
            }).first,
            1u)
      << "counted again once the scopes ended";
}

}  // namespace
}  // namespace gyrod::testing
