// Engine checkpoints: save_state + restore must continue a run bit for bit (the property the
// kill-and-resume test of `silosense simulate` builds on), through list rebuilds, re-sorting,
// particle removal, a floor hole opened and a wall moving before the save; and a damaged state
// must give an InputError, not a crash. (Thread-count independence of a resumed run is checked
// by tests/apps/test_simulate_resume.cpp.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "dem_test_util.h"
#include "silosense/io/checkpoint_file.h"
#include "silosense/io/errors.h"

namespace silosense::dem {
namespace {

using testing::linear_material;
using testing::sphere;

// Grains rained onto a floor with a hole inside a cylinder, with rolling resistance so that
// every kind of history is in play.
SystemSpec bin(int threads) {
  Material m = linear_material("grain", 2e5, 0.3, 0.5);
  m.rolling_friction = 0.05;
  m.rolling_damping = 0.3;
  SystemSpec spec;
  spec.materials = {m};
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 12; ++k) {
        const Vec3 x(-0.07 + 0.02 * i, -0.07 + 0.02 * j, 0.012 + 0.021 * k);
        spec.particles.push_back(sphere(x + 0.001 * Vec3(u(rng), u(rng), 0),
                                        0.3 * Vec3(u(rng), u(rng), u(rng)), 0.008 + 0.001 * u(rng),
                                        "grain"));
      }
  spec.walls.push_back({"wall", CylinderWall{0, 0, 0.1, 0.0, 0.4}, "grain", std::nullopt});
  FloorWall floor;
  FloorHole hole;
  hole.circle = true;
  hole.radius = 0.04;
  floor.holes.push_back(hole);
  spec.walls.push_back({"floor", floor, "grain", std::nullopt});
  spec.run.contact_model = "linear_pfc+rolling_epsd";
  spec.run.local_damping = 0.1;
  spec.run.threads = threads;
  return spec;
}

// Steps for `seconds` of simulated time (the auto step depends on the damping).
void run_for(Engine& e, double seconds) {
  const auto steps = static_cast<long>(seconds / e.time_step_s());
  for (long k = 0; k < steps; ++k) {
    e.step();
    if (k % 50 == 0) e.remove_particles_below(-0.01);
  }
}

void expect_identical(const Engine& a, const Engine& b) {
  const io::Frame fa = a.frame(), fb = b.frame();
  ASSERT_EQ(fa.size(), fb.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < fa.size(); ++i)
    differing += fa.id[i] != fb.id[i] || fa.position[i] != fb.position[i] ||
                 fa.velocity[i] != fb.velocity[i] ||
                 fa.angular_velocity[i] != fb.angular_velocity[i];
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(a.time_s(), b.time_s());
  EXPECT_EQ(a.step_index(), b.step_index());
  EXPECT_EQ(a.removed_mass_kg(), b.removed_mass_kg());
  EXPECT_EQ(a.energy().total_j(), b.energy().total_j());
  EXPECT_EQ(a.wall_radius(a.wall("wall")), b.wall_radius(b.wall("wall")));
  EXPECT_EQ(a.wall_radial_force(a.wall("wall")), b.wall_radial_force(b.wall("wall")));
}

TEST(EngineCheckpoint, RestoredEngineContinuesBitForBit) {
  Engine a(bin(1));
  run_for(a, 0.19);  // the grains land and pack
  a.set_hole_open(a.wall("floor"), "hole0", true);
  a.set_local_damping(0.0);
  a.set_wall_radial_velocity(a.wall("wall"),
                             0.01);  // a moving wall's position and travel go along too
  run_for(a, 0.011);
  ASSERT_GT(a.neighbor_rebuilds(), 8u);  // at least one re-sort (every 8 rebuilds) behind us
  ASSERT_GT(a.contact_count(), 500u);    // sliding and rolling springs in the slots

  io::Checkpoint c;
  a.save_state(c, "engine");
  const auto path = (std::filesystem::temp_directory_path() /
                     ("silosense_engine." + std::to_string(::getpid()) + ".ckpt"))
                        .string();
  io::write_checkpoint(path, c);
  Engine b = Engine::restore(bin(1), io::read_checkpoint(path), "engine");
  EXPECT_EQ(b.particle_count(), a.particle_count());

  run_for(a, 0.076);
  run_for(b, 0.076);
  EXPECT_LT(a.particle_count(), 768u);  // grains left through the opened hole after the save
  expect_identical(a, b);
}

TEST(EngineCheckpoint, DamagedStateIsAnInputError) {
  Engine a(bin(1));
  run_for(a, 0.008);
  io::Checkpoint c;
  a.save_state(c, "engine");
  c.source = "damaged.ckpt";

  io::Checkpoint bad_list = c;
  bad_list.ints["engine.lists.partner"][0] = 1 << 30;
  EXPECT_THROW(Engine::restore(bin(1), bad_list, "engine"), io::InputError);

  io::Checkpoint short_array = c;
  short_array.reals["engine.particles.velocity"].pop_back();
  try {
    Engine::restore(bin(1), short_array, "engine");
    FAIL() << "a short array must be rejected";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("damaged.ckpt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("engine.particles.velocity"), std::string::npos)
        << e.what();
  }

  // Every scalar is an entry of its own: one removed is named, not read from a neighbour's slot.
  for (const char* key : {"engine.clock.step", "engine.clock.time_s", "engine.lists.rebuilds",
                          "engine.wall_0.cylinder_radius_m", "engine.wall_1.holes_open"}) {
    io::Checkpoint missing = c;
    ASSERT_EQ(missing.reals.erase(key) + missing.ints.erase(key), 1u) << key;
    try {
      Engine::restore(bin(1), missing, "engine");
      FAIL() << "a checkpoint without " << key << " must be rejected";
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("damaged.ckpt"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::string("\"") + key + "\""), std::string::npos)
          << e.what();
    }
  }

  SystemSpec other = bin(1);
  other.materials[0].name = "corn";
  for (auto& w : other.walls) w.material = "corn";
  EXPECT_THROW(Engine::restore(other, c, "engine"), io::InputError);
}

TEST(CheckpointFile, RejectsFilesThatAreNotCheckpoints) {
  const auto dir = std::filesystem::temp_directory_path();
  EXPECT_THROW(io::read_checkpoint((dir / "no_such.ckpt").string()), io::InputError);
  const auto text = (dir / "not_a_checkpoint.ckpt").string();
  { std::ofstream(text) << "hello"; }
  EXPECT_THROW(io::read_checkpoint(text), io::InputError);
}

}  // namespace
}  // namespace silosense::dem
