// What an engine tells about itself: energy, contact statistics, guards, frames.
#include <fmt/format.h>

#include <cmath>

#include "engine_impl.h"
#include "silosense/io/errors.h"

namespace silosense::dem {
namespace {

io::Vec3 to_io(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

std::string fmt_vec(const Vec3& v) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x(), v.y(), v.z());
}

}  // namespace

double Engine::time_s() const { return impl_->s.time; }
std::int64_t Engine::step_index() const { return impl_->s.step; }
double Engine::time_step_s() const { return impl_->s.dt; }
double Engine::critical_time_step_s() const { return impl_->s.dt_critical; }
const ParticleStore& Engine::particles() const { return impl_->s.particles; }
std::size_t Engine::particle_count() const { return impl_->s.particles.size(); }
double Engine::removed_mass_kg() const { return impl_->s.removed_mass; }
bool Engine::wall_active(WallId wall) const { return impl_->s.wall_active.at(wall.index_) != 0; }
std::size_t Engine::neighbor_rebuilds() const { return impl_->s.rebuilds; }
double Engine::particle_steps() const { return impl_->s.particle_steps; }

double Engine::total_mass_kg() const {
  const ParticleStore& p = impl_->s.particles;
  double m = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) m += p.mass(i);
  return m;
}

EnergyBudget Engine::energy() const {
  const EngineState& s = impl_->s;
  const ParticleStore& p = s.particles;
  // Checked every run.guard_every_steps steps: summed in parallel by fixed blocks (the same bits
  // on any thread count) so that the other threads do not wait on it.
  struct Sums {
    double kinetic = 0.0, gravitational = 0.0;
    Sums& operator+=(const Sums& o) {
      kinetic += o.kinetic;
      gravitational += o.gravitational;
      return *this;
    }
  };
  const Sums sums = parallel_block_sum<Sums>(s.threads, p.size(), [&](std::size_t i) {
    return Sums{0.5 * p.velocity[i].squaredNorm() / p.inv_mass[i] +
                    0.5 * p.angular_velocity[i].squaredNorm() / p.inv_inertia[i],
                -s.gravity.dot(p.position[i]) / p.inv_mass[i]};
  });
  EnergyBudget e;
  e.kinetic_j = sums.kinetic;
  e.gravitational_j = sums.gravitational;
  e.elastic_j = impl_->elastic_energy();
  return e;
}

double Engine::max_unbalanced_force() const {
  const EngineState& s = impl_->s;
  return std::sqrt(parallel_max(s.threads, s.particles.size(),
                                [&](std::size_t i) { return s.particles.force[i].squaredNorm(); }));
}

double Engine::max_contact_force() const {
  const ContactSlots& c = impl_->s.slots;
  double m = 0.0;
  for (std::size_t k = 0; k < c.force.size(); ++k) {
    if (c.overlap[k] > 0.0) m = std::max(m, c.force[k].squaredNorm());
  }
  for (std::size_t k = 0; k < c.wall_force.size(); ++k) {
    if (c.wall_overlap[k] > 0.0) m = std::max(m, c.wall_force[k].squaredNorm());
  }
  return std::sqrt(m);
}

double Engine::mechanical_ratio() const {
  const double contact = max_contact_force();
  return contact > 0.0 ? max_unbalanced_force() / contact : std::numeric_limits<double>::infinity();
}

std::size_t Engine::contact_count() const {
  const ContactSlots& c = impl_->s.slots;
  std::size_t n = 0;
  for (double o : c.overlap) n += o > 0.0;
  for (double o : c.wall_overlap) n += o > 0.0;
  return n;
}

double Engine::max_overlap_ratio() const {
  const EngineState& s = impl_->s;
  const ParticleStore& p = s.particles;
  const NeighborLists& l = s.lists;
  return parallel_max(s.threads, p.size(), [&](std::size_t i) {
    double m = 0.0;
    for (std::uint32_t k = l.pair_begin[i]; k < l.pair_begin[i + 1]; ++k) {
      m = std::max(m, s.slots.overlap[k] / std::min(p.radius[i], p.radius[l.partner[k]]));
    }
    for (std::uint32_t w = l.wall_begin[i]; w < l.wall_begin[i + 1]; ++w) {
      m = std::max(m, s.slots.wall_overlap[w] / p.radius[i]);
    }
    return m;
  });
}

