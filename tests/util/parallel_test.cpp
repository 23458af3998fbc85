// The library's one parallel loop (core/util/parallel.h): every index exactly once, thread ids
// within range, and an exception in any chunk reaches the caller instead of terminating; its
// threads are kept for later loops, and loops inside loops or on several threads at once
// neither deadlock nor share a thread id.
#include "core/util/parallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace remesh {
namespace {

TEST(Parallel, EveryIndexOnceWithAnyThreadCountAndChunk) {
  for (int threads : {0, 1, 2, 3, 8})
    for (int64_t n : {0, 1, 7, 1000, 5000}) {
      std::vector<std::atomic<int>> hits(static_cast<size_t>(n));
      parallel_chunks(n, threads, 64, [&](int64_t b, int64_t e, int tid) {
        EXPECT_GE(tid, 0);
        EXPECT_LT(tid, resolve_threads(threads));
        for (int64_t i = b; i < e; ++i) hits[static_cast<size_t>(i)]++;
      });
      for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << threads << " threads, n " << n;
      std::vector<std::atomic<int>> again(static_cast<size_t>(n));
      parallel_for(n, threads, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) again[static_cast<size_t>(i)]++;
      });
      for (const auto& h : again) ASSERT_EQ(h.load(), 1) << threads << " threads, n " << n;
    }
}

TEST(Parallel, AnExceptionInAChunkReachesTheCaller) {
  for (int threads : {1, 2, 4}) {
    EXPECT_THROW(parallel_for(100000, threads,
                              [](int64_t b, int64_t e) {
                                if (b <= 70000 && 70000 < e) throw std::runtime_error("chunk");
                              }),
                 std::runtime_error);
    EXPECT_THROW(parallel_chunks(1000, threads, 10,
                                 [](int64_t b, int64_t, int) {
                                   if (b == 500) throw std::invalid_argument("chunk 50");
                                 }),
                 std::invalid_argument);
  }
}

TEST(Parallel, LaterLoopsRunOnTheSameThreads) {
  // Helpers are started once, not per loop: a helper thread (thread id > 0) that took part in
  // one loop takes part in later ones, which a thread started for one loop cannot.
  thread_local int loops_here = 0;
  std::atomic<int> most{0};
  for (int loop = 0; loop < 50; ++loop) {
    parallel_chunks(16, 3, 1, [&](int64_t, int64_t, int tid) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      if (tid == 0) return;
      static thread_local int last_loop = -1;
      if (last_loop != loop) last_loop = loop, ++loops_here;
      for (int m = most.load(); loops_here > m && !most.compare_exchange_weak(m, loops_here);) {
      }
    });
  }
  EXPECT_GT(most.load(), 1);
}

TEST(Parallel, DefaultThreadsReachesTheChunksOnEveryThreadAndEndsWithItsScope) {
  const int hardware = resolve_threads(0);
  {
    const DefaultThreads scope(3);
    EXPECT_EQ(resolve_threads(0), 3);
    EXPECT_EQ(resolve_threads(5), 5);  // an explicit count still wins
    std::atomic<int> wrong{0}, helpers{0};
    parallel_chunks(64, 0, 1, [&](int64_t, int64_t, int tid) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      if (tid > 0) ++helpers;
      if (resolve_threads(0) != 3) ++wrong;  // what a loop inside a chunk would get
      EXPECT_LT(tid, 3);
    });
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_GT(helpers.load(), 0);
    {
      const DefaultThreads inner(0);  // 0 keeps the outer count
      EXPECT_EQ(resolve_threads(0), 3);
    }
  }
  EXPECT_EQ(resolve_threads(0), hardware);
  // A helper that ran a chunk under the scope does not keep it for the next loop.
  std::atomic<int> leaked{0};
  parallel_chunks(64, 4, 1, [&](int64_t, int64_t, int) {
    std::this_thread::sleep_for(std::chrono::microseconds(100));
    if (resolve_threads(0) != hardware) ++leaked;
  });
  EXPECT_EQ(leaked.load(), 0);
}

TEST(Parallel, NestedAndConcurrentLoopsFinishWithTheirOwnThreadIds) {
  // Four callers at once, each running a loop whose chunks run loops of their own: every index
  // of every loop once, and within one loop no thread id is used by two threads at a time
  // (per-thread scratch indexed by the id stays private).
  constexpr int kCallers = 4, kOuter = 40, kInner = 300;
  std::vector<std::vector<std::atomic<int>>> hits(kCallers * kOuter);
  for (auto& h : hits) h = std::vector<std::atomic<int>>(kInner);
  std::atomic<int> id_clashes{0};
  auto inner = [&](int slot) {
    std::vector<std::atomic<int>> busy(3);
    parallel_chunks(kInner, 3, 7, [&](int64_t b, int64_t e, int tid) {
      if (busy[static_cast<size_t>(tid)].fetch_add(1) != 0) ++id_clashes;
      for (int64_t i = b; i < e; ++i) hits[static_cast<size_t>(slot)][static_cast<size_t>(i)]++;
      busy[static_cast<size_t>(tid)].fetch_sub(1);
    });
  };
  std::vector<std::thread> callers;
  for (int c = 0; c < kCallers; ++c)
    callers.emplace_back([&, c] {
      parallel_chunks(kOuter, 2, 1, [&](int64_t b, int64_t e, int) {
        for (int64_t o = b; o < e; ++o) inner(c * kOuter + static_cast<int>(o));
      });
    });
  for (auto& t : callers) t.join();
  EXPECT_EQ(id_clashes.load(), 0);
  for (const auto& h : hits)
    for (const auto& x : h) ASSERT_EQ(x.load(), 1);
}

// parallel_sort: std::sort's sequence on every thread count, with one part (short vectors),
// two, and an odd number of parts (merges of unequal runs), with a comparator of its own.
TEST(Parallel, SortGivesStdSortsSequenceOnAnyThreadCount) {
  std::mt19937_64 rng(7);
  for (const size_t n : {size_t{0}, size_t{1}, size_t{1000}, size_t{3 * 65536 + 5}, size_t{300001}}) {
    std::vector<std::pair<long long, int>> v(n);
    for (size_t i = 0; i < n; ++i) v[i] = {static_cast<long long>(rng() % 5000), static_cast<int>(i)};
    auto expected = v;
    std::sort(expected.begin(), expected.end());
    auto descending = v;
    std::sort(descending.begin(), descending.end(), std::greater<>());
    for (const int threads : {1, 2, 3, 5}) {
      auto got = v;
      parallel_sort(got, threads);
      EXPECT_EQ(got, expected) << n << " items, " << threads << " threads";
      got = v;
      parallel_sort(got, threads, std::greater<>());
      EXPECT_EQ(got, descending) << n << " items, " << threads << " threads, descending";
    }
  }
}

}  // namespace
}  // namespace remesh
