// Engine operations a silo run needs between steps: adding grains (pluviation), switching local
// damping between settling and discharge, and opening gates in the floor.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <set>

#include "engine_impl.h"

namespace silosense::dem {

void Engine::add_particles(const std::vector<ParticleSpec>& particles) {
  if (particles.empty()) return;
  EngineState& s = impl_->s;
  ParticleStore& p = s.particles;
  io::Problems problems;
  std::set<std::int64_t> ids(p.id.begin(), p.id.end());
  const std::size_t first = p.size();
  p.resize(first + particles.size());
  for (std::size_t k = 0; k < particles.size(); ++k) {
    const ParticleSpec& q = particles[k];
    const std::size_t i = first + k;
    std::int32_t mat = -1;
    for (std::size_t m = 0; m < s.materials.size(); ++m)
      if (s.materials[m].name == q.material) mat = static_cast<std::int32_t>(m);
    if (mat < 0 || !(q.radius > 0.0) || q.id < 0 || !ids.insert(q.id).second) {
      problems.add(
          fmt::format("added particle {} (id {}): unknown material \"{}\", radius {} or "
                      "id not new",
                      k, q.id, q.material, q.radius));
      continue;
    }
    init_particle(p, i, q, mat, s.materials[static_cast<std::size_t>(mat)].density, q.id);
    p.force[i] = s.gravity / p.inv_mass[i];
  }
  problems.throw_if_any();
  // The new grains' forces start as their weight (set above); the next step computes contacts.
  impl_->rebuild();
  const EnergyBudget e = energy();
  s.energy_start = e.total_j();
  const double height = std::abs((s.domain_max - s.domain_min).dot(s.gravity.normalized()));
  s.energy_scale = e.kinetic_j + e.elastic_j +
                   (s.gravity.norm() > 0.0 ? total_mass_kg() * s.gravity.norm() * height : 0.0);
}

void Engine::set_local_damping(double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    throw io::InputError(fmt::format("local damping {} must be in [0, 1)", alpha));
  impl_->s.run.local_damping = alpha;
}

void Engine::set_hole_open(WallId floor, std::string_view hole, bool open) {
  EngineState& s = impl_->s;
  if (floor.index_ >= s.walls.size())
    throw io::InputError(fmt::format("set_hole_open: no wall {}", floor.index_));
  PreparedWall& w = s.walls[floor.index_];
  const std::optional<std::size_t> k = w.hole_index(hole);
  if (!k)
    throw io::InputError(fmt::format("wall \"{}\" has no hole named \"{}\"; its holes are: {}",
                                     s.wall_names[floor.index_], hole,
                                     fmt::join(w.hole_names(), ", ")));
  w.set_hole_open(*k, open);
}

}  // namespace silosense::dem