void Engine::check_guards() const {
  const EngineState& s = impl_->s;
  const ParticleStore& p = s.particles;
  const std::string when = fmt::format("at t = {:.6g} s (step {})", s.time, s.step);
  const std::string step_hint =
      fmt::format("run.time_step_s (now {:.3g} s; stable step {:.3g} s)", s.dt, s.dt_critical);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() ||
        !p.angular_velocity[i].allFinite()) {
      throw io::RuntimeFailure(fmt::format(
          "non-finite state of particle id {} {}: position {}, velocity {}; limit: finite values; "
          "setting: {}; likely cause: a time step too large for the stiffest contact",
          p.id[i], when, fmt_vec(p.position[i]), fmt_vec(p.velocity[i]), step_hint));
    }
    const Vec3& x = p.position[i];
    if ((x.array() < s.domain_min.array()).any() || (x.array() > s.domain_max.array()).any()) {
      throw io::RuntimeFailure(fmt::format(
          "particle id {} escaped the domain {}: position {}, domain {} to {}; setting: "
          "run.domain_min / run.domain_max; likely cause: a gap between walls, a removed wall "
          "without particle removal below it, or an explosive overlap",
          p.id[i], when, fmt_vec(x), fmt_vec(s.domain_min), fmt_vec(s.domain_max)));
    }
  }
  const double overlap = max_overlap_ratio();
  if (overlap > s.run.max_overlap_ratio) {
    // Name the worst contact: where it is tells a soft bed from a wall problem.
    const NeighborLists& l = s.lists;
    std::string where;
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::uint32_t k = l.pair_begin[i]; k < l.pair_begin[i + 1]; ++k) {
        const std::size_t j = l.partner[k];
        const double r = s.slots.overlap[k] / std::min(p.radius[i], p.radius[j]);
        if (r > worst) {
          worst = r;
          where = fmt::format("between particles id {} at {} and id {} at {} (force {:.3g} N)",
                              p.id[i], fmt_vec(p.position[i]), p.id[j], fmt_vec(p.position[j]),
                              s.slots.force[k].norm());
        }
      }
      for (std::uint32_t w = l.wall_begin[i]; w < l.wall_begin[i + 1]; ++w) {
        const double r = s.slots.wall_overlap[w] / p.radius[i];
        if (r > worst) {
          worst = r;
          where = fmt::format(
              "between particle id {} at {} (velocity {}) and wall \"{}\" "
              "(force {:.3g} N)",
              p.id[i], fmt_vec(p.position[i]), fmt_vec(p.velocity[i]),
              s.wall_names[l.wall_index[w]], s.slots.wall_force[w].norm());
        }
      }
    }
    throw io::RuntimeFailure(fmt::format(
        "overlap {:.4g} of the smaller radius {} {}, limit {:.4g}; setting: "
        "run.max_overlap_ratio; likely cause: contacts too soft for the load (raise kn / "
        "young_modulus) or particles generated overlapping",
        overlap, where, when, s.run.max_overlap_ratio));
  }
  if (s.energy_scale > 0.0) {
    const double rise = energy().total_j() - s.energy_start;
    if (rise > s.run.energy_growth_limit * s.energy_scale) {
      throw io::RuntimeFailure(fmt::format(
          "total energy rose by {:.4g} J {}, limit {:.4g} J (run.energy_growth_limit {} x energy "
          "scale {:.4g} J); likely cause: a time step too large ({})",
          rise, when, s.run.energy_growth_limit * s.energy_scale, s.run.energy_growth_limit,
          s.energy_scale, step_hint));
    }
  }
}

io::Frame Engine::frame() const {
  const EngineState& s = impl_->s;
  const ParticleStore& p = s.particles;
  io::Frame f;
  f.time_s = s.time;
  f.step = s.step;
  f.discharged_mass_kg = s.removed_mass;
  f.id = p.id;
  f.radius = p.radius;
  f.position.reserve(p.size());
  f.velocity.reserve(p.size());
  f.angular_velocity.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    f.position.push_back(to_io(p.position[i]));
    f.velocity.push_back(to_io(p.velocity[i]));
    f.angular_velocity.push_back(to_io(p.angular_velocity[i]));
  }
  f.wall_contacts = wall_contacts();
  return f;
}

io::WallContacts Engine::wall_contacts() const {
  const EngineState& s = impl_->s;
  const ParticleStore& p = s.particles;
  const NeighborLists& l = s.lists;
  io::WallContacts c;
  c.walls.reserve(s.walls.size());
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const PreparedWall& wall = s.walls[w];
    const char* kind = wall.is_cylinder() ? "cylinder"
                       : wall.is_plane()  ? "plane"
                       : wall.is_floor()  ? "floor"
                       : wall.is_cone()   ? "cone"
                                          : "polygon";
    c.walls.push_back(
        {s.wall_names[w], kind, s.materials[static_cast<std::size_t>(s.wall_material[w])].name});
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = l.wall_begin[i]; k < l.wall_begin[i + 1]; ++k) {
      const std::uint32_t w = l.wall_index[k];
      if (!(s.slots.wall_overlap[k] > 0.0) || !s.wall_active[w]) continue;
      const WallProximity q = s.walls[w].proximity(p.position[i]);
      // m: into the wall; the contact point on the wall's surface, as the contact loop puts it.
      const Vec3 m = -q.normal;
      const Vec3 point = p.position[i] + q.distance * m;
      const Vec3 force = -s.slots.wall_force[k];
      const double normal = force.dot(m);
      const Vec3 shear = force - normal * m;
      Vec3 t = Vec3::UnitZ().cross(m);
      Vec3 v;
      if (t.norm() > 1e-9) {
        t.normalize();
        v = m.cross(t);
      } else {
        v = Vec3::UnitX();
        t = Vec3::UnitY();
      }
      c.wall.push_back(static_cast<std::int64_t>(w));
      c.particle_id.push_back(p.id[i]);
      c.point.push_back(to_io(point));
      c.force.push_back(to_io(force));
      c.split.push_back({normal, shear.dot(v), shear.dot(t)});
    }
  }
  return c;
}

io::HistorySample Engine::history_sample() const {
  io::HistorySample h;
  h.time_s = time_s();
  h.step = step_index();
  h.mass_inside_kg = total_mass_kg();
  h.particles_inside = static_cast<std::int64_t>(particle_count());
  h.kinetic_energy_j = energy().kinetic_j;
  h.mechanical_ratio = mechanical_ratio();
  h.max_overlap_ratio = max_overlap_ratio();
  h.contacts = static_cast<std::int64_t>(contact_count());
  return h;
}

}  // namespace silosense::dem
