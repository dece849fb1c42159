// Engine API: input validation, time-step guard, history across rebuilds, walls, removal.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "dem_test_util.h"
#include "silosense/io/errors.h"

namespace silosense::dem {
namespace {

using ::testing::HasSubstr;
using testing::linear_material;
using testing::sphere;

std::string input_error_text(const SystemSpec& spec) {
  try {
    Engine e(spec);
  } catch (const io::InputError& err) {
    return err.what();
  }
  return "";
}

SystemSpec one_sphere_on_floor() {
  SystemSpec spec;
  spec.materials = {linear_material("m", 1e5, 0.3, 0.5)};
  spec.particles = {sphere({0, 0, 0.01}, {0, 0, 0}, 0.01, "m")};
  spec.walls = {testing::plane({0, 0, 0}, {0, 0, 1}, "m", "floor")};
  return spec;
}

TEST(EngineInput, TimeStepAboveStableIsAnInputErrorNamingBoth) {
  SystemSpec spec = one_sphere_on_floor();
  spec.run.time_step_s = 1e-3;
  Engine probe(one_sphere_on_floor());
  const double stable = probe.critical_time_step_s();
  // m = 2500 * 4/3 pi 1e-6 = 0.01047 kg, k_max = series(1e5, 1e5) = 5e4 N/m, damping ratio
  // b = 0.3: sqrt(m / k) (sqrt(1 + 4 b^2) - 2 b), the stable step of the integrator with its
  // predicted-velocity dashpots (docs/dem_engine.md, "From a scenario to a run").
  const double b = 0.3;
  EXPECT_NEAR(
      stable,
      std::sqrt(testing::sphere_mass(0.01, 2500.0) / 5e4) * (std::sqrt(1 + 4 * b * b) - 2 * b),
      1e-12);
  const std::string text = input_error_text(spec);
  EXPECT_THAT(text, HasSubstr("run.time_step_s = 0.001 s"));
  EXPECT_THAT(text, HasSubstr(fmt::format("{:.6g} s", stable)));
}

// A rigid grain has a stable step of 0: the run would never end (it did before this check).
TEST(EngineInput, RigidGrainIsRefusedNamingTheKey) {
  SystemSpec spec = one_sphere_on_floor();
  spec.materials.front().kn = std::numeric_limits<double>::infinity();
  const std::string text = input_error_text(spec);
  EXPECT_THAT(text, HasSubstr("material.m.kn = inf"));
  EXPECT_THAT(text, HasSubstr("a grain cannot be rigid"));
  // A rigid wall with a soft grain is fine: the series rule gives the grain's spring.
  SystemSpec wall = one_sphere_on_floor();
  wall.materials.push_back(linear_material("rigid", std::numeric_limits<double>::infinity(), 0.3));
  wall.walls.front().material = "rigid";
  EXPECT_EQ(input_error_text(wall), "");
}

TEST(EngineInput, TimeStepBelowTheFloorIsRefused) {
  SystemSpec spec = one_sphere_on_floor();
  // Stiff but not rigid (rigid is >= 1e150, refused above): the stable step is about 1e-71 s.
  spec.materials.front().kn = 1e140;
  spec.materials.front().ks = 1e140;
  const std::string text = input_error_text(spec);
  EXPECT_THAT(text, HasSubstr("below the floor"));
  EXPECT_THAT(text, HasSubstr("run.time_step_s"));
  spec = one_sphere_on_floor();
  spec.run.time_step_s = 1e-12;
  EXPECT_THAT(input_error_text(spec), HasSubstr("below the floor"));
}

// A grain flung so far in one step that its displacement overflows is caught at that step, by
// the guards' message, before the lists are rebuilt from it (guards otherwise every 2^20 steps).
TEST(Guards, FarFlungGrainStopsBeforeTheRebuild) {
  SystemSpec spec = one_sphere_on_floor();
  spec.run.guard_every_steps = 1 << 20;
  spec.run.time_step_s = 1e-5;
  spec.particles.front().velocity = Vec3(0, 0, 1e300);
  Engine e(spec);
  try {
    for (int k = 0; k < 10; ++k) e.step();
    FAIL() << "no guard tripped";
  } catch (const io::RuntimeFailure& err) {
    EXPECT_THAT(std::string(err.what()), HasSubstr("escaped the domain"));
    EXPECT_EQ(e.step_index(), 1);
  }
}

TEST(EngineInput, AutoStepIsSafetyTimesStable) {
  Engine e(one_sphere_on_floor());
  EXPECT_DOUBLE_EQ(e.time_step_s(), 0.2 * e.critical_time_step_s());
}

TEST(EngineInput, ReportsEveryProblemTogether) {
  SystemSpec spec = one_sphere_on_floor();
  spec.materials[0].kn = -1.0;
  spec.particles.push_back(sphere({1, 0, 0}, {0, 0, 0}, 0.01, "cheese"));
  spec.walls.push_back(testing::plane({0, 0, 0}, {0, 0, 0}, "m"));
  const std::string text = input_error_text(spec);
  EXPECT_THAT(text, HasSubstr("material.m.kn = -1 is out of range"));
  EXPECT_THAT(text, HasSubstr("particle[1].material = \"cheese\" is not defined; known: m"));
  EXPECT_THAT(text, HasSubstr("wall[1].normal must be a non-zero vector"));
}

TEST(EngineInput, UnknownModelListsTheRegisteredOnes) {
  SystemSpec spec = one_sphere_on_floor();
  spec.run.contact_model = "hertz";
  EXPECT_THAT(input_error_text(spec),
              HasSubstr("run.contact_model = \"hertz\" is not a contact model; valid: linear_pfc, "
                        "hertz_mindlin, linear_pfc+rolling_epsd, hertz_mindlin+rolling_epsd"));
}

TEST(EngineInput, RejectsNonConvexPolygon) {
  SystemSpec spec = one_sphere_on_floor();
  spec.walls.push_back(
      {"bad", PolygonWall{{{0, 0, 0}, {1, 0, 0}, {0.2, 0.2, 0}, {0, 1, 0}}}, "m", {}});
  EXPECT_THAT(input_error_text(spec), HasSubstr("not convex"));
}

// A sphere sliding with a loaded shear spring gives the same trajectory whether the neighbour
// lists are rebuilt every few steps (tiny skin, re-sort every rebuild, a particle stored before
// the others removed half way) or never (large skin): the history is carried over through the
// particles' moves in storage.
TEST(ContactHistory, SurvivesRebuildsAndResorting) {
  auto run = [](double skin_ratio, int resort) {
    SystemSpec spec;
    spec.materials = {linear_material("m", 1e5, 0.1, 0.8)};
    spec.particles = {sphere({0.3, 0.3, 0.5}, {0, 0, 0}, 0.01, "m"),  // falls, touches nothing
                      sphere({0, 0, 0.0099}, {0.05, 0, 0}, 0.01, "m"),
                      sphere({0.0, 0.0, 0.0298}, {0.02, 0.01, 0}, 0.01, "m"),
                      sphere({0.5, 0, 0.0099}, {-0.05, 0, 0}, 0.01, "m")};
    spec.walls = {testing::plane({0, 0, 0}, {0, 0, 1}, "m")};
    spec.run.neighbor_skin_ratio = skin_ratio;
    spec.run.resort_every_rebuilds = resort;
    spec.run.time_step_s = 2e-5;
    Engine e(spec);
    for (int k = 0; k < 20000; ++k) {
      e.step();
      if (k == 10000 && resort > 0) {
        EXPECT_EQ(e.remove_particles_if(
                      [](const ParticleStore& p, std::size_t i) { return p.id[i] == 0; }),
                  1u);
      }
    }
    return std::make_pair(e.frame(), e.neighbor_rebuilds());
  };
  const auto [often, rebuilds_often] = run(0.002, 1);
  const auto [never, rebuilds_never] = run(200.0, 0);
  EXPECT_GT(rebuilds_often, 100u);
  EXPECT_EQ(rebuilds_never, 0u);
  ASSERT_EQ(often.size() + 1, never.size());
  for (std::size_t k = 0; k < never.size(); ++k) {
    if (never.id[k] == 0) continue;  // removed from the other run
    // Frames list particles in storage order; match them by id.
    std::size_t m = 0;
    while (often.id[m] != never.id[k]) ++m;
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(often.position[m][d], never.position[k][d], 1e-12);
      EXPECT_NEAR(often.angular_velocity[m][d], never.angular_velocity[k][d], 1e-9);
    }
  }
}

// A grain moving down at 1 m/s leaves at the first list rebuild after it has crossed the exit
// plane, which its own motion forces within half a skin; the one at rest stays.
TEST(Removal, BelowAPlaneAtListRebuilds) {
  SystemSpec spec;
  spec.materials = {linear_material("m", 1e5, 0.3, 0.5)};
  spec.particles = {sphere({0, 0, 0}, {0, 0, -1.0}, 0.01, "m"),
                    sphere({0.2, 0, 0}, {0, 0, 0}, 0.01, "m")};
  spec.run.time_step_s = 1e-5;
  Engine e(spec);
  e.remove_below_at_rebuilds(-0.05);
  const double mass = e.total_mass_kg() / 2.0;
  std::size_t steps_below = 0;
  double particle_steps = 0.0;
  while (e.particle_count() == 2 && e.time_s() < 0.2) {
    const std::size_t rebuilds = e.neighbor_rebuilds();
    particle_steps += static_cast<double>(e.particle_count());
    e.step();
    if (e.particle_count() == 2) {
      EXPECT_EQ(e.neighbor_rebuilds() > rebuilds && e.particles().position[0].z() < -0.05, false);
    }
    if (e.particles().position[0].z() < -0.05) ++steps_below;
  }
  ASSERT_EQ(e.particle_count(), 1u);
  EXPECT_EQ(e.particles().id[0], 1);
  EXPECT_NEAR(e.removed_mass_kg(), mass, 1e-15);
  EXPECT_EQ(e.particle_steps(), particle_steps);
  // Half the skin (0.3 r, the default ratio) at 1 m/s is 1.5 ms: 150 steps.
  EXPECT_LE(steps_below, 151u);
}

TEST(Walls, RemovalAtTimeReleasesParticles) {
  SystemSpec spec = one_sphere_on_floor();
  spec.walls[0].remove_at_s = 0.05;
  spec.run.time_step_s = 1e-5;
  Engine e(spec);
  e.advance(0.049);
  EXPECT_TRUE(e.wall_active(e.wall("floor")));
  EXPECT_NEAR(e.particles().position[0].z(), 0.01, 1e-4);
  e.advance(0.051);
  EXPECT_FALSE(e.wall_active(e.wall("floor")));
  // Free fall from rest for 0.05 s: v = -g t, z drops by g t^2 / 2 = 12.3 mm.
  EXPECT_NEAR(e.particles().velocity[0].z(), -9.81 * 0.05, 2e-3);
  EXPECT_NEAR(e.particles().position[0].z(), 0.01 - 0.5 * 9.81 * 0.05 * 0.05, 2e-4);
}

TEST(Walls, RemoveByName) {
  Engine e(one_sphere_on_floor());
  e.remove_wall(e.wall("floor"));
  EXPECT_FALSE(e.wall_active(e.wall("floor")));
  EXPECT_THROW(e.wall("roof"), io::InputError);
}

// Gates are holes named in their floor; an unknown name is refused with the names there are.
TEST(Walls, HolesOpenByName) {
  SystemSpec spec = one_sphere_on_floor();
  FloorWall floor;
  FloorHole left, right;
  left.name = "left";
  left.circle = right.circle = true;
  left.radius = right.radius = 0.02;
  left.center_x = -0.5;
  right.center_x = 0.5;  // right has no name: it is "hole1"
  floor.holes = {left, right};
  spec.walls.push_back({"grid", floor, spec.walls[0].material, std::nullopt});
  Engine e(spec);
  EXPECT_NO_THROW(e.set_hole_open(e.wall("grid"), "left", true));
  EXPECT_NO_THROW(e.set_hole_open(e.wall("grid"), "hole1", true));
  try {
    e.set_hole_open(e.wall("grid"), "centre", true);
    FAIL() << "an unknown hole was accepted";
  } catch (const io::InputError& err) {
    EXPECT_THAT(err.what(), ::testing::HasSubstr("left, hole1"));
  }
  floor.holes[1].name = "left";
  spec.walls.back().geometry = floor;
  EXPECT_THROW(Engine{spec}, io::InputError);  // two holes of one name
}

TEST(Walls, PolygonAndCylinderHoldASphere) {
  SystemSpec spec;
  spec.materials = {linear_material("m", 1e5, 0.5, 0.5)};
  spec.particles = {sphere({0.05, 0, 0.012}, {0.5, 0, 0}, 0.01, "m")};
  spec.walls = {{"floor",
                 PolygonWall{{{-0.1, -0.1, 0}, {0.1, -0.1, 0}, {0.1, 0.1, 0}, {-0.1, 0.1, 0}}},
                 "m",
                 {}},
                {"shell", CylinderWall{0, 0, 0.08, -0.1, 0.1}, "m", {}}};
  spec.run.local_damping = 0.7;
  Engine e(spec);
  e.advance(1.0);
  const Vec3 x = e.particles().position[0];
  EXPECT_NEAR(x.z(), 0.01, 2e-4);
  EXPECT_LT(std::hypot(x.x(), x.y()), 0.07 + 1e-4);
  EXPECT_LT(e.mechanical_ratio(), 1e-2);
}

TEST(Particles, RemovalBelowAFloorKeepsTheRestAndCountsMass) {
  SystemSpec spec;
  spec.materials = {linear_material("m", 1e5, 0.3)};
  for (int k = 0; k < 5; ++k)
    spec.particles.push_back(sphere({0.03 * k, 0, -0.02 * k}, {0, 0, 0}, 0.01, "m"));
  Engine e(spec);
  EXPECT_EQ(e.remove_particles_below(-0.03), 3u);
  EXPECT_EQ(e.particle_count(), 2u);
  EXPECT_NEAR(e.removed_mass_kg(), 3 * testing::sphere_mass(0.01, 2500.0), 1e-15);
  const io::Frame f = e.frame();
  EXPECT_EQ(f.id, (std::vector<std::int64_t>{0, 1}));
}

TEST(Guards, OverlapLimitStopsTheRunWithTheSetting) {
  SystemSpec spec = one_sphere_on_floor();
  spec.particles[0].velocity = Vec3(0, 0, -20.0);
  spec.run.guard_every_steps = 1;
  Engine e(spec);
  try {
    e.advance(0.01);
    FAIL() << "no guard tripped";
  } catch (const io::RuntimeFailure& err) {
    EXPECT_THAT(std::string(err.what()), HasSubstr("run.max_overlap_ratio"));
  }
}

}  // namespace
}  // namespace silosense::dem

