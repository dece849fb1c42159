#pragma once
// Pass 1 of the linear model, several contacts of a row at a time in vector registers (one
// contact per lane): two in SSE (any x86-64-v2 CPU), four in AVX, eight in AVX-512, the widest
// the CPU has chosen at run time (so the portable build keeps them). Every lane does
// LinearPfc::evaluate's operations in Eigen's order (IEEE add, mul, div and sqrt are the same in
// a lane as in a scalar register, and -ffp-contract=off keeps FMA from contracting them in the
// AVX-512 region, whose ISA has it), so the bits are the scalar kernel's:
// Determinism.VectorPairKernelsMatchOneAtATime and the state hashes of docs/performance.md hold
// it to that. Branches become per-lane selects. What it buys is latency: one contact's chain of
// square roots and divisions runs beside the others'.
#if defined(__SSE4_1__)
#define SILOSENSE_PAIR_SIMD 1
#include <immintrin.h>

#include <array>
#include <cstdint>

#include "engine_state.h"
#include "silosense/dem/linear_pfc.h"

namespace silosense::dem {

// Touching pairs collected for the lanes: (row, slot) appended at m, handed over kLanes at a
// time when kChunk are pending (room is left for a 4-wide append past kChunk), the last group
// padded with its last pair and handed over with its count of real pairs.
template <int kLanes, class Lanes>
struct LaneBatch {
  static constexpr std::uint32_t kChunk = 64;
  struct Pending {
    alignas(16) std::uint32_t row[kChunk + 2 * kLanes];
    alignas(16) std::uint32_t slot[kChunk + 2 * kLanes];
    std::uint32_t m = 0;
  };
  const Lanes& lanes;
  Pending pending{};
  void flush() {
    auto& [row, slot, m] = pending;
    if (m == 0) return;
    for (std::uint32_t q = m; q % kLanes != 0; ++q) {
      row[q] = row[m - 1];
      slot[q] = slot[m - 1];
    }
    for (std::uint32_t q = 0; q < m; q += kLanes) {
      lanes(&row[q], &slot[q], m - q < kLanes ? m - q : std::uint32_t{kLanes});
    }
    m = 0;
  }
};

// Pass 1 starts each row's side of the gather (gravity, to which the lanes add the row's
// contacts in slot order).
[[gnu::always_inline]] inline void start_row_sum(EngineState& s, std::size_t i) {
  ParticleStore& p = s.particles;
  p.force[i] = s.gravity / p.inv_mass[i];
  p.torque[i] = Vec3::Zero();
}

// The touching pairs of rows [lo, hi), collected without a branch (whether a listed pair
// touches is a coin toss the predictor loses) and handed to `lanes(rows, slots, count)` kLanes
// at a time across row ends, the last group padded with its last pair; separated pairs are
// handed to `clear(k)` (rare, so that branch predicts well).
template <int kLanes, class Lanes, class Clear>
[[gnu::always_inline]] inline void touching_in_groups(EngineState& s, std::size_t lo,
                                                      std::size_t hi, const Lanes& lanes,
                                                      const Clear& clear) {
  const ParticleStore& p = s.particles;
  const NeighborLists& l = s.lists;
  LaneBatch<kLanes, Lanes> batch{lanes};
  auto& [row, slot, m] = batch.pending;
  for (std::size_t i = lo; i < hi; ++i) {
    start_row_sum(s, i);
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
      if (m >= batch.kChunk) batch.flush();
    }
  }
  batch.flush();
}

namespace sse {

using D = __m128d;
using M = D;  // a lane mask: all ones or all zeros per lane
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
inline bool any(D mask) { return _mm_movemask_pd(mask) != 0; }
inline void store_all(D v, double* out) { _mm_storeu_pd(out, v); }
template <class P>
[[gnu::always_inline]] inline void store1(D v, const P& ptr) {
  _mm_storel_pd(ptr[0], v);
  _mm_storeh_pd(ptr[1], v);
}

#include "linear_pairs_lanes.inc"

// Three consecutive doubles from each lane's place (a Vec3 or a history triple), and back.
template <class P>
[[gnu::always_inline]] inline V3 load3(const P& ptr) {
  const D a = _mm_loadu_pd(ptr[0]);
  const D b = _mm_loadu_pd(ptr[1]);
  return V3{_mm_unpacklo_pd(a, b), _mm_unpackhi_pd(a, b), _mm_set_pd(ptr[1][2], ptr[0][2])};
}
template <class P>
[[gnu::always_inline]] inline void store3(const V3& v, const P& ptr) {
  _mm_storeu_pd(ptr[0], _mm_unpacklo_pd(v.x, v.y));
  _mm_storeu_pd(ptr[1], _mm_unpackhi_pd(v.x, v.y));
  _mm_storel_pd(ptr[0] + 2, v.z);
  _mm_storeh_pd(ptr[1] + 2, v.z);
}

template <class ParamsOf, class Clear>
inline void linear_rows(EngineState& s, std::size_t lo, std::size_t hi, const ParamsOf& params,
                        const Clear& clear) {
  touching_in_groups<kLanes>(
      s, lo, hi,
      [&](const std::uint32_t* r, const std::uint32_t* k, std::uint32_t count) {
        linear_lanes(s, r, k, count, params);
      },
      clear);
}

}  // namespace sse

