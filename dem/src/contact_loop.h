#pragma once
// The hot loop, one instantiation per contact model. Pass 1 evaluates every listed pair and
// writes its own slot; pass 2 gathers, per particle and in list order, its pair slots, its wall
// contacts and gravity. Each pass writes disjoint memory, so any thread count gives the same bits.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <type_traits>
#include <vector>

#include "engine_state.h"
#include "linear_pairs_simd.h"
#include "parallel_for.h"
#include "silosense/dem/contact_model.h"

namespace silosense::dem {

// A pass-2 `after` that returns a value per particle, of which the pass keeps the largest:
// each chunk offers its own, so threads meet on `largest` a few times per pass, not per
// particle. The maximum does not depend on which thread ran which chunk.
template <class F>
struct MaxAfter {
  F f;
  std::atomic<double>* largest;
  void offer(double v) const {
    double seen = largest->load(std::memory_order_relaxed);
    while (v > seen && !largest->compare_exchange_weak(seen, v, std::memory_order_relaxed)) {
    }
  }
};
template <class T>
struct IsMaxAfter : std::false_type {};
template <class F>
struct IsMaxAfter<MaxAfter<F>> : std::true_type {};

template <ContactModel M>
class ContactLoop {
 public:
  using Params = typename M::Params;
  static constexpr int kStride = M::kHistorySize;
  static constexpr bool kHasBonds = requires { M::kHasBonds; };

  // Bonds every touching grain pair whose materials have a bond strength (linear_pfc+bond);
  // returns how many. Other models have no bonds: 0.
  std::size_t bond_touching_pairs(EngineState& s) const {
    std::size_t n = 0;
    if constexpr (kHasBonds) {
      const ParticleStore& p = s.particles;
      for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t k = s.lists.pair_begin[i]; k < s.lists.pair_begin[i + 1]; ++k) {
          if (!(s.slots.overlap[k] > 0.0)) continue;
          const std::size_t j = s.lists.partner[k];
          if (!M::bondable(params(static_cast<std::size_t>(p.material[i]),
                                  static_cast<std::size_t>(p.material[j]))))
            continue;
          M::make_bond(&s.slots.history[k * kStride]);
          ++n;
        }
    }
    return n;
  }

  std::size_t bonded_pairs(const EngineState& s) const {
    std::size_t n = 0;
    if constexpr (kHasBonds) {
      const std::size_t slots = s.lists.partner.size();
      for (std::size_t k = 0; k < slots; ++k) n += M::bonded(&s.slots.history[k * kStride]) ? 1 : 0;
    }
    return n;
  }

  static void check(const std::vector<Material>& materials, io::Problems& problems) {
    for (const Material& m : materials) Params::check(m, problems);
  }

  ContactLoop(const std::vector<Material>& materials, const ModelOptions& options)
      : count_(materials.size()) {
    params_.reserve(count_ * count_);
    for (const Material& a : materials) {
      for (const Material& b : materials) params_.push_back(Params::combine(a, b, options));
    }
    if constexpr (kVector) {
      bool shear = true;
      for (const Params& q : params_) shear &= q.ks > 0.0;  // the kernels have no ks = 0 exit
      const int widest = cpu_has_avx512() ? 8 : cpu_has_avx() ? 4 : 2;
      lanes_ = !shear ? 1 : options.pair_lanes == 0 ? widest : std::min(options.pair_lanes, widest);
    }
  }

  const Params& params(std::size_t a, std::size_t b) const { return params_[a * count_ + b]; }

  double stiffness_bound(std::size_t a, std::size_t b, double radius_eff, double ratio) const {
    return M::stiffness_bound(params(a, b), radius_eff, ratio);
  }

  void compute(EngineState& s) const {
    compute(s, [](std::size_t) {});
  }

