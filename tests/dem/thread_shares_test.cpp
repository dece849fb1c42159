// The split of the force passes between threads (ThreadShares, dem/src/parallel_for.h): shares
// learnt from each thread's time move towards the threads' speeds, and any split leaves every
// item to exactly one thread, so a run's bits do not depend on it (the Determinism tests hold
// 1 against 2 threads).
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "parallel_for.h"

namespace dem = silosense::dem;

// Thread 1 runs at half the speed of thread 0: the balanced split gives thread 0 two thirds.
TEST(ThreadShares, LearnTheThreadsSpeeds) {
  dem::ThreadShares shares;
  shares.fit(2);
  EXPECT_DOUBLE_EQ(shares.share[0], 0.5);
  for (int k = 0; k < 200; ++k) {
    const double work0 = shares.share[0], work1 = shares.share[1];
    shares.learn({work0 / 2.0, work1 / 1.0});  // seconds: work / speed
  }
  EXPECT_NEAR(shares.share[0], 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(shares.share[0] + shares.share[1], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(shares.start(0), 0.0);
  EXPECT_NEAR(shares.start(1), 2.0 / 3.0, 1e-6);
  EXPECT_DOUBLE_EQ(shares.start(2), 1.0);
  // No timing (a thread that had nothing to do) leaves the shares as they are.
  const std::vector<double> before = shares.share;
  shares.learn({0.0, 1.0});
  EXPECT_EQ(shares.share, before);
}

// Uneven shares of a weighted loop still give every item to exactly one thread.
TEST(ThreadShares, UnevenSplitCoversEveryItemOnce) {
  const std::size_t n = 5000;
  std::vector<std::size_t> prefix(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + 1 + i % 7;
  auto work = [&](std::size_t i) { return prefix[i]; };
  dem::ThreadShares a, b;
  a.share = {0.8, 0.2};
  b.share = {0.3, 0.7};
  std::vector<int> first(n, 0), second(n, 0);
  std::vector<std::size_t> ends(2, 0);
  dem::parallel_two_loops_weighted(
      2, n, work,
      [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) ++first[i];
        ends[lo == 0 ? 0 : 1] = hi;
      },
      work, [&](std::size_t i) { ++second[i]; }, a, b);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(first[i], 1) << i;
    ASSERT_EQ(second[i], 1) << i;
  }
  // The first thread's range ends where 80 % of the first loop's work is done.
  EXPECT_EQ(ends[1], n);
  EXPECT_NEAR(static_cast<double>(prefix[ends[0]]) / static_cast<double>(prefix[n]), 0.8, 1e-3);
}
