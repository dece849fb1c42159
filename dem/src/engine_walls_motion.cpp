// Moving walls: platens and confining cylinders whose position or radius follow a velocity set
// between steps (a servo), and the forces particles exert on them. The wall's surface velocity
// enters the contact's relative velocity, so dashpots and shear springs see the true motion.
#include <fmt/format.h>

#include <cmath>

#include "engine_impl.h"
#include "wall_motion.h"

namespace silosense::dem {

void PreparedWall::set_velocity(const Vec3& velocity) {
  velocity_ = velocity;
  moving_ = velocity_.squaredNorm() > 0.0 || radial_velocity_ != 0.0;
}

void PreparedWall::set_radial_velocity(double radial_velocity) {
  radial_velocity_ = radial_velocity;
  moving_ = velocity_.squaredNorm() > 0.0 || radial_velocity_ != 0.0;
}

bool PreparedWall::advance(double dt, std::size_t build, double limit) {
  if (build != travel_build_) {
    travel_ = 0.0;
    travel_build_ = build;
  }
  if (!moving_) return false;
  const Vec3 d = dt * velocity_;
  point_ += d;
  for (Vec3& v : vertices_) v += d;
  cylinder_.center_x += d.x();
  cylinder_.center_y += d.y();
  cylinder_.z_min += d.z();
  cylinder_.z_max += d.z();
  cylinder_.radius += dt * radial_velocity_;
  floor_.z += d.z();
  travel_ += d.norm() + std::abs(dt * radial_velocity_);
  return travel_ > limit;
}

Vec3 PreparedWall::moving_surface_velocity(const Vec3& x) const {
  if (kind_ != Kind::kCylinder || radial_velocity_ == 0.0) return velocity_;
  const Vec3 radial(x.x() - cylinder_.center_x, x.y() - cylinder_.center_y, 0.0);
  const double rho = radial.norm();
  return rho > 0.0 ? Vec3(velocity_ + radial_velocity_ * radial / rho) : velocity_;
}

bool advance_walls(EngineState& s) {
  bool rebuild = false;
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (s.walls[w].advance(s.dt, s.rebuilds, 0.5 * s.skin) && s.wall_active[w]) rebuild = true;
  return rebuild;
}

namespace {

const PreparedWall& checked_wall(const EngineState& s, std::size_t wall, const char* what) {
  if (wall >= s.walls.size())  // a handle of another engine
    throw io::InputError(
        fmt::format("{}: no wall {} (the engine has {})", what, wall, s.walls.size()));
  return s.walls[wall];
}

}  // namespace

void Engine::set_wall_velocity(WallId id, const Vec3& velocity_m_s) {
  const std::size_t wall = id.index_;
  EngineState& s = impl_->s;
  const PreparedWall& w = checked_wall(s, wall, "set_wall_velocity");
  if (!w.is_plane() && !w.is_cylinder() && velocity_m_s.squaredNorm() > 0.0)
    throw io::InputError(
        fmt::format("set_wall_velocity: wall {} ({}) is neither a plane nor a "
                    "cylinder; only those move",
                    wall, s.wall_names[wall]));
  s.walls[wall].set_velocity(velocity_m_s);
}

void Engine::set_wall_radial_velocity(WallId id, double radial_velocity_m_s) {
  const std::size_t wall = id.index_;
  EngineState& s = impl_->s;
  const PreparedWall& w = checked_wall(s, wall, "set_wall_radial_velocity");
  if (!w.is_cylinder() && radial_velocity_m_s != 0.0)
    throw io::InputError(fmt::format("set_wall_radial_velocity: wall {} ({}) is not a cylinder",
                                     wall, s.wall_names[wall]));
  s.walls[wall].set_radial_velocity(radial_velocity_m_s);
}

Vec3 Engine::wall_force(WallId id) const {
  const std::size_t wall = id.index_;
  const EngineState& s = impl_->s;
  checked_wall(s, wall, "wall_force");
  Vec3 f = Vec3::Zero();
  for (std::size_t k = 0; k < s.lists.wall_slots(); ++k)
    if (s.lists.wall_index[k] == wall && s.slots.wall_overlap[k] > 0.0) f -= s.slots.wall_force[k];
  return f;
}

double Engine::wall_radial_force(WallId id) const {
  const std::size_t wall = id.index_;
  const EngineState& s = impl_->s;
  const PreparedWall& w = checked_wall(s, wall, "wall_radial_force");
  if (!w.is_cylinder()) return 0.0;
  const Vec3 axis = w.cylinder_axis_point();
  const ParticleStore& p = s.particles;
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = s.lists.wall_begin[i]; k < s.lists.wall_begin[i + 1]; ++k) {
      if (s.lists.wall_index[k] != wall || !(s.slots.wall_overlap[k] > 0.0)) continue;
      Vec3 radial(p.position[i].x() - axis.x(), p.position[i].y() - axis.y(), 0.0);
      const double rho = radial.norm();
      if (rho > 0.0) sum -= s.slots.wall_force[k].dot(radial / rho);
    }
  }
  return sum;
}

std::size_t Engine::wall_contact_count(WallId id) const {
  const std::size_t wall = id.index_;
  const EngineState& s = impl_->s;
  checked_wall(s, wall, "wall_contact_count");
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.lists.wall_slots(); ++k)
    if (s.lists.wall_index[k] == wall && s.slots.wall_overlap[k] > 0.0) ++n;
  return n;
}

Vec3 Engine::wall_point(WallId id) const {
  const std::size_t wall = id.index_;
  return checked_wall(impl_->s, wall, "wall_point").plane_point();
}

double Engine::wall_radius(WallId id) const {
  const std::size_t wall = id.index_;
  return checked_wall(impl_->s, wall, "wall_radius").cylinder_radius();
}

}  // namespace silosense::dem
