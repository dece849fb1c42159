#pragma once
// Pass 1 of the linear model, several contacts of a row at a time in vector registers (one
// contact per lane): two in SSE (any x86-64-v2 CPU), four in AVX where the CPU has it (chosen at
// run time, so the portable build keeps it). Every lane does LinearPfc::evaluate's operations
// in Eigen's order (IEEE add, mul, div and sqrt are the same in a lane as in a scalar register,
// and neither x86-64-v2 nor the AVX region enables FMA to contract them), so the bits are the
// scalar kernel's: Determinism.VectorPairKernelsMatchOneAtATime and the state hashes of
// docs/performance.md hold it to that. Branches become per-lane selects. What it buys is
// latency: one contact's chain of square roots and divisions runs beside the others'.
#if defined(__SSE4_1__)
#define SILOSENSE_PAIR_SIMD 1
#include <immintrin.h>

#include <array>
#include <cstdint>

#include "engine_state.h"
#include "silosense/dem/linear_pfc.h"

namespace silosense::dem {

// The touching pairs of rows [lo, hi), collected without a branch (whether a listed pair
// touches is a coin toss the predictor loses) and handed to `lanes(rows, slots)` kLanes at a
// time across row ends, the last group padded with its last pair; separated pairs are handed to
// `clear(k)` (rare, so that branch predicts well).
template <int kLanes, class Lanes, class Clear>
[[gnu::always_inline]] inline void touching_in_groups(EngineState& s, std::size_t lo,
                                                      std::size_t hi, const Lanes& lanes,
                                                      const Clear& clear) {
  const ParticleStore& p = s.particles;
  const NeighborLists& l = s.lists;
  constexpr std::uint32_t kChunk = 64;
  std::uint32_t row[kChunk + kLanes];
  std::uint32_t slot[kChunk + kLanes];
  std::uint32_t m = 0;
  auto flush = [&] {
    for (std::uint32_t q = m; q % kLanes != 0; ++q) {
      row[q] = row[m - 1];
      slot[q] = slot[m - 1];
    }
    for (std::uint32_t q = 0; q < m; q += kLanes) lanes(&row[q], &slot[q]);
    m = 0;
  };
  for (std::size_t i = lo; i < hi; ++i) {
    const Vec3 xi = p.position[i];
    const double ri = p.radius[i];
    for (std::uint32_t k = l.pair_begin[i]; k < l.pair_begin[i + 1]; ++k) {
      const std::size_t j = l.partner[k];
      const double rsum = ri + p.radius[j];
      const bool touch = !((xi - p.position[j]).squaredNorm() >= rsum * rsum);  // NaN: touch
      row[m] = static_cast<std::uint32_t>(i);
      slot[m] = k;
      m += touch ? 1 : 0;
      const bool separated = !touch & (s.slots.overlap[k] != 0.0);
      if (separated) clear(k);
      if (m >= kChunk) flush();
    }
  }
  if (m > 0) flush();
}

namespace sse {

using D = __m128d;
inline constexpr int kLanes = 2;
inline D make(const double (&v)[kLanes]) { return _mm_set_pd(v[1], v[0]); }
inline D splat(double a) { return _mm_set1_pd(a); }
// + - * / on D are GCC's built-in lane-wise vector operators (addpd, subpd, mulpd, divpd).
inline D neg(D a) { return _mm_xor_pd(a, _mm_set1_pd(-0.0)); }  // as unary minus: sign flip
inline D sqrt(D a) { return _mm_sqrt_pd(a); }
inline D select(D mask, D a, D b) { return _mm_blendv_pd(b, a, mask); }  // mask ? a : b
inline D less(D a, D b) { return _mm_cmplt_pd(a, b); }
inline D greater(D a, D b) { return _mm_cmpgt_pd(a, b); }
inline D equal(D a, D b) { return _mm_cmpeq_pd(a, b); }
inline D zero() { return _mm_setzero_pd(); }
template <class P>
inline void store1(D v, const P& ptr) {
  _mm_storel_pd(ptr[0], v);
  _mm_storeh_pd(ptr[1], v);
}

#include "linear_pairs_lanes.inc"

// Three consecutive doubles from each lane's place (a Vec3 or a history triple), and back.
template <class P>
V3 load3(const P& ptr) {
  const D a = _mm_loadu_pd(ptr[0]);
  const D b = _mm_loadu_pd(ptr[1]);
  return V3{_mm_unpacklo_pd(a, b), _mm_unpackhi_pd(a, b), _mm_set_pd(ptr[1][2], ptr[0][2])};
}
template <class P>
void store3(const V3& v, const P& ptr) {
  _mm_storeu_pd(ptr[0], _mm_unpacklo_pd(v.x, v.y));
  _mm_storeu_pd(ptr[1], _mm_unpackhi_pd(v.x, v.y));
  _mm_storel_pd(ptr[0] + 2, v.z);
  _mm_storeh_pd(ptr[1] + 2, v.z);
}

template <class ParamsOf, class Clear>
inline void linear_rows(EngineState& s, std::size_t lo, std::size_t hi, const ParamsOf& params,
                        const Clear& clear) {
  touching_in_groups<kLanes>(
      s, lo, hi, [&](const std::uint32_t* r, const std::uint32_t* k) { linear_lanes(s, r, k, params); },
      clear);
}

}  // namespace sse

#pragma GCC push_options
#pragma GCC target("avx")
namespace avx {

using D = __m256d;
inline constexpr int kLanes = 4;
inline D make(const double (&v)[kLanes]) { return _mm256_set_pd(v[3], v[2], v[1], v[0]); }
inline D splat(double a) { return _mm256_set1_pd(a); }
inline D neg(D a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }
inline D sqrt(D a) { return _mm256_sqrt_pd(a); }
inline D select(D mask, D a, D b) { return _mm256_blendv_pd(b, a, mask); }
inline D less(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }     // as ucomisd: false on NaN
inline D greater(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
inline D equal(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
inline D zero() { return _mm256_setzero_pd(); }
template <class P>
inline void store1(D v, const P& ptr) {
  const __m128d lo = _mm256_castpd256_pd128(v), hi = _mm256_extractf128_pd(v, 1);
  _mm_storel_pd(ptr[0], lo);
  _mm_storeh_pd(ptr[1], lo);
  _mm_storel_pd(ptr[2], hi);
  _mm_storeh_pd(ptr[3], hi);
}

#include "linear_pairs_lanes.inc"

template <class P>
V3 load3(const P& ptr) {
  // (x, y) of lanes 0 and 2 in one register, of lanes 1 and 3 in another, then unpacked.
  const D ac = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(ptr[0])),
                                    _mm_loadu_pd(ptr[2]), 1);
  const D bd = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(ptr[1])),
                                    _mm_loadu_pd(ptr[3]), 1);
  return V3{_mm256_unpacklo_pd(ac, bd), _mm256_unpackhi_pd(ac, bd),
            _mm256_set_pd(ptr[3][2], ptr[2][2], ptr[1][2], ptr[0][2])};
}
template <class P>
void store3(const V3& v, const P& ptr) {
  const D xy_ac = _mm256_unpacklo_pd(v.x, v.y);  // (x0, y0, x2, y2)
  const D xy_bd = _mm256_unpackhi_pd(v.x, v.y);  // (x1, y1, x3, y3)
  _mm_storeu_pd(ptr[0], _mm256_castpd256_pd128(xy_ac));
  _mm_storeu_pd(ptr[2], _mm256_extractf128_pd(xy_ac, 1));
  _mm_storeu_pd(ptr[1], _mm256_castpd256_pd128(xy_bd));
  _mm_storeu_pd(ptr[3], _mm256_extractf128_pd(xy_bd, 1));
  store1(v.z, std::array<double*, 4>{ptr[0] + 2, ptr[1] + 2, ptr[2] + 2, ptr[3] + 2});
}

// Not inlined into the (default-target) caller: this is where the AVX code lives.
template <class ParamsOf, class Clear>
[[gnu::noinline]] void linear_rows(EngineState& s, std::size_t lo, std::size_t hi,
                                   const ParamsOf& params, const Clear& clear) {
  touching_in_groups<kLanes>(
      s, lo, hi, [&](const std::uint32_t* r, const std::uint32_t* k) { linear_lanes(s, r, k, params); },
      clear);
}

}  // namespace avx
#pragma GCC pop_options

// Whether this CPU (and its OS) runs AVX code.
inline bool cpu_has_avx() { return __builtin_cpu_supports("avx"); }

}  // namespace silosense::dem
#endif
