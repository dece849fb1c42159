#pragma once
// PFC's contact bond on the linear model (Itasca PFC3D manual, "contact bond"; Potyondy & Cundall
// 2004, section 2.2): a bonded contact is a pair of linear springs that also carry tension and
// do not slip, with normal and shear strengths given as forces. The bond breaks when the tensile
// normal force reaches the normal strength or the shear force reaches the shear strength; from
// that step on the contact is an ordinary linear_pfc one (Coulomb slip, no tension), and it is
// never re-bonded. Bonds are made by Engine::bond_touching_pairs (grain pairs only; walls never
// bond), as PFC's `prop n_bond s_bond` applies to the contacts that exist.
#include <algorithm>
#include <cmath>

#include "silosense/dem/linear_pfc.h"

namespace silosense::dem {

struct LinearPfcBond {
  static constexpr std::string_view kName = "linear_pfc+bond";
  // LinearPfc's shear displacement, then the bond flag: nonzero while bonded. The engine flips
  // history signs when a rebuild swaps a pair's order, so only the flag's magnitude counts.
  static constexpr int kHistorySize = 4;
  static constexpr bool kUsesRollingInertia = false;
  static constexpr bool kHasBonds = true;

  struct Params {
    LinearPfc::Params linear;
    double normal_strength = 0.0;  // N, tensile
    double shear_strength = 0.0;   // N

    static void check(const Material& m, io::Problems& problems) {
      LinearPfc::Params::check(m, problems);
      const double inf = std::numeric_limits<double>::infinity();
      check_range(problems, m, "bond_normal_strength", m.bond_normal_strength, 0.0, inf, false,
                  true);
      check_range(problems, m, "bond_shear_strength", m.bond_shear_strength, 0.0, inf, false, true);
    }
    // The weaker material sets the bond, as the smaller friction sets the slip.
    static Params combine(const Material& a, const Material& b, const ModelOptions& opt) {
      return {LinearPfc::Params::combine(a, b, opt),
              std::min(a.bond_normal_strength, b.bond_normal_strength),
              std::min(a.bond_shear_strength, b.bond_shear_strength)};
    }
  };

  static bool bonded(const double* history) { return history[3] != 0.0; }
  static void make_bond(double* history) { history[3] = 1.0; }
  static bool bondable(const Params& p) {
    return p.normal_strength > 0.0 || p.shear_strength > 0.0;
  }

  static double stiffness_bound(const Params& p, double radius_eff, double ratio) {
    return LinearPfc::stiffness_bound(p.linear, radius_eff, ratio);
  }

  // g.overlap may be negative for a bonded pair pulled apart.
  static ContactForce evaluate(const Params& p, const ContactGeometry& g, double* history) {
    if (!bonded(history)) return LinearPfc::evaluate(p.linear, g, history);
    const LinearPfc::Params& q = p.linear;
    const Vec3& n = g.normal;
    const double vn = g.rel_velocity.dot(n);
    const double root_mass = std::sqrt(g.mass_eff);
    const double fn = q.kn * g.overlap - q.dashpot_normal * root_mass * vn;
    const Vec3 vt = g.rel_velocity - vn * n;
    Vec3 xi(history[0], history[1], history[2]);
    Eigen::Map<Vec3> xi_map(xi.data());
    rotate_into_plane(xi_map, n);
    xi += vt * g.dt;
    const Vec3 fs = -q.ks * xi - q.dashpot_shear * root_mass * vt;
    if (-fn < p.normal_strength && fs.squaredNorm() < p.shear_strength * p.shear_strength) {
      history[0] = xi[0];
      history[1] = xi[1];
      history[2] = xi[2];
      ContactForce out;
      out.normal_force = fn;
      out.normal_stiffness = q.kn;
      out.force = fn * n + fs;
      return out;
    }
    // Broken: this step is already an unbonded one, from the history before it.
    history[3] = 0.0;
    if (g.overlap <= 0.0) {
      history[0] = history[1] = history[2] = 0.0;
      return {};
    }
    return LinearPfc::evaluate(q, g, history);
  }

  static double elastic_energy(const Params& p, const ContactGeometry& g, const double* history) {
    return LinearPfc::elastic_energy(p.linear, g, history);
  }
};

}  // namespace silosense::dem
