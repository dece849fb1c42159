#include "silo_fill.h"

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>

#include "silosense/io/errors.h"
#include "silosense/io/silo_shape.h"

namespace silosense::scenario {

double mean_sphere_volume(double a, double b) {
  const double r3 = b > a ? (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a)) : a * a * a;
  return 4.0 / 3.0 * std::numbers::pi * r3;
}

std::size_t grains_for_fill(double R, double h, double porosity, double rmin, double rmax) {
  const double solid = (1.0 - porosity) * std::numbers::pi * R * R * h;
  const double n = solid / mean_sphere_volume(rmin, rmax);
  // Saturated rather than overflowed: the count is checked against memory before any use
  // (check_silo_limits), and a message may still print it.
  if (!(n < 1e18)) return static_cast<std::size_t>(1e18);
  return static_cast<std::size_t>(std::llround(n));
}

namespace {
// Uniform hash grid over sphere centres; cells of the largest diameter, so overlaps are found
// in the 27 cells around a point.
class SphereGrid {
 public:
  explicit SphereGrid(double cell) : cell_(cell) {}
  void insert(const PlacedSphere& s) {
    cells_[key(s.position)].push_back(spheres_.size());
    spheres_.push_back(s);
  }
  bool overlaps(const dem::Vec3& x, double r) const {
    const auto c = coords(x);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == cells_.end()) continue;
          for (std::size_t k : it->second) {
            const auto& s = spheres_[k];
            const double d = r + s.radius;
            if ((s.position - x).squaredNorm() < d * d) return true;
          }
        }
    return false;
  }

 private:
  std::array<std::int64_t, 3> coords(const dem::Vec3& x) const {
    return {static_cast<std::int64_t>(std::floor(x.x() / cell_)),
            static_cast<std::int64_t>(std::floor(x.y() / cell_)),
            static_cast<std::int64_t>(std::floor(x.z() / cell_))};
  }
  static std::uint64_t pack(std::int64_t i, std::int64_t j, std::int64_t k) {
    constexpr std::int64_t kOff = 1 << 20;
    return (static_cast<std::uint64_t>(i + kOff) << 42) |
           (static_cast<std::uint64_t>(j + kOff) << 21) | static_cast<std::uint64_t>(k + kOff);
  }
  std::uint64_t key(const dem::Vec3& x) const {
    const auto c = coords(x);
    return pack(c[0], c[1], c[2]);
  }
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
  std::vector<PlacedSphere> spheres_;
};
}  // namespace

std::vector<PlacedSphere> place_random_in_cylinder(double R, double z_min, double z_max,
                                                   const std::vector<double>& radii,
                                                   const std::vector<PlacedSphere>& existing,
                                                   Rng& rng, int attempts_per_sphere) {
  return place_random_in_cylinder_at(R, 0.0, 0.0, R, z_min, z_max, radii, existing, rng,
                                     attempts_per_sphere);
}

std::vector<PlacedSphere> place_random_in_cylinder_at(double R, double center_x, double center_y,
                                                      double wall_radius, double z_min,
                                                      double z_max,
                                                      const std::vector<double>& radii,
                                                      const std::vector<PlacedSphere>& existing,
                                                      Rng& rng, int attempts_per_sphere) {
  double rmax = 0.0;
  for (double r : radii) rmax = std::max(rmax, r);
  for (const auto& s : existing) rmax = std::max(rmax, s.radius);
  SphereGrid grid(2.0 * rmax);
  for (const auto& s : existing) grid.insert(s);
  std::vector<PlacedSphere> placed;
  placed.reserve(radii.size());
  for (double r : radii) {
    const double reach = R - r;
    const double wall_reach = wall_radius - r;
    if (reach <= 0.0 || wall_reach <= 0.0 || z_max - z_min <= 2.0 * r) continue;
    for (int attempt = 0; attempt < attempts_per_sphere; ++attempt) {
      // Uniform in the disk by rejection from its bounding square (no sqrt bias).
      const double u = rng.uniform(-reach, reach), v = rng.uniform(-reach, reach);
      if (u * u + v * v > reach * reach) continue;
      const double x = center_x + u, y = center_y + v;
      if (x * x + y * y > wall_reach * wall_reach) continue;
      const dem::Vec3 p(x, y, rng.uniform(z_min + r, z_max - r));
      if (grid.overlaps(p, r)) continue;
      placed.push_back({p, r});
      grid.insert(placed.back());
      break;
    }
  }
  return placed;
}

const dem::Material& find_material(const dem::SystemSpec& spec, const std::string& name) {
  for (const auto& m : spec.materials)
    if (m.name == name) return m;
  throw io::InputError(fmt::format("material \"{}\" is not defined", name));
}

std::size_t grains_for_fill(const io::SiloGeometry& g, double h, double porosity, double rmin,
                            double rmax) {
  if (!g.hopper) return grains_for_fill(g.radius_m, h, porosity, rmin, rmax);
  // The same count as a flat silo of the equal volume: hopper part + cylinder part.
  const double equal_h = io::volume_below_m3(g, h) / (std::numbers::pi * g.radius_m * g.radius_m);
  return grains_for_fill(g.radius_m, equal_h, porosity, rmin, rmax);
}

std::vector<double> draw_radii(const FillSpec& f, const io::SiloGeometry& g, double& scale,
                               Rng& rng) {
  const double R = g.radius_m;
  std::size_t n = f.particles > 0
                      ? static_cast<std::size_t>(f.particles)
                      : grains_for_fill(g, f.height_m, f.porosity, f.radius_min_m, f.radius_max_m);
  std::vector<double> radii(n);
  for (auto& r : radii) r = rng.uniform(f.radius_min_m, f.radius_max_m);
  scale = 1.0;
  if (f.particles > 0 && f.method == FillSpec::Method::kRadiusExpansion) {
    double solid = 0.0;
    for (double r : radii) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double target = (1.0 - f.porosity) * std::numbers::pi * R * R * f.height_m;
    scale = std::cbrt(target / solid);
    for (auto& r : radii) r *= scale;
  }
  return radii;
}

dem::SystemSpec phase_spec(const SiloScenario& s, const std::vector<dem::WallSpec>& walls) {
  dem::SystemSpec spec;
  spec.materials = s.system.materials;
  spec.run = s.system.run;
  spec.walls = walls;
  return spec;
}

std::vector<dem::ParticleSpec> to_particles(const std::vector<PlacedSphere>& spheres,
                                            const std::string& material, std::int64_t first_id) {
  std::vector<dem::ParticleSpec> out;
  out.reserve(spheres.size());
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    dem::ParticleSpec p;
    p.position = spheres[i].position;
    p.radius = spheres[i].radius;
    p.material = material;
    p.id = first_id + static_cast<std::int64_t>(i);
    out.push_back(p);
  }
  return out;
}

std::vector<PlacedSphere> spheres_of(const dem::Engine& e) {
  const auto& ps = e.particles();
  std::vector<PlacedSphere> out(ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) out[i] = {ps.position[i], ps.radius[i]};
  return out;
}

}  // namespace silosense::scenario
