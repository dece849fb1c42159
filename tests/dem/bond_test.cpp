// Contact bonds (linear_pfc+bond, PFC's contact bond): the model against its definition and a
// bonded pair against the energy balance of a linear spring that breaks at its strength.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_util.h"
#include "silosense/dem/contact_bond.h"

namespace silosense::dem {
namespace {

using testing::linear_material;
using testing::sphere;

Material bonded_material(double kn, double friction, double normal_strength,
                         double shear_strength) {
  Material m = linear_material("pe", kn, 0.0, friction);
  m.bond_normal_strength = normal_strength;
  m.bond_shear_strength = shear_strength;
  return m;
}

ContactGeometry geometry(double overlap, const Vec3& rel_velocity, double dt) {
  ContactGeometry g{};
  g.normal = Vec3::UnitX();
  g.overlap = overlap;
  g.rel_velocity = rel_velocity;
  g.rel_angvel = Vec3::Zero();
  g.radius_eff = 0.005;
  g.mass_eff = 1e-3;
  g.dt = dt;
  return g;
}

// Reference: the definition (Potyondy & Cundall 2004, 2.2). Pulled apart at a constant rate, a
// bonded contact pulls back with kn |overlap| until that reaches the normal strength, then
// carries nothing. Pair kn is the series value, 1e5 / 2.
TEST(ContactBond, NormalTensionUpToTheStrengthThenNothing) {
  const Material m = bonded_material(1e5, 0.5, 2.0, 1e9);
  const auto p = LinearPfcBond::Params::combine(m, m, {});
  double h[4] = {0, 0, 0, 0};
  LinearPfcBond::make_bond(h);
  const double dt = 1e-5, rate = 1e-3;  // separation speed [m/s]
  double peak_tension = 0.0;
  int broken_at = -1;
  for (int k = 0; k < 10000 && broken_at < 0; ++k) {
    const double overlap = 1e-6 - rate * dt * k;
    const auto f = LinearPfcBond::evaluate(p, geometry(overlap, Vec3(rate, 0, 0), dt), h);
    if (!LinearPfcBond::bonded(h)) {
      broken_at = k;
      EXPECT_EQ(f.force.norm(), 0.0);
    } else {
      EXPECT_NEAR(f.normal_force, 0.5e5 * overlap, 1e-12);
      peak_tension = std::max(peak_tension, -f.normal_force);
    }
  }
  ASSERT_GT(broken_at, 0);
  // One step below the strength at most: 0.5e5 N/m x 1e-8 m per step.
  EXPECT_NEAR(peak_tension, 2.0, 0.5e5 * rate * dt);
  EXPECT_LT(peak_tension, 2.0);
}

// Sheared at a constant rate under a fixed overlap: the bonded spring goes on past mu Fn without
// slipping and breaks at the shear strength; from then on the contact slides at mu Fn (Coulomb).
TEST(ContactBond, ShearPastFrictionUpToTheStrengthThenCoulomb) {
  const double kn = 1e5, overlap = 1e-4, mu = 0.2, strength = 10.0;
  const Material m = bonded_material(kn, mu, 1e9, strength);
  const auto p = LinearPfcBond::Params::combine(m, m, {});
  const double fn = 0.5 * kn * overlap;  // 5 N, so mu Fn = 1 N
  double h[4] = {0, 0, 0, 0};
  LinearPfcBond::make_bond(h);
  const double dt = 1e-5, v = 1e-2;
  double peak = 0.0;
  bool broke = false;
  for (int k = 0; k < 20000; ++k) {
    const auto f = LinearPfcBond::evaluate(p, geometry(overlap, Vec3(0, v, 0), dt), h);
    const double fs = std::abs(f.force.y());
    if (LinearPfcBond::bonded(h)) {
      // Elastic: ks (k + 1) v dt, far above mu Fn once k is large.
      EXPECT_NEAR(fs, 0.5 * kn * (k + 1) * v * dt, 1e-9);
      peak = std::max(peak, fs);
    } else {
      broke = true;
      EXPECT_NEAR(fs, mu * fn, 1e-9) << "step " << k;
    }
  }
  ASSERT_TRUE(broke);
  EXPECT_GT(peak, 5.0 * mu * fn);
  EXPECT_NEAR(peak, strength, 0.5 * kn * v * dt);
}

double separation(const Engine& e) {
  const auto& p = e.particles();
  return (p.position[1] - p.position[0]).norm() - p.radius[0] - p.radius[1];
}

// Two bonded spheres flying apart (no damping, no gravity). Reference: energy of the pair's
// linear spring k = kn / 2 with m* = m / 2. Strong bond: they oscillate about contact and stay
// bonded, the largest separation is v_rel sqrt(m* / k). Weak bond (strength S below k times that
// amplitude): it breaks at tension S and the pair leaves with
// v_rel^2 = v0_rel^2 + k d0^2 / m* - S^2 / (k m*). Tolerance 0.5 %.
TEST(ContactBond, BondedPairKeepsOrBreaksByTheEnergyBalance) {
  const double r = 0.01, kn = 1e5, v0 = 0.05, d0 = 1e-5;
  const double m = testing::sphere_mass(r, 2500.0), k = kn / 2.0, ms = m / 2.0;
  const double amplitude = std::sqrt((2 * v0) * (2 * v0) * ms / k + d0 * d0);
  for (double strength : {2.0 * k * amplitude, 0.5 * k * amplitude}) {
    SystemSpec spec;
    spec.materials = {bonded_material(kn, 0.5, strength, 1e9)};
    spec.run.contact_model = "linear_pfc+bond";
    spec.run.gravity = Vec3::Zero();
    spec.particles = {sphere({-(r - 0.5 * d0), 0, 0}, {-v0, 0, 0}, r, "pe"),
                      sphere({r - 0.5 * d0, 0, 0}, {v0, 0, 0}, r, "pe")};
    const double period = 2.0 * std::numbers::pi * std::sqrt(ms / k);
    spec.run.time_step_s = period / 4000.0;
    Engine e(spec);
    e.step();  // the first force pass records the touching pair
    ASSERT_EQ(e.bond_touching_pairs(), 1u);
    double widest = 0.0;
    for (int s = 0; s < 8000; ++s) {
      e.step();
      widest = std::max(widest, separation(e));
    }
    const auto& p = e.particles();
    const double v_rel = (p.velocity[1] - p.velocity[0]).x();
    if (strength > k * amplitude) {
      EXPECT_EQ(e.bonded_pair_count(), 1u);
      testing::report("widest separation of a bonded pair [m]", widest, amplitude);
      EXPECT_NEAR(widest / amplitude, 1.0, 0.005);
    } else {
      EXPECT_EQ(e.bonded_pair_count(), 0u);
      const double expected =
          std::sqrt((2 * v0) * (2 * v0) + k * d0 * d0 / ms - strength * strength / (k * ms));
      testing::report("leaving speed after the bond broke [m/s]", v_rel, expected);
      EXPECT_NEAR(v_rel / expected, 1.0, 0.005);
    }
  }
}

// A bond model with zero strengths makes no bonds; other models have none.
TEST(ContactBond, NoStrengthNoBonds) {
  for (const char* model : {"linear_pfc+bond", "linear_pfc"}) {
    SystemSpec spec;
    spec.materials = {bonded_material(1e5, 0.5, 0.0, 0.0)};
    spec.run.contact_model = model;
    spec.run.gravity = Vec3::Zero();
    spec.particles = {sphere({-0.00999, 0, 0}, Vec3::Zero(), 0.01, "pe"),
                      sphere({0.00999, 0, 0}, Vec3::Zero(), 0.01, "pe")};
    Engine e(spec);
    e.step();
    EXPECT_EQ(e.bond_touching_pairs(), 0u) << model;
    EXPECT_EQ(e.bonded_pair_count(), 0u) << model;
  }
}

}  // namespace
}  // namespace silosense::dem