  // `after(i)` runs once particle i's force and torque are gathered (the engine's closing half
  // kick), which saves the step a pass over the particles and a barrier.
  template <class After>
  void compute(EngineState& s, After&& after) const {
    const std::size_t n = s.particles.size();
    NeighborLists& l = s.lists;
    // Threads split the particles by work, not by count: grains in the bed have many contacts,
    // those falling below the gate none. In pass 1 a touching pair weighs 4 listed ones and a
    // particle 1 (which left 5 % imbalance on the quick bed); the weights are taken from the
    // overlaps once per list build.
    if (l.row_work.size() != n + 1) {
      l.row_work.assign(n + 1, 0);
      for (std::size_t i = 0; i < n; ++i) {
        std::size_t w = 1;
        for (std::uint32_t k = l.pair_begin[i]; k < l.pair_begin[i + 1]; ++k)
          w += s.slots.overlap[k] != 0.0 ? 4 : 1;
        l.row_work[i + 1] = l.row_work[i] + w;
      }
    }
    auto row_work = [&](std::size_t i) { return l.row_work[i]; };
    auto gather_work = [&](std::size_t i) {
      return std::size_t{l.rev_begin[i]} + l.wall_begin[i] + i;
    };
    parallel_two_loops_weighted(
        s.threads, n, row_work, [&](std::size_t lo, std::size_t hi) { pair_rows(s, lo, hi); },
        gather_work, [&](std::size_t lo, std::size_t hi) { gather_rows(s, lo, hi, after); },
        pass1_shares_, gather_shares_);
  }

  // Elastic energy of every touching contact: each row in slot order, the rows by fixed blocks
  // (parallel_block_sum: the same bits on any thread count).
  double elastic_energy(const EngineState& s) const {
    const ParticleStore& p = s.particles;
    const NeighborLists& l = s.lists;
    const ContactSlots& c = s.slots;
    return parallel_block_sum<double>(s.threads, p.size(), [&](std::size_t i) {
      double e = 0.0;
      for (std::uint32_t k = l.pair_begin[i]; k < l.pair_begin[i + 1]; ++k) {
        if (c.overlap[k] <= 0.0) continue;
        const std::size_t j = l.partner[k];
        ContactGeometry g{};
        g.overlap = c.overlap[k];
        g.radius_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
        e += M::elastic_energy(params(static_cast<std::size_t>(p.material[i]),
                                      static_cast<std::size_t>(p.material[j])),
                               g, &c.history[k * kStride]);
      }
      for (std::uint32_t w = l.wall_begin[i]; w < l.wall_begin[i + 1]; ++w) {
        if (c.wall_overlap[w] <= 0.0) continue;
        ContactGeometry g{};
        g.overlap = c.wall_overlap[w];
        g.radius_eff = p.radius[i];
        e += M::elastic_energy(params(static_cast<std::size_t>(p.material[i]),
                                      static_cast<std::size_t>(s.wall_material[l.wall_index[w]])),
                               g, &c.wall_history[w * kStride]);
      }
      return e;
    });
  }

 private:
  static double rolling_inertia(const ParticleStore& p, std::size_t i) {
    return 1.0 / p.inv_inertia[i] + p.radius[i] * p.radius[i] / p.inv_mass[i];
  }

  // Pass 1 for rows [lo, hi).
  void pair_rows(EngineState& s, std::size_t lo, std::size_t hi) const {
    if constexpr (kVector) {
      if (lanes_ > 1) return pair_rows_vector(s, lo, hi);
    }
    for (std::size_t i = lo; i < hi; ++i) pair_row(s, i);
  }

