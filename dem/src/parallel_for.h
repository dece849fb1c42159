#pragma once
// The one place OpenMP appears (as Ceres' parallel_for.h). Static scheduling over indices: each
// index is handled by exactly one thread and writes only its own outputs, so results do not
// depend on the thread count. Max-reductions are exact, hence order-independent too.
#include <omp.h>

#include <cstddef>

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
#pragma omp parallel for num_threads(threads) schedule(static) reduction(max : result) if (threads > 1 && n >= kMinParallel)
  for (long long i = 0; i < count; ++i) {
    const double v = value(static_cast<std::size_t>(i));
    if (v > result) result = v;
  }
  return result;
}

// Splits [0, n) into `parts` contiguous ranges of about equal work and returns where part
// `part` starts: `work_before(i)` is the work of items [0, i), non-decreasing (a CSR prefix).
template <class Work>
std::size_t work_range_start(std::size_t n, std::size_t part, std::size_t parts, Work&& work_before) {
  if (part == 0) return 0;
  if (part >= parts) return n;
  const double share = static_cast<double>(work_before(n)) * static_cast<double>(part) /
                       static_cast<double>(parts);
  std::size_t lo = 0, hi = n;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (static_cast<double>(work_before(mid)) < share) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

// Two loops over [0, n), the second after the first has finished everywhere, in one parallel
// region (one fork and join instead of two), each thread given a contiguous range of about equal
// work rather than of equal count. The first loop's body takes the thread's whole range
// (lo, hi), the second's one item. Each item runs exactly once per loop, on one thread, so the
// results are those of two parallel_for calls.
template <class Work1, class Body1, class Work2, class Body2>
void parallel_two_loops_weighted(int threads, std::size_t n, Work1&& work1, Body1&& body1,
                                 Work2&& work2, Body2&& body2) {
  if (threads <= 1 || n < kMinParallel) {
    body1(std::size_t{0}, n);
    for (std::size_t i = 0; i < n; ++i) body2(i);
    return;
  }
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    body1(work_range_start(n, t, nt, work1), work_range_start(n, t + 1, nt, work1));
#pragma omp barrier
    const std::size_t end2 = work_range_start(n, t + 1, nt, work2);
    for (std::size_t i = work_range_start(n, t, nt, work2); i < end2; ++i) body2(i);
  }
}

}  // namespace silosense::dem
