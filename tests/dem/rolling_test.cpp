// Rigid-body rolling and sliding on an incline, and rolling resistance on flat ground.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.h"

namespace silosense::dem {
namespace {

using testing::linear_material;
using testing::sphere;

constexpr double kG = 9.81;
constexpr double kDeg = std::numbers::pi / 180.0;

// A sphere released at rest on a plane inclined by theta, resting at its equilibrium overlap.
// Returns the acceleration along the slope from the displacement s over [t0, t1]:
// a = 2 (s1 - s0 - v0 (t1 - t0)) / (t1 - t0)^2.
double incline_acceleration(const std::string& model, double theta_deg, double mu) {
  const double th = theta_deg * kDeg, r = 0.01, kn = 1e6;
  Material m = linear_material("ball", kn, 0.5, mu);
  m.young_modulus = 1e8;
  m.poisson_ratio = 0.3;
  m.restitution = 0.5;
  Material w = m;
  w.name = "ramp";
  w.kn = w.ks = std::numeric_limits<double>::infinity();
  w.young_modulus = std::numeric_limits<double>::infinity();
  const Vec3 n(-std::sin(th), 0.0, std::cos(th));
  const Vec3 down = -Vec3(std::cos(th), 0.0, std::sin(th));
  SystemSpec spec;
  spec.materials = {m, w};
  const double weight_n = testing::sphere_mass(r, 2500.0) * kG * std::cos(th);
  spec.particles = {sphere(n * (r - weight_n / kn), Vec3::Zero(), r, "ball")};
  spec.walls = {testing::plane(Vec3::Zero(), n, "ramp")};
  spec.run.contact_model = model;
  spec.run.time_step_s = 1e-5;
  Engine e(spec);
  e.advance(0.05);  // let the shear spring load
  const double t0 = e.time_s();
  const double s0 = e.particles().position[0].dot(down);
  const double v0 = e.particles().velocity[0].dot(down);
  e.advance(0.3);
  const double dt = e.time_s() - t0;
  return 2.0 * (e.particles().position[0].dot(down) - s0 - v0 * dt) / (dt * dt);
}

// Reference: rolling without slip, a = 5/7 g sin(theta) (solid sphere, I = 2/5 m R^2), while
// tan(theta) < 7/2 mu. Tolerance 1 %.
TEST(Incline, RollsWithoutSlipAtFiveSevenths) {
  for (const char* model : {"linear_pfc", "hertz_mindlin"}) {
    for (double theta : {10.0, 20.0, 30.0}) {
      const double a = incline_acceleration(model, theta, 0.5);
      testing::report(std::string(model) + " rolling a, theta " + std::to_string(theta), a,
                      5.0 / 7.0 * kG * std::sin(theta * kDeg));
      EXPECT_NEAR(a / (5.0 / 7.0 * kG * std::sin(theta * kDeg)), 1.0, 0.01)
          << model << " " << theta;
    }
  }
}

// Reference: above tan(theta) = 7/2 mu the sphere slides, a = g (sin - mu cos). Tolerance 1 %.
TEST(Incline, SlidesAboveTheCriticalAngle) {
  const double mu = 0.1;
  for (const char* model : {"linear_pfc", "hertz_mindlin"}) {
    for (double theta : {25.0, 35.0, 45.0}) {
      ASSERT_GT(std::tan(theta * kDeg), 3.5 * mu);
      const double a = incline_acceleration(model, theta, mu);
      const double ref = kG * (std::sin(theta * kDeg) - mu * std::cos(theta * kDeg));
      testing::report(std::string(model) + " sliding a, theta " + std::to_string(theta), a, ref);
      EXPECT_NEAR(a / ref, 1.0, 0.01) << model << " " << theta;
    }
  }
}

// Reference: EPSD rolling resistance at full mobilisation gives a resisting moment mu_r R m g;
// with rolling without slip, m a = -F and I a / R = F R - mu_r R m g, so the sphere decelerates
// at 5/7 mu_r g (Ai et al. 2011). Tolerance 2 %, for both base models.
TEST(RollingResistance, DeceleratesAtFiveSeventhsMuRG) {
  for (const char* model : {"linear_pfc+rolling_epsd", "hertz_mindlin+rolling_epsd"}) {
    for (double mu_r : {0.02, 0.1}) {
      const double r = 0.01, v0 = 1.0, kn = 1e6;
      Material m = linear_material("ball", kn, 0.5, 0.6);
      m.young_modulus = 1e8;
      m.poisson_ratio = 0.3;
      m.restitution = 0.5;
      m.rolling_friction = mu_r;
      m.rolling_damping = 0.3;
      SystemSpec spec;
      spec.materials = {m};
      const double sink = testing::sphere_mass(r, 2500.0) * kG / (kn / 2.0);
      spec.particles = {sphere({0, 0, r - sink}, {v0, 0, 0}, r, "ball")};
      spec.particles[0].angular_velocity = Vec3(0, v0 / r, 0);
      spec.walls = {testing::plane(Vec3::Zero(), Vec3::UnitZ(), "ball")};
      spec.run.contact_model = model;
      spec.run.time_step_s = 1e-5;
      spec.run.domain_min = Vec3(-1, -1, -1);
      spec.run.domain_max = Vec3(10, 1, 1);
      Engine e(spec);
      e.advance(0.05);
      const double t0 = e.time_s(), x0 = e.particles().position[0].x(),
                   u0 = e.particles().velocity[0].x();
      const double span = 0.4 * u0 / (5.0 / 7.0 * mu_r * kG);  // stop well before it comes to rest
      e.advance(span);
      const double dt = e.time_s() - t0;
      const double a = 2.0 * (e.particles().position[0].x() - x0 - u0 * dt) / (dt * dt);
      testing::report(std::string(model) + " deceleration, mu_r " + std::to_string(mu_r), -a,
                      5.0 / 7.0 * mu_r * kG);
      EXPECT_NEAR(-a / (5.0 / 7.0 * mu_r * kG), 1.0, 0.02) << model << " mu_r " << mu_r;
    }
  }
}

}  // namespace
}  // namespace silosense::dem
