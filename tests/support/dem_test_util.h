#pragma once
// Small builders for DEM tests: materials, spheres, walls, and a collision recorder.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "silosense/dem/engine.h"

namespace silosense::dem::testing {

// Prints a measured value beside its reference, so that `ctest -V` shows the figures.
inline void report(const std::string& what, double measured, double reference) {
  std::printf("[ measured ] %s: %.6g (reference %.6g, rel. error %.3g %%)\n", what.c_str(),
              measured, reference, 100.0 * (measured / reference - 1.0));
}

inline Material linear_material(std::string name, double kn, double damping, double friction = 0.0,
                                double density = 2500.0) {
  Material m;
  m.name = std::move(name);
  m.density = density;
  m.kn = kn;
  m.ks = kn;
  m.friction = friction;
  m.damping_normal = damping;
  m.damping_shear = damping;
  return m;
}

inline Material hertz_material(std::string name, double young, double poisson, double density,
                               double restitution, double friction = 0.0) {
  Material m;
  m.name = std::move(name);
  m.density = density;
  m.young_modulus = young;
  m.poisson_ratio = poisson;
  m.restitution = restitution;
  m.friction = friction;
  return m;
}

inline ParticleSpec sphere(Vec3 x, Vec3 v, double r, std::string material) {
  ParticleSpec p;
  p.position = x;
  p.velocity = v;
  p.radius = r;
  p.material = std::move(material);
  return p;
}

inline WallSpec plane(Vec3 point, Vec3 normal, std::string material, std::string name = "") {
  return WallSpec{std::move(name), PlaneWall{point, normal}, std::move(material), std::nullopt};
}

inline double sphere_mass(double r, double density) {
  return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

// Runs a binary collision until the gap function has gone negative and back to positive, and
// returns its contact duration (gap zero crossings interpolated linearly between steps), the
// largest overlap and the largest contact force seen.
struct CollisionRecord {
  double start_s = -1.0;
  double end_s = -1.0;
  double max_overlap = 0.0;
  double max_force = 0.0;
  double duration() const { return end_s - start_s; }
  bool complete() const { return start_s >= 0.0 && end_s >= 0.0; }
};

template <class Gap>
CollisionRecord record_collision(Engine& engine, Gap&& gap, long max_steps) {
  CollisionRecord rec;
  double g_prev = gap(engine);
  double t_prev = engine.time_s();
  for (long k = 0; k < max_steps; ++k) {
    engine.step();
    const double g = gap(engine);
    const double t = engine.time_s();
    if (g_prev >= 0.0 && g < 0.0 && rec.start_s < 0.0)
      rec.start_s = t_prev + (t - t_prev) * g_prev / (g_prev - g);
    if (rec.start_s >= 0.0) {
      rec.max_overlap = std::max(rec.max_overlap, -g);
      rec.max_force = std::max(rec.max_force, engine.max_contact_force());
    }
    if (g_prev < 0.0 && g >= 0.0 && rec.start_s >= 0.0) {
      rec.end_s = t_prev + (t - t_prev) * (-g_prev) / (g - g_prev);
      // One more step so that the velocities are those of free flight.
      engine.step();
      return rec;
    }
    g_prev = g;
    t_prev = t;
  }
  return rec;
}

}  // namespace silosense::dem::testing
