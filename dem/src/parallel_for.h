#pragma once
// The one place OpenMP appears (as Ceres' parallel_for.h). Static scheduling over indices: each
// index is handled by exactly one thread and writes only its own outputs, so results do not
// depend on the thread count. Max-reductions are exact, hence order-independent too.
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

}  // namespace silosense::dem
