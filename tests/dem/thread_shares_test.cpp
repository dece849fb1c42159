// The split of the force passes between threads (ThreadShares, dem/src/parallel_for.h): shares
// learnt from each thread's time move towards the threads' speeds, and any split leaves every
// item to exactly one thread, so a run's bits do not depend on it (the Determinism tests hold
// 1 against 2 threads).
#include <gtest/gtest.h>

#include <algorithm>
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
  a.share = {0.75, 0.25};
  b.share = {0.3, 0.7};
  // The first thread starts on the chunks of 75 % of the first loop's work: they end there.
  const std::size_t chunks = dem::chunk_count(2, n);
  const std::vector<std::size_t> start = dem::first_chunks(a, chunks);
  ASSERT_EQ(start.size(), 3u);
  EXPECT_EQ(start[0], 0u);
  EXPECT_EQ(start[2], chunks);
  const std::size_t end0 = dem::work_fraction_start(
      n, static_cast<double>(start[1]) / static_cast<double>(chunks), work);
  EXPECT_NEAR(static_cast<double>(prefix[end0]) / static_cast<double>(prefix[n]), 0.75, 1e-3);
  std::vector<int> first(n, 0), second(n, 0);
  dem::parallel_two_loops_weighted(
      2, n, work,
      [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) ++first[i];
      },
      work,
      [&](std::size_t lo, std::size_t hi) {
        for (std::size_t i = lo; i < hi; ++i) ++second[i];
      },
      a, b);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(first[i], 1) << i;
    ASSERT_EQ(second[i], 1) << i;
  }
}

// parallel_block_sum (the energy guard's sums) gives the same bits on 1, 2 and 3 threads: terms
// of wildly different sizes make any change of summation order show in the last bits, and the
// result is the in-order sum of in-order sums of 1,024-item blocks.
TEST(ParallelBlockSum, SameBitsOnAnyThreadCount) {
  const std::size_t n = 5000;
  auto term = [](std::size_t i) {
    return (i % 7 == 0 ? 1e12 : 1.0) / static_cast<double>(i + 1) * (i % 2 ? -1.0 : 1.0);
  };
  double reference = 0.0;
  for (std::size_t lo = 0; lo < n; lo += 1024) {
    double block = 0.0;
    for (std::size_t i = lo; i < std::min(n, lo + 1024); ++i) block += term(i);
    reference += block;
  }
  double serial = 0.0;
  for (std::size_t i = 0; i < n; ++i) serial += term(i);
  EXPECT_NE(serial, reference);  // the terms do show a change of order
  for (int threads : {1, 2, 3}) {
    EXPECT_EQ(dem::parallel_block_sum<double>(threads, n, term), reference) << threads;
  }
  EXPECT_EQ(dem::parallel_block_sum<double>(2, 0, term), 0.0);
}
