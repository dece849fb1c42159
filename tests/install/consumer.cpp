// Uses two installed modules: the engine drops a sphere on a floor, the surface module gives
// the TIN volume of a flat bed. Exit 0 when both agree with the hand results.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "silosense/dem/engine.h"
#include "silosense/surface/tin_volume.h"

namespace dem = silosense::dem;

int main() {
  // A sphere released at rest falls freely: after 0.1 s, z = z0 - g t^2 / 2 (no contact yet).
  dem::SystemSpec spec;
  dem::Material m;
  m.name = "grain";
  m.density = 2500.0;
  m.kn = m.ks = 1e5;
  m.friction = 0.5;
  spec.materials = {m};
  spec.walls = {{"floor", dem::PlaneWall{dem::Vec3::Zero(), dem::Vec3::UnitZ()}, "grain", {}}};
  dem::ParticleSpec p;
  p.position = dem::Vec3(0.0, 0.0, 1.0);
  p.radius = 0.01;
  p.material = "grain";
  spec.particles = {p};
  dem::Engine engine(spec);
  engine.advance(0.1);
  const double z = engine.particles().position[0].z();
  const double z_ref = 1.0 - 0.5 * 9.81 * 0.1 * 0.1;

  // A flat bed 0.5 m high in a silo of radius 1 m: volume pi R^2 h (the TIN is exact on a plane;
  // the wall polygon through its points gives the disc to a part in 1e3).
  silosense::io::HeightField field;
  field.silo_radius_m = 1.0;
  field.spacing_m = 0.05;
  field.nx = field.ny = 41;
  field.origin_x_m = field.origin_y_m = -1.0;
  for (std::size_t j = 0; j < field.ny; ++j)
    for (std::size_t i = 0; i < field.nx; ++i)
      field.height_m.push_back(
          std::hypot(field.x(i), field.y(j)) <= 1.0 ? 0.5 : silosense::io::HeightField::kOutside);
  const double v = silosense::surface::tin_volume(field).volume_m3;
  const double v_ref = std::numbers::pi * 0.5;
  std::printf("fall: z = %.6f m (expected %.6f); flat bed: %.5f m3 (expected %.5f)\n", z, z_ref, v,
              v_ref);
  return std::abs(z - z_ref) < 1e-3 && std::abs(v - v_ref) < 1e-3 * v_ref ? 0 : 1;
}
