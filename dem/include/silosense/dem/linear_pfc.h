#pragma once
// PFC's linear contact model with Coulomb slip and viscous dashpots (Itasca PFC3D manual,
// "linear model"; Cundall & Strack 1979): Fn = kn d - cn vn, Fs incremental with ks, |Fs| <= mu Fn,
// c = 2 beta sqrt(m* k) (beta: fraction of critical damping). For a free pair the normal motion is
// a damped oscillator: w0 = sqrt(kn / m*), contact time pi / (w0 sqrt(1 - beta^2)) and, with
// tension allowed, restitution exp(-pi beta / sqrt(1 - beta^2)).
// Combination (PFC): kn, ks in series; mu = min(mu1, mu2); damping ratios averaged.
#include <algorithm>
#include <cmath>

#include "silosense/dem/contact_geometry.h"
#include "silosense/dem/material.h"

namespace silosense::dem {

struct LinearPfc {
  static constexpr std::string_view kName = "linear_pfc";
  static constexpr int kHistorySize = 3;  // shear displacement (seen from i)
  static constexpr bool kUsesRollingInertia = false;

  struct Params {
    double kn = 0.0;
    double ks = 0.0;
    double friction = 0.0;
    double damping_normal = 0.0;
    double damping_shear = 0.0;
    bool normal_tension = false;
    // 2 beta sqrt(k), so that a contact needs one square root (of m*) for both dashpots.
    double dashpot_normal = 0.0;
    double dashpot_shear = 0.0;

    static void check(const Material& m, io::Problems& problems) {
      const double inf = std::numeric_limits<double>::infinity();
      check_range(problems, m, "kn", m.kn, 0.0, inf, true, false);
      check_range(problems, m, "ks", m.ks, 0.0, inf, false, false);
      check_range(problems, m, "friction", m.friction, 0.0, inf, false, true);
      check_range(problems, m, "damping_normal", m.damping_normal, 0.0, 1.0, false, true);
      check_range(problems, m, "damping_shear", m.damping_shear, 0.0, 1.0, false, true);
    }
    static Params combine(const Material& a, const Material& b, const ModelOptions& opt) {
      Params p{series(a.kn, b.kn),
               series(a.ks, b.ks),
               std::min(a.friction, b.friction),
               mean(a.damping_normal, b.damping_normal),
               mean(a.damping_shear, b.damping_shear),
               opt.normal_tension};
      p.dashpot_normal = 2.0 * p.damping_normal * std::sqrt(p.kn);
      p.dashpot_shear = 2.0 * p.damping_shear * std::sqrt(p.ks);
      return p;
    }
  };

  static double stiffness_bound(const Params& p, double /*radius_eff*/, double /*overlap_ratio*/) {
    return std::max(p.kn, p.ks);
  }

  // The dashpots' share of a step in which the contact opens or closes. Velocity Verlet applies
  // the force at t_n over [t_n - dt/2, t_n + dt/2]; the spring force starts from zero, but the
  // dashpot's jumps to c |vn| at first touch, so charging it for the whole cell misplaces an
  // impulse of up to c |vn| dt / 2: a first-order error in the restitution (3 % at the default
  // step for damping 0.3). The contact has touched for tau = overlap / |vn| of the step (to first
  // order), so it is in contact for 1/2 + tau / dt of the cell: less when it began inside the cell,
  // more when it began in the cell before, whose evaluation saw no overlap. Separation is the
  // mirror image. From the second step on tau > dt and the share is 1 (bit for bit the plain
  // force). See docs/dem_engine.md, "Contact onset".
  static double dashpot_share(double overlap, double vn, double dt) {
    const double travel = std::abs(vn) * dt;
    return overlap < travel ? 0.5 + overlap / travel : 1.0;
  }

  static ContactForce evaluate(const Params& p, const ContactGeometry& g, double* history) {
    const Vec3& n = g.normal;
    const double vn = g.rel_velocity.dot(n);  // > 0 when separating
    const double root_mass = std::sqrt(g.mass_eff);
    double cn = p.dashpot_normal * root_mass;
    double cs = p.dashpot_shear * root_mass;
    if (const double share = dashpot_share(g.overlap, vn, g.dt); share != 1.0) {
      cn *= share;
      cs *= share;
    }
    double fn = p.kn * g.overlap - cn * vn;
    if (!p.normal_tension) fn = std::max(fn, 0.0);

    ContactForce out;
    out.normal_force = fn;
    out.normal_stiffness = p.kn;
    out.force = fn * n;
    if (p.ks <= 0.0) return out;

    const Vec3 vt = g.rel_velocity - vn * n;
    Eigen::Map<Vec3> xi(history);
    rotate_into_plane(xi, n);
    xi += vt * g.dt;
    Vec3 fs = -p.ks * xi;
    const double limit = p.friction * std::max(fn, 0.0);
    if (fs.squaredNorm() > limit * limit) {
      // Sliding: the spring is cut back to the Coulomb limit and the shear dashpot is inactive
      // (PFC's default dashpot mode), so a sliding contact dissipates exactly mu Fn |slip|.
      const double norm = fs.norm();
      fs *= limit / norm;
      xi = -fs / p.ks;
    } else {
      fs -= cs * vt;
    }
    out.force += fs;
    return out;
  }

  static double elastic_energy(const Params& p, const ContactGeometry& g, const double* history) {
    const Eigen::Map<const Vec3> xi(history);
    return 0.5 * p.kn * g.overlap * g.overlap + 0.5 * p.ks * xi.squaredNorm();
  }
};

}  // namespace silosense::dem