#pragma GCC push_options
#pragma GCC target("avx")
namespace avx {

using D = __m256d;
using M = D;
inline constexpr int kLanes = 4;
inline D make(const double (&v)[kLanes]) { return _mm256_set_pd(v[3], v[2], v[1], v[0]); }
inline D splat(double a) { return _mm256_set1_pd(a); }
inline D neg(D a) { return _mm256_xor_pd(a, _mm256_set1_pd(-0.0)); }
inline D sqrt(D a) { return _mm256_sqrt_pd(a); }
inline D select(D mask, D a, D b) { return _mm256_blendv_pd(b, a, mask); }
inline D less(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }  // as ucomisd: false on NaN
inline D greater(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
inline D equal(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
inline D zero() { return _mm256_setzero_pd(); }
inline bool any(D mask) { return _mm256_movemask_pd(mask) != 0; }
inline void store_all(D v, double* out) { _mm256_storeu_pd(out, v); }
template <class P>
[[gnu::always_inline]] inline void store1(D v, const P& ptr) {
  const __m128d lo = _mm256_castpd256_pd128(v), hi = _mm256_extractf128_pd(v, 1);
  _mm_storel_pd(ptr[0], lo);
  _mm_storeh_pd(ptr[1], lo);
  _mm_storel_pd(ptr[2], hi);
  _mm_storeh_pd(ptr[3], hi);
}

#include "linear_pairs_lanes.inc"

template <class P>
[[gnu::always_inline]] inline V3 load3(const P& ptr) {
  // (x, y) of lanes 0 and 2 in one register, of lanes 1 and 3 in another, then unpacked.
  const D ac =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(ptr[0])), _mm_loadu_pd(ptr[2]), 1);
  const D bd =
      _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(ptr[1])), _mm_loadu_pd(ptr[3]), 1);
  return V3{_mm256_unpacklo_pd(ac, bd), _mm256_unpackhi_pd(ac, bd),
            _mm256_set_pd(ptr[3][2], ptr[2][2], ptr[1][2], ptr[0][2])};
}
template <class P>
[[gnu::always_inline]] inline void store3(const V3& v, const P& ptr) {
  const D xy_ac = _mm256_unpacklo_pd(v.x, v.y);  // (x0, y0, x2, y2)
  const D xy_bd = _mm256_unpackhi_pd(v.x, v.y);  // (x1, y1, x3, y3)
  _mm_storeu_pd(ptr[0], _mm256_castpd256_pd128(xy_ac));
  _mm_storeu_pd(ptr[2], _mm256_extractf128_pd(xy_ac, 1));
  _mm_storeu_pd(ptr[1], _mm256_castpd256_pd128(xy_bd));
  _mm_storeu_pd(ptr[3], _mm256_extractf128_pd(xy_bd, 1));
  store1(v.z, std::array<double*, 4>{ptr[0] + 2, ptr[1] + 2, ptr[2] + 2, ptr[3] + 2});
}

// For each 4-bit lane mask, the lanes whose bit is set, in order (the rest left at lane 0);
// for each count of valid lanes, a maskload mask of them.
struct LaneCompress {
  alignas(16) std::int32_t lanes[16][4];
  alignas(32) std::int64_t valid[5][4];
  constexpr LaneCompress() : lanes{}, valid{} {
    for (int mask = 0; mask < 16; ++mask) {
      int q = 0;
      for (int l = 0; l < 4; ++l) {
        if (mask & (1 << l)) lanes[mask][q++] = l;
      }
    }
    for (int n = 0; n <= 4; ++n) {
      for (int l = 0; l < n; ++l) valid[n][l] = -1;
    }
  }
};
inline constexpr LaneCompress kCompress{};

