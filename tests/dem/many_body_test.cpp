// Many-body checks: energy conservation of an elastic frictionless gas in a box, and results
// identical bit for bit for 1 and 2 threads.
#include <gtest/gtest.h>

#include <random>

#include "dem_test_util.h"

namespace silosense::dem {
namespace {

using testing::linear_material;
using testing::sphere;

// Particles whose id, position, velocity or spin differ in any bit between two frames of the
// same size.
std::size_t particles_differing(const io::Frame& a, const io::Frame& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    n += a.id[i] != b.id[i] || a.position[i] != b.position[i] || a.velocity[i] != b.velocity[i] ||
         a.angular_velocity[i] != b.angular_velocity[i];
  }
  return n;
}

// n^3 spheres of radius r on a lattice of spacing a inside a closed box of six planes.
SystemSpec box_of_spheres(int n, double r, double a, double speed, const Material& m,
                          unsigned seed) {
  SystemSpec spec;
  spec.materials = {m};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double half = 0.5 * n * a;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const Vec3 x(-half + (i + 0.5) * a, -half + (j + 0.5) * a, -half + (k + 0.5) * a);
        spec.particles.push_back(sphere(x, speed * Vec3(u(rng), u(rng), u(rng)), r, m.name));
      }
    }
  }
  for (int d = 0; d < 3; ++d) {
    for (double s : {-1.0, 1.0}) {
      Vec3 p = Vec3::Zero(), nrm = Vec3::Zero();
      p[d] = s * half;
      nrm[d] = -s;
      spec.walls.push_back(testing::plane(p, nrm, m.name));
    }
  }
  spec.run.gravity = Vec3::Zero();
  spec.run.threads = 1;
  return spec;
}

// Reference: with no damping and no friction the contact forces are conservative, and velocity
// Verlet (symplectic) keeps kinetic + elastic energy within a bounded oscillation. Tolerance
// 0.1 % of the initial energy over the whole run, sampled every 500 steps.
double max_energy_drift(long steps, long* contacts_seen, const std::string& model = "linear_pfc") {
  Material m = linear_material("elastic", 1e5, 0.0, 0.0);
  m.young_modulus = 5e7;
  m.poisson_ratio = 0.3;
  m.restitution = 1.0;
  SystemSpec spec = box_of_spheres(10, 0.01, 0.03, 1.0, m, 7);
  spec.run.contact_model = model;
  spec.run.time_step_safety = 0.05;  // about 60 steps per particle-particle contact
  Engine e(spec);
  const double e0 = e.energy().total_j();
  double drift = 0.0;
  *contacts_seen = 0;
  for (long k = 0; k < steps; ++k) {
    e.step();
    if (k % 500 == 0) {
      drift = std::max(drift, std::abs(e.energy().total_j() / e0 - 1.0));
      *contacts_seen += static_cast<long>(e.contact_count());
    }
  }
  return std::max(drift, std::abs(e.energy().total_j() / e0 - 1.0));
}

TEST(EnergyConservation, ThousandSpheresTenThousandSteps) {
  long contacts = 0;
  const double drift = max_energy_drift(10000, &contacts);
  testing::report("energy drift, 1,000 spheres, 10,000 steps", drift, 1e-3);
  EXPECT_GT(contacts, 20);
  EXPECT_LT(drift, 1e-3);
}

// Same with Hertz-Mindlin: checks its elastic energy 8/15 E* sqrt(R*) d^2.5 as well.
TEST(EnergyConservation, HertzThousandSpheresTenThousandSteps) {
  long contacts = 0;
  const double drift = max_energy_drift(10000, &contacts, "hertz_mindlin");
  testing::report("Hertz energy drift, 1,000 spheres, 10,000 steps", drift, 1e-3);
  EXPECT_GT(contacts, 20);
  EXPECT_LT(drift, 1e-3);
}

TEST(EnergyConservation, ThousandSpheresHundredThousandSteps) {
  long contacts = 0;
  const double drift = max_energy_drift(100000, &contacts);
  testing::report("energy drift, 1,000 spheres, 100,000 steps", drift, 1e-3);
  EXPECT_GT(contacts, 200);
  EXPECT_LT(drift, 1e-3);
}

