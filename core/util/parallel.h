#pragma once
/// @file parallel.h
/// The one parallel loop of the library (std::thread, no dependency): chunks of [0, n) handed
/// out dynamically to a few threads; the first exception a chunk throws is rethrown on the
/// calling thread after every thread has stopped (an exception escaping a std::thread would
/// terminate the process).
///
/// The threads are not started per loop: a process-wide set of helper threads, started on
/// first use and grown to the largest count asked for, waits for loops to offer work. A loop
/// runs on its calling thread and on as many free helpers as it asks for; it never waits for a
/// helper that has not started, so loops called from inside a loop, or from several threads
/// at once, cannot deadlock (they run on fewer threads when the helpers are busy).

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace remesh {

namespace detail {
/// Runs work(0) on the calling thread and work(1) ... work(k) on k <= helpers of the
/// process's helper threads that are free meanwhile; returns once every copy started has
/// returned. `work` must not throw. Helper threads are started when first needed (at most
/// kMaxHelpers) and live until the process exits.
void run_on_helpers(int helpers, const std::function<void(int)>& work);
inline constexpr int kMaxHelpers = 63;

/// What a thread count of 0 means on this thread (0: the hardware's threads); DefaultThreads
/// sets it.
inline thread_local int default_threads = 0;
}  // namespace detail

/// Worker threads for a requested count: 0 = the default (DefaultThreads' count where one is
/// in scope, else the hardware's threads, at least 1).
inline int resolve_threads(int requested) {
  if (requested > 0) return requested;
  if (detail::default_threads > 0) return detail::default_threads;
  const unsigned h = std::thread::hardware_concurrency();
  return h ? static_cast<int>(h) : 1;
}

/// While it lives, a thread count of 0 means `threads` (when > 0) on this thread and in the
/// chunks of the loops it runs, on whichever thread they run: a job's thread count reaches
/// every loop of the library without each options struct carrying it.
class DefaultThreads {
 public:
  explicit DefaultThreads(int threads) : saved_(detail::default_threads) {
    if (threads > 0) detail::default_threads = threads;
  }
  ~DefaultThreads() { detail::default_threads = saved_; }
  DefaultThreads(const DefaultThreads&) = delete;
  DefaultThreads& operator=(const DefaultThreads&) = delete;

 private:
  int saved_;
};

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
  const int inherited = detail::default_threads;
  auto worker = [&](int tid) {
    const DefaultThreads scope(inherited);  // loops inside a chunk count as the caller's do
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
  detail::run_on_helpers(std::min(t - 1, detail::kMaxHelpers), worker);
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

/// Sorts v by `less` as std::sort does, on up to `threads` threads: equal parts sorted in
/// parallel, then merged in place. Where no two elements are equivalent the result is the
/// one sorted sequence, whatever the thread count (equivalent ones may come in any order).
template <class T, class Less = std::less<>>
void parallel_sort(std::vector<T>& v, int threads, Less less = {}) {
  constexpr int64_t kMinPart = 1 << 16;  // smaller parts are not worth a thread
  const auto n = static_cast<int64_t>(v.size());
  const int64_t parts = std::min<int64_t>(resolve_threads(threads), std::max<int64_t>(1, n / kMinPart));
  if (parts <= 1) {
    std::sort(v.begin(), v.end(), less);
    return;
  }
  const int64_t len = (n + parts - 1) / parts;
  parallel_chunks(n, static_cast<int>(parts), len, [&](int64_t b, int64_t e, int) {
    std::sort(v.begin() + b, v.begin() + e, less);
  });
  for (int64_t width = len; width < n; width *= 2)
    for (int64_t b = 0; b + width < n; b += 2 * width)
      std::inplace_merge(v.begin() + b, v.begin() + b + width, v.begin() + std::min(n, b + 2 * width), less);
}

}  // namespace remesh
