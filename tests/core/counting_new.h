// Replaces the global operator new of the test program that includes it (include it
// in one file of the program only) with one that counts its calls, for tests that
// a steady-state frame allocates nothing, or nothing large.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace saa::alloc_count {
// A request this large is an image's (a 320 x 240 float image is 300 KB) or a point
// cloud's buffer, never one of a decision's small cell lists.
inline constexpr std::size_t kLargeAllocation = 64 * 1024;
inline std::atomic<long> g_allocations{0};        // operator new calls so far
inline std::atomic<long> g_large_allocations{0};  // ... of at least kLargeAllocation bytes
}  // namespace saa::alloc_count

// GCC 12 flags free() of operator new's memory, which is malloc's here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

// The replaceable global forms; the rest (arrays, nothrow) forward to these.
void* operator new(std::size_t n) {
  ++saa::alloc_count::g_allocations;
  if (n >= saa::alloc_count::kLargeAllocation) ++saa::alloc_count::g_large_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
