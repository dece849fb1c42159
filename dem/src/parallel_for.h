#pragma once
// The one place the engine's threads appear (as Ceres' parallel_for.h), on thread_pool.h. A loop
// is cut into chunks that the threads claim as they go, so a thread the OS has descheduled holds
// the others up for one chunk, not for its whole share. Each index is handled by exactly one
// thread and writes only its own outputs, so results depend neither on the thread count nor on
// which thread ran which chunk. Max-reductions are exact, hence order-independent too; sums go
// by fixed blocks (parallel_block_sum).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "thread_pool.h"

namespace silosense::dem {

// Below this many items a parallel loop costs more than it saves; results are the same either
// way.
inline constexpr std::size_t kMinParallel = 512;
// A loop's chunks: at least kMinChunk items each (a claim costs about as much as a few items of
// the cheapest loop), at most kChunksPerThread per thread (enough to even out one thread
// descheduled or running slower; more only add claims).
inline constexpr std::size_t kMinChunk = 128;
inline constexpr std::size_t kChunksPerThread = 16;

inline std::size_t chunk_count(std::size_t team, std::size_t n) {
  return std::clamp(n / kMinChunk, team, kChunksPerThread * team);
}

namespace detail {
// A PoolLoop running `f(chunk, thread)`.
template <class F>
PoolLoop pool_loop(std::size_t chunks, F& f, const std::size_t* first = nullptr,
                   std::size_t* ran = nullptr) {
  PoolLoop loop;
  loop.chunks = chunks;
  loop.first = first;
  loop.ran = ran;
  loop.run = [](void* context, std::size_t chunk, std::size_t thread) {
    (*static_cast<F*>(context))(chunk, thread);
  };
  loop.context = const_cast<void*>(static_cast<const void*>(&f));
  return loop;
}
}  // namespace detail

template <class F>
void parallel_for(int threads, std::size_t n, F&& body) {
  if (threads <= 1 || n < kMinParallel) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  const std::size_t chunks = chunk_count(pool_team(threads), n);
  auto chunk = [&](std::size_t c, std::size_t) {
    for (std::size_t i = n * c / chunks, end = n * (c + 1) / chunks; i < end; ++i) body(i);
  };
  const PoolLoop loop = detail::pool_loop(chunks, chunk);
  run_pool_loops(threads, &loop, 1);
}

// The largest value(i) over [0, n), or 0 if none is larger (NaN values are passed over).
template <class F>
double parallel_max(int threads, std::size_t n, F&& value) {
  auto max_of = [&](std::size_t lo, std::size_t hi) {
    double result = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
      const double v = value(i);
      if (v > result) result = v;
    }
    return result;
  };
  if (threads <= 1 || n < kMinParallel) return max_of(0, n);
  const std::size_t chunks = chunk_count(pool_team(threads), n);
  std::vector<double> part(chunks, 0.0);
  auto chunk = [&](std::size_t c, std::size_t) {
    part[c] = max_of(n * c / chunks, n * (c + 1) / chunks);
  };
  const PoolLoop loop = detail::pool_loop(chunks, chunk);
  run_pool_loops(threads, &loop, 1);
  double result = 0.0;
  for (double v : part) result = std::max(result, v);
  return result;
}

// The sum of term(i) over [0, n), by fixed blocks of items: each block summed in order, then the
// blocks' sums in order, so the result is the same bits whatever the thread count. T is a value
// type with += (a double, or a small struct of sums) whose default is zero.
template <class T, class F>
T parallel_block_sum(int threads, std::size_t n, F&& term) {
  constexpr std::size_t kBlock = 1024;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<T> partial(blocks);
  auto block = [&](std::size_t b) {
    const std::size_t lo = b * kBlock;
    const std::size_t hi = std::min(n, lo + kBlock);
    T sum{};
    for (std::size_t i = lo; i < hi; ++i) sum += term(i);
    partial[b] = sum;
  };
  if (threads <= 1 || n < kMinParallel) {
    for (std::size_t b = 0; b < blocks; ++b) block(b);
  } else {
    const std::size_t chunks = std::min(blocks, kChunksPerThread * pool_team(threads));
    auto chunk = [&](std::size_t c, std::size_t) {
      for (std::size_t b = blocks * c / chunks; b < blocks * (c + 1) / chunks; ++b) block(b);
    };
    const PoolLoop loop = detail::pool_loop(chunks, chunk);
    run_pool_loops(threads, &loop, 1);
  }
  T total{};
  for (const T& x : partial) total += x;
  return total;
}

