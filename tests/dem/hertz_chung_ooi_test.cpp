// Hertz-Mindlin against Chung & Ooi (2011), "Benchmark tests for verifying discrete element
// modelling codes at particle impact level", Granular Matter 13:643-656, tests 1-4.
// Hertz theory (elastic impact, relative speed v, effective E*, R*, m*):
//   d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), F_max = 4/3 E* sqrt(R*) d_max^1.5,
//   t_c = 2.9432 d_max / v  (2 int_0^1 dx / sqrt(1 - x^2.5) = 2.9432).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.h"
#include "silosense/dem/hertz_mindlin.h"

namespace silosense::dem {
namespace {

using testing::hertz_material;
using testing::sphere;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = std::numbers::pi / 180.0;

struct Hertz {
  double overlap;
  double force;
  double duration;
};

Hertz hertz_theory(double e_eff, double r_eff, double m_eff, double v) {
  const double d = std::pow(15.0 * m_eff * v * v / (16.0 * e_eff * std::sqrt(r_eff)), 0.4);
  return {d, 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(d, 1.5), 2.9432 * d / v};
}

Material rigid_wall(double restitution, double friction = 0.0) {
  return hertz_material("rigid", kInf, 0.0, 1.0, restitution, friction);
}

// Runs one sphere-sphere impact (relative speed 2 v) with the given material.
testing::CollisionRecord two_spheres(const Material& m, double r, double v, double dt,
                                     double* e_out) {
  SystemSpec spec;
  spec.materials = {m};
  spec.particles = {sphere({-r - 1e-4, 0, 0}, {v, 0, 0}, r, m.name),
                    sphere({r + 1e-4, 0, 0}, {-v, 0, 0}, r, m.name)};
  spec.run.contact_model = "hertz_mindlin";
  spec.run.gravity = Vec3::Zero();
  spec.run.time_step_s = dt;
  Engine e(spec);
  auto gap = [](const Engine& en) {
    const auto& p = en.particles();
    return (p.position[1] - p.position[0]).norm() - p.radius[0] - p.radius[1];
  };
  auto rec = testing::record_collision(e, gap, 10000000);
  const auto& p = e.particles();
  if (e_out) *e_out = (p.velocity[1] - p.velocity[0]).x() / (2.0 * v);
  return rec;
}

struct WallImpact {
  testing::CollisionRecord rec;
  Vec3 velocity;
  Vec3 spin;
};

WallImpact sphere_on_plane(const Material& m, const Material& wall, double r, Vec3 v, double dt) {
  SystemSpec spec;
  spec.materials = {m, wall};
  spec.particles = {sphere({0, 0, r + 1e-5}, v, r, m.name)};
  spec.walls = {testing::plane({0, 0, 0}, {0, 0, 1}, wall.name)};
  spec.run.contact_model = "hertz_mindlin";
  spec.run.gravity = Vec3::Zero();
  spec.run.time_step_s = dt;
  Engine e(spec);
  auto gap = [](const Engine& en) {
    return en.particles().position[0].z() - en.particles().radius[0];
  };
  WallImpact out;
  out.rec = testing::record_collision(e, gap, 10000000);
  out.velocity = e.particles().velocity[0];
  out.spin = e.particles().angular_velocity[0];
  return out;
}

// Test 1: glass spheres, E = 48 GPa, nu = 0.2, rho = 2800 kg/m^3, R = 10 mm, +-10 m/s, elastic.
// Tolerance 2 % on peak force, max overlap, duration.
TEST(ChungOoi, Test1NormalImpactOfTwoSpheres) {
  const Material glass = hertz_material("glass", 48e9, 0.2, 2800.0, 1.0);
  const double r = 0.01, v = 10.0;
  const double e_eff = 48e9 / (2.0 * (1.0 - 0.04));
  const double m = testing::sphere_mass(r, 2800.0);
  const Hertz ref = hertz_theory(e_eff, r / 2.0, m / 2.0, 2.0 * v);
  const auto rec = two_spheres(glass, r, v, ref.duration / 2000.0, nullptr);
  ASSERT_TRUE(rec.complete());
  testing::report("test 1 max overlap [m]", rec.max_overlap, ref.overlap);
  testing::report("test 1 peak force [N]", rec.max_force, ref.force);
  testing::report("test 1 duration [s]", rec.duration(), ref.duration);
  EXPECT_NEAR(rec.max_overlap / ref.overlap, 1.0, 0.02);
  EXPECT_NEAR(rec.max_force / ref.force, 1.0, 0.02);
  EXPECT_NEAR(rec.duration() / ref.duration, 1.0, 0.02);
}

// Test 2: sphere R = 0.1 m on a rigid plane at 0.2 m/s: Al alloy (70 GPa, 0.3, 2699) and
// magnesia (380 GPa, 0.2, 3580). Tolerance 2 %.
TEST(ChungOoi, Test2NormalImpactOnRigidPlane) {
  struct Mat {
    const char* name;
    double young, poisson, density;
  };
  for (const Mat& mm : {Mat{"al_alloy", 70e9, 0.3, 2699.0}, Mat{"magnesia", 380e9, 0.2, 3580.0}}) {
    const Material ball = hertz_material(mm.name, mm.young, mm.poisson, mm.density, 1.0);
    const double r = 0.1, v = 0.2;
    const Hertz ref = hertz_theory(mm.young / (1.0 - mm.poisson * mm.poisson), r,
                                   testing::sphere_mass(r, mm.density), v);
    const auto out = sphere_on_plane(ball, rigid_wall(1.0), r, {0, 0, -v}, ref.duration / 2000.0);
    ASSERT_TRUE(out.rec.complete());
    testing::report(std::string("test 2 ") + mm.name + " max overlap [m]", out.rec.max_overlap,
                    ref.overlap);
    testing::report(std::string("test 2 ") + mm.name + " peak force [N]", out.rec.max_force,
                    ref.force);
    testing::report(std::string("test 2 ") + mm.name + " duration [s]", out.rec.duration(),
                    ref.duration);
    EXPECT_NEAR(out.rec.max_overlap / ref.overlap, 1.0, 0.02) << mm.name;
    EXPECT_NEAR(out.rec.max_force / ref.force, 1.0, 0.02) << mm.name;
    EXPECT_NEAR(out.rec.duration() / ref.duration, 1.0, 0.02) << mm.name;
    EXPECT_NEAR(out.velocity.z() / v, 1.0, 0.02) << mm.name;
  }
}

// Test 3: the restitution coefficient given in is the one that comes out, e in {0.2, ..., 1.0},
// sphere-sphere (glass, test 1 set-up at 3.9 m/s) and sphere-plane (Al alloy, test 2),
// with the default clamped normal force and with tension allowed. Tolerance 2 %.
TEST(ChungOoi, Test3RestitutionIdentity) {
  for (bool tension : {false, true}) {
    for (double e_in : {0.2, 0.4, 0.6, 0.8, 1.0}) {
      SCOPED_TRACE(::testing::Message() << "e = " << e_in << (tension ? " tension" : " clamped"));
      EXPECT_NEAR(hertz_restitution(restitution_damping_factor(e_in, tension), tension), e_in,
                  1e-4);

      Material al = hertz_material("al", 70e9, 0.3, 2699.0, e_in);
      Material wall = hertz_material("wall", kInf, 0.0, 1.0, e_in);
      const double r = 0.1, v = 0.2;
      const Hertz ref = hertz_theory(70e9 / 0.91, r, testing::sphere_mass(r, 2699.0), v);
      SystemSpec spec;
      spec.materials = {al, wall};
      spec.particles = {sphere({0, 0, r + 1e-5}, {0, 0, -v}, r, "al")};
      spec.walls = {testing::plane({0, 0, 0}, {0, 0, 1}, "wall")};
      spec.run.contact_model = "hertz_mindlin";
      spec.run.gravity = Vec3::Zero();
      spec.run.model_options.normal_tension = tension;
      spec.run.time_step_s = ref.duration / 2000.0;
      Engine e(spec);
      auto gap = [](const Engine& en) {
        return en.particles().position[0].z() - en.particles().radius[0];
      };
      ASSERT_TRUE(testing::record_collision(e, gap, 1000000).complete());
      testing::report(std::string("test 3 sphere-plane e") + (tension ? " tension" : " clamped"),
                      e.particles().velocity[0].z() / v, e_in);
      EXPECT_NEAR(e.particles().velocity[0].z() / v, e_in, 0.02 * e_in);

      if (!tension) {
        Material glass = hertz_material("glass", 48e9, 0.2, 2800.0, e_in);
        double e_out = 0.0;
        const Hertz ref2 =
            hertz_theory(48e9 / 1.92, 0.005, testing::sphere_mass(0.01, 2800.0) / 2, 7.8);
        ASSERT_TRUE(two_spheres(glass, 0.01, 3.9, ref2.duration / 2000.0, &e_out).complete());
        testing::report("test 3 sphere-sphere e clamped", e_out, e_in);
        EXPECT_NEAR(e_out, e_in, 0.02 * e_in);
      }
    }
  }
}

// Test 4: oblique impact on a rigid plane at constant speed 3.9 m/s, incidence 5-85 deg from
// the normal; alumina sphere (E = 380 GPa, nu = 0.23, rho = 4000 kg/m^3, R = 2.55 mm),
// mu = 0.092, elastic (e = 1). Normal: Hertz theory within 2 % at every angle. Gross sliding
// (tan(theta) > 7/2 mu (1 + e), here theta > 32.8 deg) follows the rigid-body impulse solution:
//   vt' = vt - mu (1 + e) vn, omega' = 5/2 mu (1 + e) vn / R, rebound angle atan(vt' / (e vn)),
// tangential restitution of the contact point (vt' - omega' R) / vt = 1 - 7/2 mu (1 + e) / tan.
// Tolerance 2 %.
TEST(ChungOoi, Test4ObliqueImpact) {
  const double r = 2.55e-3, speed = 3.9, mu = 0.092, e_in = 1.0;
  const Material alumina = hertz_material("alumina", 380e9, 0.23, 4000.0, e_in, mu);
  const Material wall = rigid_wall(e_in, mu);
  const double m = testing::sphere_mass(r, 4000.0);
  for (double deg = 5.0; deg <= 85.0; deg += 5.0) {
    SCOPED_TRACE(::testing::Message() << "incidence " << deg << " deg");
    const double vn = speed * std::cos(deg * kDeg), vt = speed * std::sin(deg * kDeg);
    const Hertz ref = hertz_theory(380e9 / (1.0 - 0.23 * 0.23), r, m, vn);
    const auto out = sphere_on_plane(alumina, wall, r, {vt, 0, -vn}, ref.duration / 2000.0);
    ASSERT_TRUE(out.rec.complete());
    EXPECT_NEAR(out.rec.max_overlap / ref.overlap, 1.0, 0.02);
    EXPECT_NEAR(out.rec.duration() / ref.duration, 1.0, 0.02);
    EXPECT_NEAR(out.velocity.z() / vn, e_in, 0.02);
    // Peak force: the normal component (the tangential one adds mu Fn in quadrature).
    EXPECT_NEAR(out.rec.max_force / (ref.force * std::sqrt(1.0 + mu * mu)), 1.0, 0.02);
    if (std::tan(deg * kDeg) > 3.5 * mu * (1.0 + e_in) * 1.2) {
      const double vt_ref = vt - mu * (1.0 + e_in) * vn;
      const double spin_ref = 2.5 * mu * (1.0 + e_in) * vn / r;
      EXPECT_NEAR(out.velocity.x() / vt_ref, 1.0, 0.02);
      EXPECT_NEAR(out.spin.y() / spin_ref, 1.0, 0.02);
      EXPECT_NEAR(std::atan2(out.velocity.x(), out.velocity.z()) / std::atan2(vt_ref, e_in * vn),
                  1.0, 0.02);
      const double et_ref = 1.0 - 3.5 * mu * (1.0 + e_in) / std::tan(deg * kDeg);
      const std::string at = " at " + std::to_string(static_cast<int>(deg)) + " deg";
      testing::report("test 4 rebound spin [rad/s]" + at, out.spin.y(), spin_ref);
      testing::report("test 4 tangential restitution" + at,
                      (out.velocity.x() - out.spin.y() * r) / vt, et_ref);
      EXPECT_NEAR((out.velocity.x() - out.spin.y() * r) / vt / et_ref, 1.0, 0.02);
    }
  }
}

}  // namespace
}  // namespace silosense::dem