  // Pass 1 for row i. Row particle fields are read once per row (the compiler cannot keep them
  // in registers across the slot stores, which might alias them), the model is inlined
  // (flatten), and the arithmetic is the same expression for expression, so the bits are too.
  [[gnu::flatten]] void pair_row(EngineState& s, std::size_t i) const {
    ParticleStore& p = s.particles;
    const NeighborLists& l = s.lists;
    ContactSlots& c = s.slots;
    const std::uint32_t begin = l.pair_begin[i];
    const std::uint32_t end = l.pair_begin[i + 1];
    // The row's side of the gather, summed here in slot order as the gather would.
    Vec3 force = s.gravity / p.inv_mass[i];
    Vec3 torque = Vec3::Zero();
    if (begin == end) {
      p.force[i] = force;
      p.torque[i] = torque;
      return;
    }
    const Vec3 xi = p.position[i];
    const double ri = p.radius[i];
    const Vec3* const x = p.position.data();
    const double* const radius = p.radius.data();
    const std::uint32_t* const partner = l.partner.data();
    double* const overlap = c.overlap.data();
    for (std::uint32_t k = begin; k < end; ++k) {
      const std::size_t j = partner[k];
      const Vec3 d = xi - x[j];
      const double rj = radius[j];
      const double rsum = ri + rj;
      const double dist2 = d.squaredNorm();
      if (dist2 >= rsum * rsum) {
        // A bonded pair carries tension apart; any other separated pair has no force.
        bool bonded_apart = false;
        if constexpr (kHasBonds) bonded_apart = M::bonded(&c.history[k * kStride]);
        if (!bonded_apart) {
          if (overlap[k] != 0.0) clear_pair(c, k);
          continue;
        }
      }
      const double dist = std::sqrt(dist2);
      ContactGeometry g;
      g.normal = d / dist;
      g.overlap = rsum - dist;
      const Vec3 arm_i = -(ri - 0.5 * g.overlap) * g.normal;
      const Vec3 arm_j = (rj - 0.5 * g.overlap) * g.normal;
      g.rel_velocity = (p.velocity_pred[i] + p.angular_velocity_pred[i].cross(arm_i)) -
                       (p.velocity_pred[j] + p.angular_velocity_pred[j].cross(arm_j));
      g.rel_angvel = p.angular_velocity_pred[i] - p.angular_velocity_pred[j];
      g.radius_eff = ri * rj / rsum;
      g.mass_eff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
      g.rolling_inertia_eff = 0.0;
      if constexpr (M::kUsesRollingInertia) {
        g.rolling_inertia_eff = 1.0 / (1.0 / rolling_inertia(p, i) + 1.0 / rolling_inertia(p, j));
      }
      g.dt = s.dt;
      g.previous_normal_force = c.force[k].dot(g.normal);
      const ContactForce f = M::evaluate(
          params(static_cast<std::size_t>(p.material[i]), static_cast<std::size_t>(p.material[j])),
          g, &c.history[k * kStride]);
      c.force[k] = f.force;
      c.torque_j[k] = -arm_j.cross(f.force) - f.torque;
      overlap[k] = g.overlap;
      force += f.force;
      torque += arm_i.cross(f.force) + f.torque;
    }
    p.force[i] = force;
    p.torque[i] = torque;
  }

#if SILOSENSE_PAIR_SIMD
  static constexpr bool kVector = std::is_same_v<M, LinearPfc>;
  // pair_rows for the linear model, touching contacts several at a time across rows
  // (linear_pairs_simd.h).
  void pair_rows_vector(EngineState& s, std::size_t lo, std::size_t hi) const {
    const ParticleStore& p = s.particles;
    auto params_of = [&](std::size_t i, std::size_t j) -> const Params& {
      return params(static_cast<std::size_t>(p.material[i]),
                    static_cast<std::size_t>(p.material[j]));
    };
    auto clear = [&](std::uint32_t k) { clear_pair(s.slots, k); };
    if (lanes_ == 8) {
      avx512::linear_rows(s, lo, hi, params_of, clear);
    } else if (lanes_ == 4) {
      avx::linear_rows(s, lo, hi, params_of, clear);
    } else {
      sse::linear_rows(s, lo, hi, params_of, clear);
    }
  }
#else
  static constexpr bool kVector = false;
  void pair_rows_vector(EngineState&, std::size_t, std::size_t) const {}
#endif

