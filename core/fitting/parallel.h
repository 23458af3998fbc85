#pragma once
/// @file parallel.h
/// Minimal chunked parallel loop over [0, n) with std::thread (dynamic chunk scheduling).

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace remesh::fitting {

/// Calls fn(begin, end, thread_id) on the chunks [c*chunk, min(n, (c+1)*chunk)) of [0, n);
/// thread_id < threads. Runs inline when threads <= 1 or n <= chunk. The first exception
/// thrown by fn is rethrown.
template <class Fn>
void parallel_for(int n, int threads, int chunk, Fn&& fn) {
  chunk = std::max(chunk, 1);
  const int nchunks = (n + chunk - 1) / chunk;
  threads = std::clamp(threads, 1, std::max(nchunks, 1));
  if (threads == 1) {
    for (int c = 0; c < nchunks; ++c) fn(c * chunk, std::min(n, (c + 1) * chunk), 0);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&](int tid) {
    try {
      for (;;) {
        const int c = next.fetch_add(1, std::memory_order_relaxed);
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
  pool.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace remesh::fitting
