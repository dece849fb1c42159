#pragma once
// The one place OpenMP appears (as Ceres' parallel_for.h). Static scheduling over indices: each
// index is handled by exactly one thread and writes only its own outputs, so results do not
// depend on the thread count. Max-reductions are exact, hence order-independent too.
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace silosense::dem {

// Below this many items a parallel region costs more than it saves (and spinning threads hurt
// on a shared machine); results are the same either way.
inline constexpr std::size_t kMinParallel = 512;

template <class F>
void parallel_for(int threads, std::size_t n, F&& body) {
  const auto count = static_cast<long long>(n);
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1 && n >= kMinParallel)
  for (long long i = 0; i < count; ++i) body(static_cast<std::size_t>(i));
}

template <class F>
double parallel_max(int threads, std::size_t n, F&& value) {
  const auto count = static_cast<long long>(n);
  double result = 0.0;
  // clang-format off
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : result) if (threads > 1 && n >= kMinParallel)
  // clang-format on
  for (long long i = 0; i < count; ++i) {
    const double v = value(static_cast<std::size_t>(i));
    if (v > result) result = v;
  }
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
  const auto count = static_cast<long long>(blocks);
#pragma omp parallel for num_threads(threads) schedule(static) if (threads > 1 && n >= kMinParallel)
  for (long long b = 0; b < count; ++b) {
    const std::size_t lo = static_cast<std::size_t>(b) * kBlock;
    const std::size_t hi = std::min(n, lo + kBlock);
    T sum{};
    for (std::size_t i = lo; i < hi; ++i) sum += term(i);
    partial[static_cast<std::size_t>(b)] = sum;
  }
  T total{};
  for (const T& x : partial) total += x;
  return total;
}

// Each thread's share of a loop's work, learnt from how long each took for its share the last
// times: the vCPUs of a shared machine need not run at one speed (this VM's two differed by
// 15-30 %), and an equal split then leaves the faster one waiting. Where the split falls changes
// which thread does an item, never what it computes.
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

// Two loops over [0, n), the second after the first has finished everywhere, in one parallel
// region (one fork and join instead of two), each thread given a contiguous range of its share
// of the work (`shares1`, `shares2`, learnt as the calls go) rather than of equal count. Each
// loop's body takes the thread's whole range (lo, hi). Each item runs exactly once per loop, on
// one thread, so the results are those of two parallel_for calls.
template <class Work1, class Body1, class Work2, class Body2>
void parallel_two_loops_weighted(int threads, std::size_t n, Work1&& work1, Body1&& body1,
                                 Work2&& work2, Body2&& body2, ThreadShares& shares1,
                                 ThreadShares& shares2) {
  if (threads <= 1 || n < kMinParallel) {
    body1(std::size_t{0}, n);
    body2(std::size_t{0}, n);
    return;
  }
  const auto team = static_cast<std::size_t>(threads);
  shares1.fit(team);
  shares2.fit(team);
  std::vector<double> seconds1(team, 0.0), seconds2(team, 0.0);
  std::size_t ran = team;
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    if (t == 0) ran = nt;
    // Should the runtime give fewer threads than asked, equal shares of the ones it gave.
    auto at = [&](const ThreadShares& shares, std::size_t part) {
      return nt == team ? shares.start(part) : static_cast<double>(part) / static_cast<double>(nt);
    };
    const double t0 = omp_get_wtime();
    body1(work_fraction_start(n, at(shares1, t), work1),
          work_fraction_start(n, at(shares1, t + 1), work1));
    const double t1 = omp_get_wtime();
#pragma omp barrier
    const double t2 = omp_get_wtime();
    body2(work_fraction_start(n, at(shares2, t), work2),
          work_fraction_start(n, at(shares2, t + 1), work2));
    if (t < team) {
      seconds1[t] = t1 - t0;
      seconds2[t] = omp_get_wtime() - t2;
    }
  }
  if (ran != team) return;
  shares1.learn(seconds1);
  shares2.learn(seconds2);
}

}  // namespace silosense::dem
