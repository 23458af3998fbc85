// The library's one parallel loop (core/util/parallel.h): every index exactly once, thread ids
// within range, and an exception in any chunk reaches the caller instead of terminating.
#include "core/util/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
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

}  // namespace
}  // namespace remesh
