// Replaces the global (unaligned) operator new/delete with a size-prefixed malloc so that live
// bytes can be counted. Aligned new is left to the library (it pairs with its own delete).
#include "tests/hostile/alloc_tracker.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {

constexpr size_t kHeader = alignof(std::max_align_t);
std::atomic<size_t> g_live{0};
std::atomic<size_t> g_peak{0};
std::atomic<size_t> g_largest{0};
std::atomic<size_t> g_base{0};

void* allocate(size_t n) {
  void* p = std::malloc(n + kHeader);
  if (p == nullptr) return nullptr;
  *static_cast<size_t*>(p) = n;
  const size_t live = g_live.fetch_add(n, std::memory_order_relaxed) + n;
  size_t peak = g_peak.load(std::memory_order_relaxed);
  while (live > peak && !g_peak.compare_exchange_weak(peak, live, std::memory_order_relaxed)) {
  }
  size_t big = g_largest.load(std::memory_order_relaxed);
  while (n > big && !g_largest.compare_exchange_weak(big, n, std::memory_order_relaxed)) {
  }
  return static_cast<char*>(p) + kHeader;
}

void release(void* q) noexcept {
  if (q == nullptr) return;
  void* p = static_cast<char*>(q) - kHeader;
  g_live.fetch_sub(*static_cast<size_t*>(p), std::memory_order_relaxed);
  std::free(p);
}

}  // namespace

void* operator new(size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return allocate(n); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, size_t) noexcept { release(p); }
void operator delete[](void* p, size_t) noexcept { release(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { release(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { release(p); }

namespace remesh::hostile {

AllocationScope::AllocationScope() {
  const size_t live = g_live.load();
  g_base.store(live);
  g_peak.store(live);
  g_largest.store(0);
}
AllocationScope::~AllocationScope() = default;
size_t AllocationScope::peak_bytes() const {
  const size_t p = g_peak.load(), b = g_base.load();
  return p > b ? p - b : 0;
}
size_t AllocationScope::largest_request() const { return g_largest.load(); }

}  // namespace remesh::hostile
