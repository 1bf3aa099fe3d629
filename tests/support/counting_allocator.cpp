#include "tests/support/counting_allocator.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

// The replacements are in a file of their own, with no new-expression in it: GCC would
// otherwise pair these malloc/free calls with the new/delete expressions it inlines
// and warn about a mismatch that is not one.
// NOLINTBEGIN(cppcoreguidelines-no-malloc): the point of this file

namespace {

std::atomic<std::uint64_t> g_process{0};
// Plain thread_locals with constant initialisation: no TLS constructor runs inside
// operator new, so the first allocation of a new thread is counted like any other.
thread_local std::uint64_t t_thread = 0;
thread_local int t_uncounted_depth = 0;

void count() noexcept {
  ++t_thread;
  if (t_uncounted_depth == 0) g_process.fetch_add(1, std::memory_order_relaxed);
}

void* allocate(std::size_t size) {
  count();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* allocate_aligned(std::size_t size, std::align_val_t alignment) {
  count();
  const auto a = static_cast<std::size_t>(alignment);
  // aligned_alloc wants a multiple of the alignment (and not 0).
  if (void* p = std::aligned_alloc(a, size == 0 ? a : (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}

void release(void* p) noexcept {
  std::free(p);
}

}  // namespace

namespace gyrod::testing {

std::uint64_t allocation_count() noexcept {
  return g_process.load(std::memory_order_relaxed);
}

std::uint64_t thread_allocation_count() noexcept {
  return t_thread;
}

UncountedThreadScope::UncountedThreadScope() noexcept {
  ++t_uncounted_depth;
}

UncountedThreadScope::~UncountedThreadScope() {
  --t_uncounted_depth;
}

}  // namespace gyrod::testing

void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t alignment) {
  return allocate_aligned(size, alignment);
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return allocate_aligned(size, alignment);
}
void* operator new(std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return allocate_aligned(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t alignment, const std::nothrow_t&) noexcept {
  try {
    return allocate_aligned(size, alignment);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept {
  release(p);
}
void operator delete[](void* p) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  release(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  release(p);
}
// NOLINTEND(cppcoreguidelines-no-malloc)
