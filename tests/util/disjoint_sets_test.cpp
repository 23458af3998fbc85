// core/util/disjoint_sets.h: sets merge transitively, the representative is the smallest
// element whatever the order of the unions, and long chains stay correct (path halving).
#include "core/util/disjoint_sets.h"

#include <gtest/gtest.h>

namespace remesh {
namespace {

TEST(DisjointSets, SingletonsThenMerges) {
  DisjointSets s(6);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(s.find(i), i);
  s.unite(4, 2);
  s.unite(5, 4);
  EXPECT_EQ(s.find(5), 2);
  EXPECT_EQ(s.find(4), 2);
  s.unite(3, 1);
  EXPECT_EQ(s.find(3), 1);
  EXPECT_NE(s.find(3), s.find(5));
  s.unite(5, 3);  // joins {1, 3} and {2, 4, 5}
  for (int i : {1, 2, 3, 4, 5}) EXPECT_EQ(s.find(i), 1);
  EXPECT_EQ(s.find(0), 0);
  s.unite(2, 2);  // same set: nothing changes
  EXPECT_EQ(s.find(2), 1);
}

TEST(DisjointSets, LongChainsInEitherDirection) {
  const int n = 100000;
  DisjointSets up(n), down(n);
  for (int i = 0; i + 1 < n; ++i) up.unite(i, i + 1);
  for (int i = n - 1; i > 0; --i) down.unite(i, i - 1);
  for (int i = 0; i < n; i += 997) {
    EXPECT_EQ(up.find(i), 0);
    EXPECT_EQ(down.find(i), 0);
  }
  DisjointSets none(0);  // an empty universe is fine
}

}  // namespace
}  // namespace remesh
