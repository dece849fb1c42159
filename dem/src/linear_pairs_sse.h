#pragma once
// Pass 1 of the linear model, two contacts of a row at a time in SSE registers (lane 0 one
// contact, lane 1 the other). Every lane does LinearPfc::evaluate's operations in Eigen's order
// (IEEE add, mul, div and sqrt are the same in a lane as in a scalar register, and x86-64-v2 has
// no FMA to contract them), so the bits are the scalar kernel's: the state-hash check of
// bench/vs_liggghts and tests/dem/pair_kernel_test.cpp hold it to that. Branches become
// per-lane selects. What it buys is latency: one contact's chain of two square roots and four
// divisions runs beside another's instead of after it.
#if defined(__SSE4_1__)
#define SILOSENSE_PAIR_SSE 1
#include <smmintrin.h>

#include <cstdint>

#include "engine_state.h"
#include "silosense/dem/linear_pfc.h"

namespace silosense::dem::sse {

using D2 = __m128d;

inline D2 splat(double a) { return _mm_set1_pd(a); }
inline D2 pair(double a, double b) { return _mm_set_pd(b, a); }
// + - * / on D2 are GCC's built-in lane-wise vector operators (addpd, subpd, mulpd, divpd).
inline D2 neg(D2 a) { return _mm_xor_pd(a, _mm_set1_pd(-0.0)); }  // as unary minus: sign flip
inline D2 sqrt(D2 a) { return _mm_sqrt_pd(a); }
// mask ? a : b, per lane.
inline D2 select(D2 mask, D2 a, D2 b) { return _mm_blendv_pd(b, a, mask); }

struct V3 {
  D2 x, y, z;
};
inline V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(D2 s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3 operator*(const V3& a, D2 s) { return {a.x * s, a.y * s, a.z * s}; }
inline V3 operator/(const V3& a, D2 s) { return {a.x / s, a.y / s, a.z / s}; }
inline V3 neg(const V3& a) { return {neg(a.x), neg(a.y), neg(a.z)}; }
inline V3 select(D2 mask, const V3& a, const V3& b) {
  return {select(mask, a.x, b.x), select(mask, a.y, b.y), select(mask, a.z, b.z)};
}
// Eigen's order for 3-vectors: (x + y) + z, and the textbook cross product.
inline D2 dot(const V3& a, const V3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
inline D2 squared_norm(const V3& a) { return dot(a, a); }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3 splat(const Vec3& a) { return {splat(a.x()), splat(a.y()), splat(a.z())}; }

// Three consecutive doubles from each of two places (a Vec3 or a history triple).
inline V3 load(const double* a, const double* b) {
  const D2 ea = _mm_loadu_pd(a);
  const D2 eb = _mm_loadu_pd(b);
  return {_mm_unpacklo_pd(ea, eb), _mm_unpackhi_pd(ea, eb), pair(a[2], b[2])};
}
inline void store(const V3& v, double* a, double* b) {
  _mm_storeu_pd(a, _mm_unpacklo_pd(v.x, v.y));
  _mm_storeu_pd(b, _mm_unpackhi_pd(v.x, v.y));
  _mm_storel_pd(a + 2, v.z);
  _mm_storeh_pd(b + 2, v.z);
}
inline void store(D2 v, double* a, double* b) {
  _mm_storel_pd(a, v);
  _mm_storeh_pd(b, v);
}

// Contacts in slots ka and kb of row i (kb == ka for a row's odd one out: both lanes then do
// the same contact and write the same bits). Both are touching; `params(j)` gives the pair's
// LinearPfc::Params, whose ks must be > 0 (the caller keeps this kernel to such models).
template <class ParamsOf>
[[gnu::always_inline]] inline void linear_two(EngineState& s, std::size_t i, std::uint32_t ka,
                                              std::uint32_t kb, const ParamsOf& params) {
  ParticleStore& p = s.particles;
  ContactSlots& c = s.slots;
  const std::size_t ja = s.lists.partner[ka];
  const std::size_t jb = s.lists.partner[kb];
  const LinearPfc::Params& pa = params(ja);
  const LinearPfc::Params& pb = params(jb);

  const D2 ri = splat(p.radius[i]);
  const D2 rj = pair(p.radius[ja], p.radius[jb]);
  const V3 d = splat(p.position[i]) - load(p.position[ja].data(), p.position[jb].data());
  const D2 rsum = ri + rj;
  const D2 dist = sqrt(squared_norm(d));
  const V3 n = d / dist;
  const D2 overlap = rsum - dist;
  const D2 half_overlap = splat(0.5) * overlap;
  const V3 arm_i = neg(ri - half_overlap) * n;
  const V3 arm_j = (rj - half_overlap) * n;
  const V3 rel_velocity =
      (splat(p.velocity_pred[i]) + cross(splat(p.angular_velocity_pred[i]), arm_i)) -
      (load(p.velocity_pred[ja].data(), p.velocity_pred[jb].data()) +
       cross(load(p.angular_velocity_pred[ja].data(), p.angular_velocity_pred[jb].data()), arm_j));
  const D2 mass_eff = splat(1.0) / (splat(p.inv_mass[i]) + pair(p.inv_mass[ja], p.inv_mass[jb]));
  const D2 root_mass = sqrt(mass_eff);

  // LinearPfc::evaluate, lane by lane.
  const D2 zero = _mm_setzero_pd();
  const D2 kn = pair(pa.kn, pb.kn);
  const D2 ks = pair(pa.ks, pb.ks);
  const D2 vn = dot(rel_velocity, n);
  D2 fn = kn * overlap - pair(pa.dashpot_normal, pb.dashpot_normal) * root_mass * vn;
  const D2 fn_floor = select(_mm_cmplt_pd(fn, zero), zero, fn);  // std::max(fn, 0.0)
  if (!pa.normal_tension) fn = fn_floor;  // a model option, the same for every pair

  const V3 vt = rel_velocity - vn * n;
  double* ha = &c.history[static_cast<std::size_t>(ka) * LinearPfc::kHistorySize];
  double* hb = &c.history[static_cast<std::size_t>(kb) * LinearPfc::kHistorySize];
  V3 xi = load(ha, hb);
  {  // rotate_into_plane
    const D2 before = squared_norm(xi);
    const V3 flat = xi - dot(xi, n) * n;
    const D2 after = squared_norm(flat);
    const V3 scaled = flat * sqrt(before / after);
    const V3 rotated = select(_mm_cmpgt_pd(after, zero), scaled, flat);
    xi = select(_mm_cmpeq_pd(before, zero), xi, rotated);
  }
  xi = xi + vt * splat(s.dt);
  V3 fs = neg(ks) * xi;
  const D2 limit = pair(pa.friction, pb.friction) * fn_floor;
  const D2 fs2 = squared_norm(fs);
  const D2 sliding = _mm_cmpgt_pd(fs2, limit * limit);
  const V3 fs_slide = fs * (limit / sqrt(fs2));
  const V3 xi_slide = neg(fs_slide) / ks;
  const V3 fs_stick = fs - pair(pa.dashpot_shear, pb.dashpot_shear) * root_mass * vt;
  fs = select(sliding, fs_slide, fs_stick);
  xi = select(sliding, xi_slide, xi);
  const V3 force = fn * n + fs;

  const V3 zero3{zero, zero, zero};  // the model's couple, which the linear model leaves at 0
  store(xi, ha, hb);
  store(force, c.force[ka].data(), c.force[kb].data());
  store(cross(arm_i, force) + zero3, c.torque_i[ka].data(), c.torque_i[kb].data());
  store(neg(cross(arm_j, force)) - zero3, c.torque_j[ka].data(), c.torque_j[kb].data());
  store(overlap, &c.overlap[ka], &c.overlap[kb]);
}

}  // namespace silosense::dem::sse
#endif
