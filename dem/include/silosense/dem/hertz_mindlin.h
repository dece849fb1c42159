#pragma once
// Hertz-Mindlin (no-slip) contact as in EDEM/LIGGGHTS and Chung & Ooi (2011), Granular Matter 13:
//   Sn = 2 E* sqrt(R* d), St = 8 G* sqrt(R* d), Fn = 2/3 Sn d - gn sqrt(Sn m*) vn,
//   Ft = -St xi - gt sqrt(St m*) vt, |Ft| <= mu Fn.
// Combination: 1/E* = (1-v1^2)/E1 + (1-v2^2)/E2, 1/G* = 2(2-v1)(1+v1)/E1 + 2(2-v2)(1+v2)/E2,
// R* and m* by the harmonic rule (a wall: infinite), mu = min, e = mean of the two.
// The dashpot factor g is not EDEM's 2 sqrt(5/6) ln e / sqrt(ln^2 e + pi^2), which only
// approximates e: with this damping the normal motion is self-similar (x'' = -x^1.5 -
// g sqrt(1.5) x^0.25 x' in Hertz units), so e depends on g alone and we invert that relation
// numerically once per pair (restitution_damping_factor) to reproduce the input e exactly.
#include <algorithm>
#include <cmath>

#include "silosense/dem/contact_geometry.h"
#include "silosense/dem/material.h"

namespace silosense::dem {

// Damping factor g giving restitution e under the normal law above, with or without tension.
double restitution_damping_factor(double restitution, bool normal_tension);
// Restitution of that law for a damping factor g (the forward map, for tests).
double hertz_restitution(double damping_factor, bool normal_tension);

struct HertzMindlin {
  static constexpr std::string_view kName = "hertz_mindlin";
  static constexpr int kHistorySize = 3;  // tangential displacement (seen from i)
  static constexpr bool kUsesRollingInertia = false;

  struct Params {
    double young_eff = 0.0;  // E*
    double shear_eff = 0.0;  // G*
    double friction = 0.0;
    double damping_factor = 0.0;  // g of the normal and tangential dashpots
    bool normal_tension = false;

    static void check(const Material& m, io::Problems& problems) {
      const double inf = std::numeric_limits<double>::infinity();
      check_range(problems, m, "young_modulus", m.young_modulus, 0.0, inf, true, false);
      check_range(problems, m, "poisson_ratio", m.poisson_ratio, -1.0, 0.5, true, true);
      check_range(problems, m, "restitution", m.restitution, 0.01, 1.0, false, false);
      check_range(problems, m, "friction", m.friction, 0.0, inf, false, true);
    }
    static Params combine(const Material& a, const Material& b, const ModelOptions& opt) {
      auto inv_e = [](const Material& m) {
        return (1.0 - m.poisson_ratio * m.poisson_ratio) / m.young_modulus;
      };
      auto inv_g = [](const Material& m) {
        return 2.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.young_modulus;
      };
      Params p;
      p.young_eff = 1.0 / (inv_e(a) + inv_e(b));
      p.shear_eff = 1.0 / (inv_g(a) + inv_g(b));
      p.friction = std::min(a.friction, b.friction);
      p.damping_factor =
          restitution_damping_factor(mean(a.restitution, b.restitution), opt.normal_tension);
      p.normal_tension = opt.normal_tension;
      return p;
    }
  };

  static double stiffness_bound(const Params& p, double radius_eff, double overlap_ratio) {
    // Stiffest state a run may reach: the overlap guard's limit.
    const double root = std::sqrt(radius_eff * overlap_ratio * radius_eff);
    return std::max(2.0 * p.young_eff * root, 8.0 * p.shear_eff * root);
  }

  static ContactForce evaluate(const Params& p, const ContactGeometry& g, double* history) {
    const Vec3& n = g.normal;
    const double vn = g.rel_velocity.dot(n);
    const double root = std::sqrt(g.radius_eff * g.overlap);
    const double sn = 2.0 * p.young_eff * root;
    const double st = 8.0 * p.shear_eff * root;
    double fn = (2.0 / 3.0) * sn * g.overlap - p.damping_factor * std::sqrt(sn * g.mass_eff) * vn;
    if (!p.normal_tension) fn = std::max(fn, 0.0);

    ContactForce out;
    out.normal_force = fn;
    out.normal_stiffness = sn;
    out.force = fn * n;

    const Vec3 vt = g.rel_velocity - vn * n;
    Eigen::Map<Vec3> xi(history);
    rotate_into_plane(xi, n);
    xi += vt * g.dt;
    Vec3 ft = -st * xi;
    const double limit = p.friction * std::max(fn, 0.0);
    if (ft.squaredNorm() > limit * limit) {
      // Gross sliding: the spring stays at the Coulomb limit, no tangential dashpot.
      ft *= limit / ft.norm();
      xi = -ft / st;
    } else {
      ft -= p.damping_factor * std::sqrt(st * g.mass_eff) * vt;
    }
    out.force += ft;
    return out;
  }

  static double elastic_energy(const Params& p, const ContactGeometry& g, const double* history) {
    const Eigen::Map<const Vec3> xi(history);
    const double root = std::sqrt(g.radius_eff * g.overlap);
    // Normal: integral of 4/3 E* sqrt(R*) d^1.5 = 8/15 E* sqrt(R*) d^2.5.
    return (8.0 / 15.0) * p.young_eff * root * g.overlap * g.overlap +
           4.0 * p.shear_eff * root * xi.squaredNorm();
  }
};

}  // namespace silosense::dem