  // Pass 2 for particles [lo, hi), each followed by `after(i)`: one inlined loop, so the arrays'
  // addresses stay in registers instead of being reloaded after a call per particle. A MaxAfter
  // also keeps the largest value its calls return (per chunk, then once into its atomic).
  template <class After>
  [[gnu::flatten]] void gather_rows(EngineState& s, std::size_t lo, std::size_t hi,
                                    After& after) const {
    if constexpr (IsMaxAfter<After>::value) {
      double largest = 0.0;
      for (std::size_t i = lo; i < hi; ++i) {
        gather(s, i);
        largest = std::max(largest, after.f(i));
      }
      after.offer(largest);
    } else {
      for (std::size_t i = lo; i < hi; ++i) {
        gather(s, i);
        after(i);
      }
    }
  }

  // Pass 2 for particle i: gravity and its row contacts (summed by pass 1), then the slots where
  // it is the partner, then its walls, always in this order.
  [[gnu::always_inline]] void gather(EngineState& s, std::size_t i) const {
    ParticleStore& p = s.particles;
    const NeighborLists& l = s.lists;
    const ContactSlots& c = s.slots;
    Vec3 force = p.force[i];
    Vec3 torque = p.torque[i];
    for (std::uint32_t r = l.rev_begin[i]; r < l.rev_begin[i + 1]; ++r) {
      const std::uint32_t k = l.rev_slot[r];
      force -= c.force[k];
      torque += c.torque_j[k];
    }
    for (std::uint32_t w = l.wall_begin[i]; w < l.wall_begin[i + 1]; ++w) {
      wall_contact(s, i, w, force, torque);
    }
    p.force[i] = force;
    p.torque[i] = torque;
  }

  static void clear_pair(ContactSlots& c, std::size_t k) {
    c.force[k].setZero();
    c.torque_j[k].setZero();
    c.overlap[k] = 0.0;
    for (int q = 0; q < kStride; ++q) c.history[k * kStride + static_cast<std::size_t>(q)] = 0.0;
  }

  void wall_contact(EngineState& s, std::size_t i, std::uint32_t w, Vec3& force,
                    Vec3& torque) const {
    const ParticleStore& p = s.particles;
    ContactSlots& c = s.slots;
    const std::uint32_t wall = s.lists.wall_index[w];
    double* h = &c.wall_history[w * kStride];
    WallProximity q;
    if (s.wall_active[wall]) q = s.walls[wall].proximity(p.position[i]);
    if (!q.near || q.distance >= p.radius[i]) {
      if (c.wall_overlap[w] != 0.0) {
        c.wall_force[w].setZero();
        c.wall_overlap[w] = 0.0;
        for (int k = 0; k < kStride; ++k) h[k] = 0.0;
      }
      return;
    }
    ContactGeometry g;
    g.normal = q.normal;
    g.overlap = p.radius[i] - q.distance;
    // The wall does not deform: the contact point lies on its surface.
    const Vec3 arm = -q.distance * q.normal;
    g.rel_velocity = p.velocity_pred[i] + p.angular_velocity_pred[i].cross(arm) -
                     s.walls[wall].surface_velocity(p.position[i]);
    g.rel_angvel = p.angular_velocity_pred[i];
    g.radius_eff = p.radius[i];
    g.mass_eff = 1.0 / p.inv_mass[i];
    g.rolling_inertia_eff = 0.0;
    if constexpr (M::kUsesRollingInertia) g.rolling_inertia_eff = rolling_inertia(p, i);
    g.dt = s.dt;
    g.previous_normal_force = c.wall_force[w].dot(g.normal);
    const ContactForce f = M::evaluate(params(static_cast<std::size_t>(p.material[i]),
                                              static_cast<std::size_t>(s.wall_material[wall])),
                                       g, h);
    c.wall_force[w] = f.force;
    c.wall_overlap[w] = g.overlap;
    force += f.force;
    torque += arm.cross(f.force) + f.torque;
  }

  std::size_t count_;
  std::vector<Params> params_;
  int lanes_ = 1;  // contacts per vector in pass 1 (1: the scalar loop)
  mutable ThreadShares pass1_shares_, gather_shares_;  // how the threads split the two passes
};

}  // namespace silosense::dem