// touching_in_groups with the distance test four list entries of a row at a time: the same
// IEEE operations per entry (so the same touching pairs, in the same order), and the touching
// slots appended with a lane-compress table instead of one conditional increment per entry.
// The pairs go to `lanes` kBatch at a time (4 here, 8 for the AVX-512 kernel).
template <int kBatch, class Lanes, class Clear>
[[gnu::always_inline]] inline void touching_in_groups4(EngineState& s, std::size_t lo,
                                                       std::size_t hi, const Lanes& lanes,
                                                       const Clear& clear) {
  const ParticleStore& p = s.particles;
  const NeighborLists& l = s.lists;
  const std::uint32_t* const partner = l.partner.data();
  const double* const radius = p.radius.data();
  const double* const overlap = s.slots.overlap.data();
  LaneBatch<kBatch, Lanes> batch{lanes};
  auto& [row, slot, m] = batch.pending;
  for (std::size_t i = lo; i < hi; ++i) {
    start_row_sum(s, i);
    const std::uint32_t begin = l.pair_begin[i];
    const std::uint32_t end = l.pair_begin[i + 1];
    if (begin == end) continue;
    const V3 xi{splat(p.position[i].x()), splat(p.position[i].y()), splat(p.position[i].z())};
    const D ri = splat(p.radius[i]);
    const __m128i row_i = _mm_set1_epi32(static_cast<int>(i));
    for (std::uint32_t k = begin; k < end; k += kLanes) {
      const std::uint32_t valid = end - k < kLanes ? end - k : kLanes;
      std::uint32_t j[kLanes];
      for (std::uint32_t q = 0; q < kLanes; ++q) j[q] = partner[q < valid ? k + q : k];
      const V3 xj = load3(
          std::array<const double*, kLanes>{p.position[j[0]].data(), p.position[j[1]].data(),
                                            p.position[j[2]].data(), p.position[j[3]].data()});
      const D rsum = ri + _mm256_set_pd(radius[j[3]], radius[j[2]], radius[j[1]], radius[j[0]]);
      const D dist2 = squared_norm(xi - xj);
      // !(dist2 >= rsum^2), true on NaN as in the scalar test.
      const int lane_mask = (1 << valid) - 1;
      const int touch =
          _mm256_movemask_pd(_mm256_cmp_pd(dist2, rsum * rsum, _CMP_NGE_UQ)) & lane_mask;
      const __m128i picked =
          _mm_add_epi32(_mm_set1_epi32(static_cast<int>(k)),
                        _mm_load_si128(reinterpret_cast<const __m128i*>(kCompress.lanes[touch])));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&slot[m]), picked);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(&row[m]), row_i);
      m += static_cast<std::uint32_t>(__builtin_popcount(static_cast<unsigned>(touch)));
      // Pairs that touched at the last step and no longer do (rare, so this branch predicts).
      const D was = _mm256_maskload_pd(
          overlap + k, _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.valid[valid])));
      const int separated =
          _mm256_movemask_pd(_mm256_cmp_pd(was, zero(), _CMP_NEQ_UQ)) & ~touch & lane_mask;
      if (separated != 0) {
        for (std::uint32_t q = 0; q < valid; ++q) {
          if (separated >> q & 1) clear(k + q);
        }
      }
      if (m >= batch.kChunk) batch.flush();
    }
  }
  batch.flush();
}

// Not inlined into the (default-target) caller: this is where the AVX code lives.
template <class ParamsOf, class Clear>
[[gnu::noinline]] void linear_rows(EngineState& s, std::size_t lo, std::size_t hi,
                                   const ParamsOf& params, const Clear& clear) {
  touching_in_groups4<kLanes>(
      s, lo, hi,
      [&](const std::uint32_t* r, const std::uint32_t* k, std::uint32_t count) {
        linear_lanes(s, r, k, count, params);
      },
      clear);
}

}  // namespace avx
#pragma GCC pop_options

