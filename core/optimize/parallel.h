#pragma once
/// @file parallel.h
/// Minimal static-partition parallel loop used by the optimizer and untangler.

#include <algorithm>
#include <cstdint>
#include <thread>
#include <vector>

namespace remesh::optimize {

/// Number of worker threads for a requested count (0 = hardware threads, at least 1).
inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned h = std::thread::hardware_concurrency();
  return h ? static_cast<int>(h) : 1;
}

/// Calls body(begin, end) on contiguous chunks of [0, n) from `threads` threads (the calling
/// thread takes the first chunk). Small ranges run serially.
template <class Body>
void parallel_for(int64_t n, int threads, const Body& body) {
  const int t = std::min<int64_t>(resolve_threads(threads), std::max<int64_t>(1, n / 512));
  if (t <= 1) {
    body(int64_t{0}, n);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  const int64_t chunk = (n + t - 1) / t;
  for (int i = 1; i < t; ++i) {
    const int64_t b = i * chunk, e = std::min(n, b + chunk);
    if (b < e) pool.emplace_back([&body, b, e] { body(b, e); });
  }
  body(int64_t{0}, std::min(n, chunk));
  for (auto& th : pool) th.join();
}

}  // namespace remesh::optimize