// Each thread's share of a loop's work, learnt from how much of it each got through the last
// times: the vCPUs of a shared machine need not run at one speed (this VM's two differed by
// 15-30 %), and a thread that starts on about what it will get through takes few chunks from
// the far end of another's (data the other's cache holds). Where the split falls changes which
// thread does an item, never what it computes.
struct ThreadShares {
  std::vector<double> share;  // sums to 1
  void fit(std::size_t threads) {
    if (share.size() != threads) share.assign(threads, 1.0 / static_cast<double>(threads));
  }
  // Where part `part` starts, as a fraction of the work.
  double start(std::size_t part) const {
    double f = 0.0;
    for (std::size_t t = 0; t < part && t < share.size(); ++t) f += share[t];
    return part >= share.size() ? 1.0 : f;
  }
  // Moves the shares a step towards the threads' measured speeds (share / seconds).
  void learn(const std::vector<double>& seconds) {
    double total = 0.0;
    std::vector<double> speed(share.size());
    for (std::size_t t = 0; t < share.size(); ++t) {
      if (!(seconds[t] > 0.0)) return;
      speed[t] = share[t] / seconds[t];
      total += speed[t];
    }
    const double floor = 0.25 / static_cast<double>(share.size());
    double sum = 0.0;
    for (std::size_t t = 0; t < share.size(); ++t) {
      share[t] = std::max(floor, 0.9 * share[t] + 0.1 * speed[t] / total);
      sum += share[t];
    }
    for (double& x : share) x /= sum;
  }
};

// The item where a fraction `at` of the work of [0, n) has been done: `work_before(i)` is the
// work of items [0, i), non-decreasing (a CSR prefix).
template <class Work>
std::size_t work_fraction_start(std::size_t n, double at, Work&& work_before) {
  if (at <= 0.0) return 0;
  if (at >= 1.0) return n;
  const double share = static_cast<double>(work_before(n)) * at;
  std::size_t lo = 0, hi = n;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (static_cast<double>(work_before(mid)) < share)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

// The chunks each thread starts with, by its share: thread t takes [first[t], first[t + 1]).
inline std::vector<std::size_t> first_chunks(const ThreadShares& shares, std::size_t chunks) {
  std::vector<std::size_t> first(shares.share.size() + 1);
  for (std::size_t t = 0; t < first.size(); ++t) {
    first[t] = static_cast<std::size_t>(std::lround(shares.start(t) * static_cast<double>(chunks)));
  }
  return first;
}

// Two loops over [0, n), the second after the first has finished everywhere, as one job of the
// pool. Each loop's chunks cover equal parts of its work (`work1`, `work2`: CSR prefixes) and
// each thread starts on a contiguous run of them sized by its share (`shares1`, `shares2`,
// learnt from how many chunks each thread ended up running). A body takes a chunk's range
// (lo, hi). Each item runs exactly once per loop, on one thread, so the results are those of two
// parallel_for calls.
template <class Work1, class Body1, class Work2, class Body2>
void parallel_two_loops_weighted(int threads, std::size_t n, Work1&& work1, Body1&& body1,
                                 Work2&& work2, Body2&& body2, ThreadShares& shares1,
                                 ThreadShares& shares2) {
  if (threads <= 1 || n < kMinParallel) {
    body1(std::size_t{0}, n);
    body2(std::size_t{0}, n);
    return;
  }
  const std::size_t team = pool_team(threads);
  const std::size_t chunks = chunk_count(team, n);
  shares1.fit(team);
  shares2.fit(team);
  const std::vector<std::size_t> first1 = first_chunks(shares1, chunks);
  const std::vector<std::size_t> first2 = first_chunks(shares2, chunks);
  std::vector<std::size_t> ran1(team, 0), ran2(team, 0);
  // Chunk c's edges, found in the chunk itself: the same expression for its neighbour's edge.
  auto edge = [&](std::size_t c, auto& work) {
    return work_fraction_start(n, static_cast<double>(c) / static_cast<double>(chunks), work);
  };
  auto chunk1 = [&](std::size_t c, std::size_t) { body1(edge(c, work1), edge(c + 1, work1)); };
  auto chunk2 = [&](std::size_t c, std::size_t) { body2(edge(c, work2), edge(c + 1, work2)); };
  const PoolLoop loops[2] = {detail::pool_loop(chunks, chunk1, first1.data(), ran1.data()),
                             detail::pool_loop(chunks, chunk2, first2.data(), ran2.data())};
  if (run_pool_loops(threads, loops, 2) != team) return;
  // A thread that ran a fraction f of equal chunks in the time they all took would have taken
  // share / f of that time for its share.
  auto seconds = [&](const ThreadShares& shares, const std::vector<std::size_t>& ran) {
    std::vector<double> s(team);
    for (std::size_t t = 0; t < team; ++t) {
      s[t] = ran[t] > 0 ? shares.share[t] / static_cast<double>(ran[t])
                        : std::numeric_limits<double>::infinity();
    }
    return s;
  };
  shares1.learn(seconds(shares1, ran1));
  shares2.learn(seconds(shares2, ran2));
}

}  // namespace silosense::dem
