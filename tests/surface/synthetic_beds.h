#pragma once
// Synthetic frames for the surface tests, made in code (no DEM run needed).
#include <cmath>
#include <cstdint>
#include <random>

#include "silosense/io/snapshot.h"

namespace silosense::surface::test {

inline void add_particle(io::Frame& f, double x, double y, double z, double r) {
  f.id.push_back(static_cast<std::int64_t>(f.id.size()));
  f.position.push_back({x, y, z});
  f.radius.push_back(r);
  f.velocity.push_back({0.0, 0.0, 0.0});
  f.angular_velocity.push_back({0.0, 0.0, 0.0});
}

// FCC stacking of square layers (spacing 2r, each layer shifted by (r, r), sqrt(2) r apart),
// every sphere inside the wall, the top cut by the plane z < top + tilt * x, the lattice turned
// by `angle` about the axis. Packing fraction pi / (3 sqrt 2) = 0.7405 away from the wall.
inline io::Frame fcc_bed(double wall, double r, double top, double tilt = 0.0, double jitter = 0.0,
                         std::uint32_t seed = 1, double floor_z = 0.0, double angle = 0.0) {
  io::Frame f;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = static_cast<int>(wall / (2.0 * r)) + 1;
  for (int layer = 0;; ++layer) {
    const double z = r + layer * std::sqrt(2.0) * r;
    if (z > top + std::abs(tilt) * wall) break;
    const double shift = (layer % 2) * r;
    for (int j = -n; j <= n; ++j) {
      for (int i = -n; i <= n; ++i) {
        const double lx = 2.0 * r * i + shift + jitter * r * u(rng);
        const double ly = 2.0 * r * j + shift + jitter * r * u(rng);
        const double x = std::cos(angle) * lx - std::sin(angle) * ly;
        const double y = std::sin(angle) * lx + std::cos(angle) * ly;
        const double rad = r * (1.0 - 0.5 * jitter * (1.0 + u(rng)) * 0.2);
        if (std::hypot(x, y) + rad > wall || z >= top + tilt * x) continue;
        add_particle(f, x, y, floor_z + z, rad);
      }
    }
  }
  return f;
}

inline io::SiloGeometry silo(double radius, double height = 2.0, double floor_z = 0.0) {
  io::SiloGeometry s;
  s.radius_m = radius;
  s.height_m = height;
  s.floor_z_m = floor_z;
  return s;
}

}  // namespace silosense::surface::test
