// Triaxial test verification: the measured modulus of a regular packing against the lattice's
// analytic value, and the servo holding the confining stress while the sample is loaded.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "dem_test_util.h"
#include "silosense/scenario/triaxial.h"

namespace silosense::scenario {
using namespace silosense::dem;
namespace {

using testing::linear_material;
using testing::report;

// Simple cubic lattice of equal spheres (radius r, spacing 2r) in columns along z, between rigid
// platens. Each contact is a linear spring k (two grains of kn = 2k in series); a platen touches
// the end grain with kn = 2k (rigid wall in series with the grain), i.e. half a contact. A column
// of n grains is then n springs of k in series: stiffness k / n, length L = 2 r n. Under uniaxial
// strain along the lattice axis the lateral contacts do not change, so with N columns each owning
// an area (2r)^2: E = (N k / n) / (N (2r)^2) * 2 r n = k / (2 r) (the lattice's C33 for
// nearest-neighbour central springs). Our platens have the area pi R^2 of the enclosing cylinder,
// so the measured modulus is E_ref = k / (2 r) * N (2r)^2 / (pi R^2). Tolerance 5 % (the strain
// measure (L - L0) / mean L and the loading rate differ from the static limit by < 0.5 %).
TriaxialResult lattice_run(double friction) {
  const double r = 0.05, k = 1.0e7, R = 0.5;
  const int n = 8;
  SystemSpec spec;
  spec.materials = {
      linear_material("grain", 2.0 * k, 0.0, friction, 1000.0),
      linear_material("platen", std::numeric_limits<double>::infinity(), 0.0, friction)};
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j) {
      const double x = 2.0 * r * i, y = 2.0 * r * j;
      if (std::hypot(x, y) + r > R - 0.01) continue;
      for (int m = 0; m < n; ++m)
        spec.particles.push_back(
            testing::sphere(Vec3(x, y, r + 2.0 * r * m), Vec3::Zero(), r, "grain"));
    }
  const double L = 2.0 * r * n;
  spec.walls = {testing::plane(Vec3::Zero(), Vec3::UnitZ(), "platen", "bottom"),
                testing::plane(Vec3(0, 0, L), -Vec3::UnitZ(), "platen", "top"),
                WallSpec{"lateral", CylinderWall{0, 0, R, -L, 2 * L}, "platen", std::nullopt}};
  spec.run.time_step_safety = 0.2;
  TriaxialLoading load;
  load.confining_stress_pa = 0.0;  // no lateral stress: the lattice stands alone
  load.strain_rate_per_s = 0.05;
  load.strain_path = {0.002, 0.001};
  load.record_every_steps = 10;
  return run_triaxial_cell(spec, load);
}

double lattice_reference(std::size_t particles) {
  const double r = 0.05, k = 1.0e7, R = 0.5;
  const double columns = static_cast<double>(particles) / 8.0;
  return k / (2.0 * r) * columns * 4.0 * r * r / (std::numbers::pi * R * R);
}

TEST(Triaxial, SimpleCubicLatticeModulusFrictionless) {
  const auto res = lattice_run(0.0);
  const double ref = lattice_reference(res.particles);
  report("lattice E (frictionless) [Pa]", res.young_modulus_pa, ref);
  EXPECT_NEAR(res.young_modulus_pa, ref, 0.05 * ref);
  // Uniaxial strain: no lateral motion, so eps_v = eps_a and nu = 0.
  EXPECT_NEAR(res.poisson_ratio, 0.0, 0.01);
  // The thesis-style fit over 0.06-0.16 % of the first loading sees the same elastic lattice.
  report("lattice E, first loading 0.06-0.16 % [Pa]", res.young_modulus_loading_pa, ref);
  EXPECT_NEAR(res.young_modulus_loading_pa, ref, 0.05 * ref);
  EXPECT_NEAR(res.poisson_ratio_loading, 0.0, 0.01);
}

TEST(Triaxial, SimpleCubicLatticeModulusFrictional) {
  const auto res = lattice_run(0.5);
  const double ref = lattice_reference(res.particles);
  report("lattice E (friction 0.5) [Pa]", res.young_modulus_pa, ref);
  EXPECT_NEAR(res.young_modulus_pa, ref, 0.05 * ref);
}

// A small random sample of the thesis' polyethylene (kn = ks = 1e8 N/m, density 820) generated
// by radius expansion, consolidated to 1 MPa and loaded/unloaded/reloaded. Reference: the
// requested confining stress; tolerance 0.5 % (the thesis' sig_tol), on the stress averaged over
// each 50-step record interval.
constexpr const char* kSmallSample = R"(
name = "small_triaxial"
[run]
time_step_safety = 0.5
[material.pe]
density = 820.0
kn = 1.0e8
ks = 1.0e8
friction = 0.5
[material.platen]
density = 7850.0
kn = 1.0e8
ks = 1.0e8
friction = 0.0
[triaxial]
material = "pe"
wall_material = "platen"
height = 0.8
diameter = 0.5
particles = 0
radius_min = 0.02
radius_max = 0.04
porosity = 0.40
confining_stress = 1.0e6
strain_rate = 0.05
strain_path = [0.003, 0.0015, 0.004]
)";

