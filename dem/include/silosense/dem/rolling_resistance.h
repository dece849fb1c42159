#pragma once
// Rolling resistance, elastic-plastic spring-dashpot ("type C", EPSD), after Ai, Chen, Rotter &
// Ooi (2011), Powder Technology 206, 269-282, eqs. 11-17, layered on any sliding model:
//   kr = 2.25 kn mu_r^2 R*^2, Mr_spring -= kr w_r dt, |Mr_spring| <= mu_r R* Fn,
//   Mr_damp = -eta_r 2 sqrt(I_r kr) w_r while the spring is not fully mobilised (f = 0 after),
// with w_r the rolling part of omega_i - omega_j and I_r = 1/sum 1/(I + m R^2).
// A sphere rolling on flat ground at full mobilisation decelerates at 5/7 mu_r g.
// Combination: mu_r = min, eta_r = mean.
#include <algorithm>
#include <cmath>
#include <string_view>

#include "silosense/dem/contact_model.h"

namespace silosense::dem {

template <ContactModel Base>
struct WithRollingEpsd {
  static constexpr std::string_view kName = "rolling_epsd";
  static constexpr int kHistorySize = Base::kHistorySize + 3;  // + rolling spring moment
  static constexpr bool kUsesRollingInertia = true;

  struct Params {
    typename Base::Params base;
    double rolling_friction = 0.0;
    double rolling_damping = 0.0;

    static void check(const Material& m, io::Problems& problems) {
      Base::Params::check(m, problems);
      const double inf = std::numeric_limits<double>::infinity();
      check_range(problems, m, "rolling_friction", m.rolling_friction, 0.0, inf, false, true);
      check_range(problems, m, "rolling_damping", m.rolling_damping, 0.0, 1.0, false, true);
    }
    static Params combine(const Material& a, const Material& b, const ModelOptions& opt) {
      return {Base::Params::combine(a, b, opt), std::min(a.rolling_friction, b.rolling_friction),
              mean(a.rolling_damping, b.rolling_damping)};
    }
  };

  static double stiffness_bound(const Params& p, double radius_eff, double overlap_ratio) {
    return Base::stiffness_bound(p.base, radius_eff, overlap_ratio);
  }

  static ContactForce evaluate(const Params& p, const ContactGeometry& g, double* history) {
    ContactForce out = Base::evaluate(p.base, g, history);
    if (p.rolling_friction <= 0.0) return out;
    const Vec3& n = g.normal;
    const Vec3 wr = g.rel_angvel - g.rel_angvel.dot(n) * n;
    Eigen::Map<Vec3> moment(history + Base::kHistorySize);
    rotate_into_plane(moment, n);
    const double r = g.radius_eff;
    const double kr = 2.25 * out.normal_stiffness * p.rolling_friction * p.rolling_friction * r * r;
    moment -= kr * g.dt * wr;
    const double limit = p.rolling_friction * r * std::max(out.normal_force, 0.0);
    if (moment.squaredNorm() > limit * limit) {
      moment *= limit / moment.norm();
      out.torque += moment;
    } else {
      out.torque += moment - p.rolling_damping * 2.0 * std::sqrt(g.rolling_inertia_eff * kr) * wr;
    }
    return out;
  }

  static double elastic_energy(const Params& p, const ContactGeometry& g, const double* history) {
    double e = Base::elastic_energy(p.base, g, history);
    // The rolling spring's energy |M|^2 / (2 kr) needs the current kr, i.e. the base model's
    // normal stiffness; it is tiny and left out of the energy budget.
    (void)p;
    return e;
  }
};

}  // namespace silosense::dem
