// Linear (PFC) contact against the damped-oscillator solution, particle-particle and
// particle-wall, with and without viscous tension; linear momentum in isolated collisions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.h"

namespace silosense::dem {
namespace {

using testing::linear_material;
using testing::sphere;

constexpr double kPi = std::numbers::pi;

struct Oscillator {
  double duration;
  double restitution;
};

// Free damped oscillator m x'' + c x' + k x = 0, x(0) = 0, x'(0) = v0, beta = c / (2 sqrt(k m)).
// With tension: contact ends at x = 0, t = pi / wd, e = exp(-pi beta / sqrt(1 - beta^2)).
// Clamped (F = k x + c x' >= 0): the force vanishes first, at wd t* = pi - atan2(2 a wd, w0^2 -
// 2 a^2) with a = beta w0; the sphere then leaves at constant speed x'(t*), and the overlap ends
// at t* + x(t*) / |x'(t*)|.
Oscillator oscillator(double k, double m, double beta, bool tension) {
  const double w0 = std::sqrt(k / m);
  const double wd = w0 * std::sqrt(1.0 - beta * beta);
  if (tension) return {kPi / wd, std::exp(-kPi * beta / std::sqrt(1.0 - beta * beta))};
  const double a = beta * w0;
  const double ts = (kPi - std::atan2(2.0 * a * wd, w0 * w0 - 2.0 * a * a)) / wd;
  const double x = std::exp(-a * ts) * std::sin(wd * ts) / wd;  // per unit v0
  const double v = std::exp(-a * ts) * (std::cos(wd * ts) - a / wd * std::sin(wd * ts));
  return {ts + x / -v, -v};
}

struct Case {
  double beta;
  bool tension;
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << "beta " << c.beta << (c.tension ? " tension" : " clamped");
}

class LinearRestitution : public ::testing::TestWithParam<Case> {};

// Reference: the oscillator above. Tolerance 0.5 % on contact duration and restitution.
TEST_P(LinearRestitution, ParticleParticle) {
  const Case c = GetParam();
  const double r = 0.01, kn = 1e5, v0 = 0.5;
  SystemSpec spec;
  spec.materials = {linear_material("glass", kn, c.beta)};
  spec.particles = {sphere({-0.011, 0, 0}, {v0, 0, 0}, r, "glass"),
                    sphere({0.011, 0, 0}, {-v0, 0, 0}, r, "glass")};
  spec.run.gravity = Vec3::Zero();
  spec.run.model_options.normal_tension = c.tension;
  const double m = testing::sphere_mass(r, 2500.0);
  const Oscillator ref = oscillator(kn / 2.0, m / 2.0, c.beta, c.tension);  // series k, m* = m/2
  spec.run.time_step_s = ref.duration / 2000.0;
  Engine e(spec);
  auto gap = [](const Engine& en) {
    const auto& p = en.particles();
    return (p.position[1] - p.position[0]).norm() - p.radius[0] - p.radius[1];
  };
  const auto rec = testing::record_collision(e, gap, 100000);
  ASSERT_TRUE(rec.complete());
  const auto& p = e.particles();
  const double v_rel = (p.velocity[1] - p.velocity[0]).x();
  testing::report("pp duration [s]", rec.duration(), ref.duration);
  testing::report("pp restitution", v_rel / (2.0 * v0), ref.restitution);
  EXPECT_NEAR(rec.duration() / ref.duration, 1.0, 0.005) << "beta " << c.beta;
  EXPECT_NEAR(v_rel / (2.0 * v0) / ref.restitution, 1.0, 0.005) << "beta " << c.beta;
}

TEST_P(LinearRestitution, ParticleWall) {
  const Case c = GetParam();
  const double r = 0.01, kn = 1e5, v0 = 0.5;
  SystemSpec spec;
  // Wall twice as stiff as the particle: springs in series give k = 2/3 kn.
  spec.materials = {linear_material("ball", kn, c.beta),
                    linear_material("steel", 2.0 * kn, c.beta)};
  spec.particles = {sphere({0, 0, 0.0105}, {0, 0, -v0}, r, "ball")};
  spec.walls = {testing::plane({0, 0, 0}, {0, 0, 1}, "steel")};
  spec.run.gravity = Vec3::Zero();
  spec.run.model_options.normal_tension = c.tension;
  const double m = testing::sphere_mass(r, 2500.0);
  const Oscillator ref = oscillator(2.0 / 3.0 * kn, m, c.beta, c.tension);
  spec.run.time_step_s = ref.duration / 2000.0;
  Engine e(spec);
  auto gap = [](const Engine& en) {
    return en.particles().position[0].z() - en.particles().radius[0];
  };
  const auto rec = testing::record_collision(e, gap, 100000);
  ASSERT_TRUE(rec.complete());
  testing::report("pw duration [s]", rec.duration(), ref.duration);
  testing::report("pw restitution", e.particles().velocity[0].z() / v0, ref.restitution);
  EXPECT_NEAR(rec.duration() / ref.duration, 1.0, 0.005) << "beta " << c.beta;
  EXPECT_NEAR(e.particles().velocity[0].z() / v0 / ref.restitution, 1.0, 0.005)
      << "beta " << c.beta;
}

INSTANTIATE_TEST_SUITE_P(Damping, LinearRestitution,
                         ::testing::Values(Case{0.05, true}, Case{0.2, true}, Case{0.4, true},
                                           Case{0.6, true}, Case{0.05, false}, Case{0.2, false},
                                           Case{0.4, false}, Case{0.6, false}),
                         [](const auto& tp) {
                           return std::string(tp.param.tension ? "Tension" : "Clamped") + "Beta" +
                                  std::to_string(static_cast<int>(tp.param.beta * 100));
                         });

// The default (clamped) normal force never pulls: the restitution exceeds the textbook value.
TEST(LinearRestitution, ClampedIsAboveTextbook) {
  for (double beta : {0.2, 0.4, 0.6}) {
    EXPECT_GT(oscillator(1.0, 1.0, beta, false).restitution,
              oscillator(1.0, 1.0, beta, true).restitution);
  }
}

// Reference: Newton's third law; each pair force enters both particles with opposite signs, so
// total momentum changes only by round-off (relative 1e-13) in an oblique, frictional, damped,
// unequal-size collision with spin.
TEST(Momentum, ConservedInIsolatedCollision) {
  SystemSpec spec;
  spec.materials = {linear_material("a", 1e5, 0.3, 0.5),
                    linear_material("b", 3e5, 0.1, 0.3, 1200.0)};
  spec.particles = {sphere({-0.02, 0.003, 0.001}, {1.0, 0.1, -0.2}, 0.01, "a"),
                    sphere({0.01, 0, 0}, {-0.5, 0.0, 0.3}, 0.015, "b")};
  spec.particles[0].angular_velocity = Vec3(10, -30, 5);
  spec.run.gravity = Vec3::Zero();
  spec.run.time_step_s = 1e-6;
  Engine e(spec);
  auto momentum = [&] {
    const auto& p = e.particles();
    return Vec3(p.velocity[0] / p.inv_mass[0] + p.velocity[1] / p.inv_mass[1]);
  };
  const Vec3 before = momentum();
  std::size_t touching = 0;
  for (int k = 0; k < 40000; ++k) {
    e.step();
    touching += e.contact_count();
  }
  EXPECT_GT(touching, 100u);
  EXPECT_EQ(e.contact_count(), 0u);
  EXPECT_LT((momentum() - before).norm(), 1e-13 * before.norm());
}

}  // namespace
}  // namespace silosense::dem