namespace silosense::dem {
namespace {

TEST(Guards, EscapeNamesTheDomainSetting) {
  SystemSpec spec;
  spec.materials = {linear_material("m", 1e5, 0.3)};
  spec.particles = {sphere({0, 0, 0}, {10, 0, 0}, 0.01, "m")};
  spec.run.gravity = Vec3::Zero();
  spec.run.domain_min = Vec3(-0.1, -0.1, -0.1);
  spec.run.domain_max = Vec3(0.1, 0.1, 0.1);
  spec.run.time_step_s = 1e-4;
  Engine e(spec);
  try {
    e.advance(0.05);
    FAIL() << "no guard tripped";
  } catch (const io::RuntimeFailure& err) {
    EXPECT_THAT(std::string(err.what()), HasSubstr("escaped the domain"));
    EXPECT_THAT(std::string(err.what()), HasSubstr("run.domain_min / run.domain_max"));
  }
}

// An elastic collision's energy wobbles at round-off level during the contact; with an absurdly
// tight limit the energy guard must trip and name its setting.
TEST(Guards, EnergyGrowthNamesItsSetting) {
  SystemSpec spec;
  spec.materials = {linear_material("m", 1e5, 0.0)};
  spec.particles = {sphere({-0.0105, 0, 0}, {1, 0, 0}, 0.01, "m"),
                    sphere({0.0105, 0, 0}, {-1, 0, 0}, 0.01, "m")};
  spec.run.gravity = Vec3::Zero();
  spec.run.time_step_safety = 0.5;
  spec.run.energy_growth_limit = 1e-12;
  spec.run.guard_every_steps = 1;
  Engine e(spec);
  try {
    e.advance(0.01);
    FAIL() << "no guard tripped";
  } catch (const io::RuntimeFailure& err) {
    EXPECT_THAT(std::string(err.what()), HasSubstr("total energy rose"));
    EXPECT_THAT(std::string(err.what()), HasSubstr("run.energy_growth_limit"));
  }
}

TEST(Statistics, RestingSphereHasSmallMechanicalRatioAndOneContact) {
  SystemSpec spec = one_sphere_on_floor();
  spec.run.local_damping = 0.7;
  Engine e(spec);
  EXPECT_TRUE(std::isinf(Engine(one_sphere_on_floor()).mechanical_ratio()));  // not yet touching
  e.advance(0.2);
  EXPECT_EQ(e.contact_count(), 1u);
  EXPECT_LT(e.mechanical_ratio(), 1e-3);
  // Overlap of a resting sphere: m g / k with k = series(1e5, 1e5).
  EXPECT_NEAR(e.max_overlap_ratio(), testing::sphere_mass(0.01, 2500.0) * 9.81 / 5e4 / 0.01, 1e-6);
  const io::HistorySample h = e.history_sample();
  EXPECT_EQ(h.contacts, 1);
  EXPECT_EQ(h.particles_inside, 1);
}

}  // namespace
}  // namespace silosense::dem