TEST(Triaxial, ServoHoldsConfiningStressDuringLoading) {
  const auto scenario = parse_triaxial_scenario(kSmallSample, "small_triaxial.toml");
  TriaxialOptions serial;
  serial.threads = 1;  // thread independence has its own test below
  const auto res = run_triaxial(scenario, serial);
  std::printf("%s\n", res.message.c_str());
  ASSERT_TRUE(res.consolidated);
  ASSERT_GT(res.samples.size(), 20u);
  report("max |sigma_r - sigma_c| / sigma_c during loading", res.max_confining_error, 0.005);
  EXPECT_LE(res.max_confining_error, 0.005);
  // The sample was loaded: deviatoric stress builds up (> 10 % of the confinement).
  EXPECT_GT(res.peak_deviatoric_stress_pa, 0.1e6);
}

// Contact bonds on the consolidated sample (linear_pfc+bond; the thesis' bonded runs, figures
// 6.22-6.25): bonded grains cannot slide, so the sample carries a higher deviatoric stress at the
// same strain than the unbonded one, and the weaker bonds break as it is loaded. Reference: the
// thesis' ordering (stronger bonds fail at a larger stress), no figure to match.
TEST(Triaxial, BondsStiffenTheSampleAndBreakUnderLoad) {
  auto run = [](const std::string& model, double strength) {
    std::string text = kSmallSample;
    // Every bonded contact sticks, and a grain held by sticking shear springs rotates faster
    // than sqrt(k / m): the thesis preset's 0.2 of the stable step (docs/validation.md).
    text.replace(text.find("time_step_safety = 0.5"), 22,
                 "time_step_safety = 0.2\ncontact_model = \"" + model + "\"");
    const std::string pe = "friction = 0.5\n[material.platen]";
    text.replace(
        text.find(pe), pe.size(),
        fmt::format("friction = 0.5\nbond_normal_strength = {0}\nbond_shear_strength = {0}\n"
                    "[material.platen]",
                    strength));
    text.replace(text.find("strain_path = [0.003, 0.0015, 0.004]"), 37, "strain_path = [0.004]");
    TriaxialOptions serial;
    serial.threads = 1;
    return run_triaxial(parse_triaxial_scenario(text, "bonded.toml"), serial);
  };
  const auto plain = run("linear_pfc", 0.0);
  const auto weak = run("linear_pfc+bond", 2.0e3);
  const auto strong = run("linear_pfc+bond", 1.0e6);
  std::printf(
      "peak sigma_d: unbonded %.4g kPa, bonds 2 kN %.4g kPa (%zu of %zu intact), "
      "bonds 1 MN %.4g kPa (%zu of %zu intact)\n",
      1e-3 * plain.peak_deviatoric_stress_pa, 1e-3 * weak.peak_deviatoric_stress_pa,
      weak.bonds_intact, weak.bonds_formed, 1e-3 * strong.peak_deviatoric_stress_pa,
      strong.bonds_intact, strong.bonds_formed);
  EXPECT_EQ(plain.bonds_formed, 0u);
  EXPECT_GT(strong.bonds_formed,
            plain.particles);  // a consolidated sample has > 2 contacts per grain
  EXPECT_EQ(strong.bonds_intact, strong.bonds_formed);
  EXPECT_GT(weak.bonds_formed, 0u);
  EXPECT_LT(weak.bonds_intact, weak.bonds_formed);
  EXPECT_GT(strong.peak_deviatoric_stress_pa, 1.2 * plain.peak_deviatoric_stress_pa);
  EXPECT_GE(strong.peak_deviatoric_stress_pa, weak.peak_deviatoric_stress_pa);
}

// The servo, the wall forces and the fill are serial or gathered in a fixed order, so the whole
// test gives the same bits for one and two threads (about 650 grains: above the 512 at which
// the engine's loops go parallel).
TEST(Triaxial, IdenticalForOneAndTwoThreads) {
  std::string text = kSmallSample;
  auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("height = 0.8", "height = 0.6");
  replace("diameter = 0.5", "diameter = 0.35");
  replace("radius_min = 0.02", "radius_min = 0.015");
  replace("radius_max = 0.04", "radius_max = 0.03");
  // Few steps: two OpenMP threads on a loaded two-core machine pay for every barrier.
  replace("strain_rate = 0.05", "strain_rate = 0.2");
  replace("strain_path = [0.003, 0.0015, 0.004]",
          "strain_path = [0.001, 0.0005]\nconsolidation_max_time = 0.02");
  const auto scenario = parse_triaxial_scenario(text, "tiny_triaxial.toml");
  TriaxialOptions one, two;
  one.threads = 1;
  two.threads = 2;
  // The fill is plain engine stepping (covered by the engine's determinism test); the cell run
  // adds the servo and the wall forces.
  const SystemSpec sample = make_triaxial_sample(scenario, one);
  const auto a = run_triaxial_cell(sample, scenario.loading, one);
  const auto b = run_triaxial_cell(sample, scenario.loading, two);
  std::printf("%s\n1 thread: %lld steps in %.2f s; 2 threads: %.2f s\n", a.message.c_str(),
              static_cast<long long>(a.steps), a.wall_time_s, b.wall_time_s);
  ASSERT_GE(a.particles, 512u);
  ASSERT_GT(a.samples.size(), 5u);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    EXPECT_EQ(a.samples[k].axial_stress_pa, b.samples[k].axial_stress_pa) << k;
    EXPECT_EQ(a.samples[k].radial_stress_pa, b.samples[k].radial_stress_pa) << k;
    EXPECT_EQ(a.samples[k].volumetric_strain, b.samples[k].volumetric_strain) << k;
  }
  EXPECT_EQ(a.young_modulus_pa, b.young_modulus_pa);
}

}  // namespace
}  // namespace silosense::scenario
