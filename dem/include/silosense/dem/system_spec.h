#pragma once
// The plain value an Engine is built from: materials, particles, walls and run settings. The
// generic scenario reader (scenario.h) and the silo presets both produce one.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "silosense/dem/material.h"
#include "silosense/dem/types.h"
#include "silosense/dem/wall.h"

namespace silosense::dem {

struct ParticleSpec {
  Vec3 position = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  double radius = 0.0;
  std::string material;
  std::int64_t id = -1;  // -1: the index in the list
};

struct RunSettings {
  double duration_s = 0.0;
  std::optional<double> time_step_s;  // empty: "auto" = time_step_safety x critical step
  double time_step_safety = 0.2;
  double output_every_s = 0.0;  // 0: first and last frame only
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  int threads = 0;                           // 0: OpenMP's default
  std::string contact_model = "linear_pfc";  // see contact_model_names()
  ModelOptions model_options;
  double local_damping = 0.0;        // PFC local damping coefficient alpha in [0, 1)
  double neighbor_skin_ratio = 0.3;  // Verlet skin as a fraction of the largest radius
  int resort_every_rebuilds = 8;     // spatial re-sort period, in list rebuilds (0: never)
  // Guards (each failure names the setting below that changes it).
  double max_overlap_ratio = 0.2;     // overlap / smaller radius
  double energy_growth_limit = 0.05;  // rise of total energy, fraction of its scale
  int guard_every_steps = 100;
  // Refuse (before the run) a run whose steps x (particles + 100) exceed this: about a day of
  // one core per 1e12 (scenario/src/run_limits.h).
  double max_particle_steps = 1e13;
  std::optional<Vec3> domain_min;  // empty: the initial extent, padded
  std::optional<Vec3> domain_max;
};

struct SystemSpec {
  std::vector<Material> materials;
  std::vector<ParticleSpec> particles;
  std::vector<WallSpec> walls;
  RunSettings run;
};

}  // namespace silosense::dem
