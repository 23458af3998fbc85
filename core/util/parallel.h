#pragma once
/// @file parallel.h
/// The one parallel loop of the library (std::thread, no dependency): chunks of [0, n) handed
/// out dynamically to a few threads; the first exception a chunk throws is rethrown on the
/// calling thread after every thread has stopped (an exception escaping a std::thread would
/// terminate the process).

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace remesh {

/// Worker threads for a requested count: 0 = the hardware's threads (at least 1).
inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned h = std::thread::hardware_concurrency();
  return h ? static_cast<int>(h) : 1;
}

/// Calls fn(begin, end, thread_id) on the chunks [c * chunk, min(n, (c + 1) * chunk)) of
/// [0, n), with thread_id < resolve_threads(threads); inline when one thread or one chunk
/// suffices. Chunks are disjoint, so a body that writes only its own range is race-free.
template <class Fn>
void parallel_chunks(int64_t n, int threads, int64_t chunk, Fn&& fn) {
  chunk = std::max<int64_t>(chunk, 1);
  const int64_t nchunks = (n + chunk - 1) / chunk;
  const int t = static_cast<int>(std::clamp<int64_t>(resolve_threads(threads), 1, std::max<int64_t>(nchunks, 1)));
  if (t == 1) {
    for (int64_t c = 0; c < nchunks; ++c) fn(c * chunk, std::min(n, (c + 1) * chunk), 0);
    return;
  }
  std::atomic<int64_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int tid) {
    try {
      for (;;) {
        const int64_t c = next.fetch_add(1, std::memory_order_relaxed);
        if (c >= nchunks) break;
        fn(c * chunk, std::min(n, (c + 1) * chunk), tid);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(nchunks);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(t - 1));
  for (int i = 1; i < t; ++i) pool.emplace_back(worker, i);
  worker(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

/// body(begin, end) on about equal contiguous parts of [0, n), one per thread (ranges under
/// 512 items per thread run on fewer threads, serially below 1024).
template <class Body>
void parallel_for(int64_t n, int threads, const Body& body) {
  const int64_t t = std::min<int64_t>(resolve_threads(threads), std::max<int64_t>(1, n / 512));
  parallel_chunks(n, static_cast<int>(t), t <= 1 ? std::max<int64_t>(n, 1) : (n + t - 1) / t,
                  [&body](int64_t b, int64_t e, int) { body(b, e); });
}

}  // namespace remesh