// Reference: the force pass writes one slot per contact and gathers per particle in list order,
// so the thread count cannot change a single bit. 2,000 spheres settle under gravity with
// friction, damping and rolling resistance; positions must be equal (EXPECT_EQ on doubles).
TEST(Determinism, SettlingIsIdenticalForOneAndTwoThreads) {
  Material m = linear_material("grain", 1e5, 0.3, 0.5);
  m.rolling_friction = 0.05;
  m.rolling_damping = 0.3;
  SystemSpec spec = box_of_spheres(13, 0.01, 0.021, 0.2, m, 11);  // 2,197 spheres
  spec.run.gravity = Vec3(0, 0, -9.81);
  spec.run.contact_model = "linear_pfc+rolling_epsd";
  auto run = [&](int threads) {
    SystemSpec s = spec;
    s.run.threads = threads;
    Engine e(s);
    for (int k = 0; k < 1500; ++k) e.step();
    EXPECT_GT(e.neighbor_rebuilds(), 2u);
    EXPECT_GT(e.contact_count(), 2000u);
    return e.frame();
  };
  const io::Frame one = run(1);
  const io::Frame two = run(2);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(particles_differing(one, two), 0u);
}

// Reference: the scalar pass 1 (LinearPfc::evaluate one contact at a time). The SSE (2 lanes),
// AVX (4 lanes) and AVX-512 (8 lanes) kernels (each where the CPU has it, else the widest it
// has) do the same IEEE operations in the same order per lane, so a settling bed of two grain
// materials (per-lane parameters; sticking and sliding contacts; separations that clear slots;
// rows whose touching pairs do not fill the lanes) must come out bit for bit the same, with and
// without normal tension.
TEST(Determinism, VectorPairKernelsMatchOneAtATime) {
  Material soft = linear_material("soft", 1e5, 0.3, 0.5);
  Material hard = linear_material("hard", 3e5, 0.6, 0.2);
  hard.density = 1800.0;
  SystemSpec spec = box_of_spheres(12, 0.01, 0.021, 0.3, soft, 5);  // 1,728 spheres
  spec.materials.push_back(hard);
  for (std::size_t i = 0; i < spec.particles.size(); i += 3) spec.particles[i].material = "hard";
  spec.run.gravity = Vec3(0, 0, -9.81);
  for (bool tension : {false, true}) {
    auto run = [&](int lanes) {
      SystemSpec s = spec;
      s.run.model_options.normal_tension = tension;
      s.run.model_options.pair_lanes = lanes;
      Engine e(s);
      for (int k = 0; k < 4000; ++k) e.step();
      EXPECT_GT(e.neighbor_rebuilds(), 2u);
      EXPECT_GT(e.contact_count(), 1000u);
      return e.frame();
    };
    const io::Frame one = run(1);
    for (int lanes : {2, 4, 8}) {
      const io::Frame vec = run(lanes);
      ASSERT_EQ(one.size(), vec.size());
      EXPECT_EQ(particles_differing(one, vec), 0u)
          << "normal_tension " << tension << ", " << lanes << " lanes";
    }
  }
}

// Reference: Engine::run_steps shares a pass between a step's closing half kick and the next
// step's opening kick and drift, doing the same operations on the same values, so N steps run
// at once must equal N calls of step() bit for bit: with and without local damping, across
// guard checks (every 37 steps here, which close alone), a floor removed mid-run, a side wall
// moving, list rebuilds, and on 1 and 2 threads.
TEST(Determinism, RunOfStepsEqualsSingleSteps) {
  Material m = linear_material("grain", 1e5, 0.3, 0.5);
  SystemSpec spec = box_of_spheres(10, 0.01, 0.021, 0.2, m, 3);  // 1,000 spheres
  spec.run.gravity = Vec3(0, 0, -9.81);
  spec.run.guard_every_steps = 37;
  // Below the floor (wall 4, z = -half), a second floor that takes over when it goes.
  const double half = 0.5 * 10 * 0.021;
  spec.walls[4].remove_at_s = 0.02;
  spec.walls.push_back(testing::plane(Vec3(0, 0, -half - 0.05), Vec3::UnitZ(), m.name));
  for (std::size_t w = 0; w < spec.walls.size(); ++w)
    spec.walls[w].name = "wall" + std::to_string(w);
  for (double damping : {0.0, 0.7}) {
    for (int threads : {1, 2}) {
      SystemSpec s = spec;
      s.run.local_damping = damping;
      s.run.threads = threads;
      Engine single(s), batched(s);
      const WallId side_a = single.wall(s.walls[0].name), side_b = batched.wall(s.walls[0].name);
      single.set_wall_velocity(side_a, Vec3(0.05, 0, 0));
      batched.set_wall_velocity(side_b, Vec3(0.05, 0, 0));
      for (int chunk : {1, 7, 250, 1, 900}) {
        for (int k = 0; k < chunk; ++k) single.step();
        batched.run_steps(chunk);
        ASSERT_EQ(single.step_index(), batched.step_index());
      }
      EXPECT_GT(batched.neighbor_rebuilds(), 2u);
      const io::Frame a = single.frame(), b = batched.frame();
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(particles_differing(a, b), 0u) << "damping " << damping << ", threads " << threads;
    }
  }
}

}  // namespace
}  // namespace silosense::dem