// Eight lanes in AVX-512 registers. On a CPU that runs 512-bit operations as two 256-bit halves
// (AMD Zen 4) this still halves the instructions per contact and the length of the dependency
// chains per contact (a contact's square root, then its divisions, stall a 4-lane group: the
// next group is too far ahead for the reorder window), and the 32 registers end most spills.
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq")
// GCC 12's own AVX-512 intrinsics pass _mm512_undefined_pd() (GCC bug 105593).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
namespace avx512 {

using D = __m512d;
using M = __mmask8;
inline constexpr int kLanes = 8;
inline D make(const double (&v)[kLanes]) {
  return _mm512_set_pd(v[7], v[6], v[5], v[4], v[3], v[2], v[1], v[0]);
}
inline D splat(double a) { return _mm512_set1_pd(a); }
inline D neg(D a) { return _mm512_xor_pd(a, _mm512_set1_pd(-0.0)); }
inline D sqrt(D a) { return _mm512_sqrt_pd(a); }
inline D select(M mask, D a, D b) { return _mm512_mask_blend_pd(mask, b, a); }  // mask ? a : b
// Ordered compares (false on NaN, as ucomisd), giving AVX-512 lane masks.
inline M less(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
inline M greater(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
inline M equal(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_EQ_OQ); }
inline D zero() { return _mm512_setzero_pd(); }
inline bool any(M mask) { return mask != 0; }
inline void store_all(D v, double* out) { _mm512_storeu_pd(out, v); }
// Lane l to ptr[l][offset], by halves and quarters: a loop over lanes through memory becomes a
// scatter (microcode on Zen 4), and an array of offset pointers a vector add whose input, just
// stored lane by lane, cannot be forwarded.
template <class P>
[[gnu::always_inline]] inline void store1(D v, const P& ptr, std::size_t offset = 0) {
  const __m256d half[2] = {_mm512_castpd512_pd256(v), _mm512_extractf64x4_pd(v, 1)};
  for (std::size_t h = 0; h < 2; ++h) {
    const __m128d lo = _mm256_castpd256_pd128(half[h]), hi = _mm256_extractf128_pd(half[h], 1);
    _mm_storel_pd(ptr[4 * h] + offset, lo);
    _mm_storeh_pd(ptr[4 * h + 1] + offset, lo);
    _mm_storel_pd(ptr[4 * h + 2] + offset, hi);
    _mm_storeh_pd(ptr[4 * h + 3] + offset, hi);
  }
}

#include "linear_pairs_lanes.inc"

template <class P>
[[gnu::always_inline]] inline V3 load3(const P& ptr) {
  // (x, y) of lanes 0, 2, 4, 6 in one register's four 128-bit blocks, of lanes 1, 3, 5, 7 in
  // another; unpacking block by block gives x and y in lane order.
  auto two = [&](std::size_t a, std::size_t b) {
    return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(ptr[a])), _mm_loadu_pd(ptr[b]),
                                1);
  };
  const D even = _mm512_insertf64x4(_mm512_castpd256_pd512(two(0, 2)), two(4, 6), 1);
  const D odd = _mm512_insertf64x4(_mm512_castpd256_pd512(two(1, 3)), two(5, 7), 1);
  return V3{_mm512_unpacklo_pd(even, odd), _mm512_unpackhi_pd(even, odd),
            _mm512_set_pd(ptr[7][2], ptr[6][2], ptr[5][2], ptr[4][2], ptr[3][2], ptr[2][2],
                          ptr[1][2], ptr[0][2])};
}
template <class P>
[[gnu::always_inline]] inline void store3(const V3& v, const P& ptr) {
  const D even = _mm512_unpacklo_pd(v.x, v.y);  // block q: (x, y) of lane 2q
  const D odd = _mm512_unpackhi_pd(v.x, v.y);   // block q: (x, y) of lane 2q + 1
  _mm_storeu_pd(ptr[0], _mm512_castpd512_pd128(even));
  _mm_storeu_pd(ptr[1], _mm512_castpd512_pd128(odd));
  _mm_storeu_pd(ptr[2], _mm512_extractf64x2_pd(even, 1));
  _mm_storeu_pd(ptr[3], _mm512_extractf64x2_pd(odd, 1));
  _mm_storeu_pd(ptr[4], _mm512_extractf64x2_pd(even, 2));
  _mm_storeu_pd(ptr[5], _mm512_extractf64x2_pd(odd, 2));
  _mm_storeu_pd(ptr[6], _mm512_extractf64x2_pd(even, 3));
  _mm_storeu_pd(ptr[7], _mm512_extractf64x2_pd(odd, 3));
  store1(v.z, ptr, 2);
}

// The AVX distance test (four list entries at a time), the pairs handed over eight at a time.
template <class ParamsOf, class Clear>
[[gnu::noinline]] void linear_rows(EngineState& s, std::size_t lo, std::size_t hi,
                                   const ParamsOf& params, const Clear& clear) {
  avx::touching_in_groups4<kLanes>(
      s, lo, hi,
      [&](const std::uint32_t* r, const std::uint32_t* k, std::uint32_t count) {
        linear_lanes(s, r, k, count, params);
      },
      clear);
}

}  // namespace avx512
#pragma GCC diagnostic pop
#pragma GCC pop_options

// Whether this CPU (and its OS) runs AVX code, and AVX-512 (F and DQ) code.
inline bool cpu_has_avx() { return __builtin_cpu_supports("avx"); }
inline bool cpu_has_avx512() {
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
}

}  // namespace silosense::dem
#endif
