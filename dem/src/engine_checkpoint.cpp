// Saving and restoring an engine's dynamic state (checkpoints). Everything stepping reads is
// stored as it is, the neighbour lists and contact slots included, rather than rebuilt: a list
// rebuilt from the same particles in another order, or at another moment, would pair and sum
// contacts differently and the resumed run would drift from the uninterrupted one in the last
// bits.
#include <fmt/format.h>

#include "engine_impl.h"
#include "silosense/io/checkpoint_file.h"

namespace silosense::dem {
namespace {

std::vector<double> flat(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + static_cast<std::size_t>(k)] = v[i][k];
  return out;
}

std::vector<Vec3> vecs(const std::vector<double>& d) {
  std::vector<Vec3> out(d.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return out;
}

template <class T>
std::vector<std::int64_t> as_ints(const std::vector<T>& v) {
  return std::vector<std::int64_t>(v.begin(), v.end());
}

template <class T>
std::vector<T> from_ints(const std::vector<std::int64_t>& v) {
  std::vector<T> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = static_cast<T>(v[i]);
  return out;
}

// Reads the entries of one engine under `prefix` with their expected sizes.
struct Reader {
  const io::Checkpoint& c;
  const std::string& prefix;
  std::string key(const char* name) const { return prefix + "." + name; }
  const std::vector<double>& reals(const char* name, std::optional<std::size_t> n = {}) const {
    return c.reals_of(key(name), n);
  }
  std::vector<Vec3> vec3s(const char* name, std::size_t n) const {
    return vecs(c.reals_of(key(name), 3 * n));
  }
  Vec3 vec3(const char* name) const { return vec3s(name, 1)[0]; }
  const std::vector<std::int64_t>& ints(const char* name, std::optional<std::size_t> n = {}) const {
    return c.ints_of(key(name), n);
  }
  double real(const char* name) const { return c.real(key(name)); }
  std::int64_t integer(const char* name) const { return c.integer(key(name)); }
};

std::vector<double> vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// A damaged file must give an error, not an index past an array's end.
bool lists_consistent(const NeighborLists& l, std::size_t n, std::size_t walls) {
  auto csr_ok = [n](const std::vector<std::uint32_t>& begin, std::size_t entries) {
    if (begin.size() != n + 1 || begin.front() != 0 || begin.back() != entries) return false;
    for (std::size_t i = 0; i < n; ++i)
      if (begin[i] > begin[i + 1]) return false;
    return true;
  };
  const std::size_t pairs = l.partner.size();
  if (!csr_ok(l.pair_begin, pairs) || !csr_ok(l.rev_begin, pairs) ||
      !csr_ok(l.wall_begin, l.wall_index.size()))
    return false;
  for (auto j : l.partner)
    if (j >= n) return false;
  for (auto k : l.rev_slot)
    if (k >= pairs) return false;
  for (auto w : l.wall_index)
    if (w >= walls) return false;
  return true;
}

}  // namespace

void PreparedWall::save_motion(io::Checkpoint& out, const std::string& prefix) const {
  auto key = [&](const char* name) { return prefix + "." + name; };
  out.put(key("point"), vec(point_));
  out.put(key("vertices"), flat(vertices_));
  out.put_real(key("cylinder_center_x_m"), cylinder_.center_x);
  out.put_real(key("cylinder_center_y_m"), cylinder_.center_y);
  out.put_real(key("cylinder_radius_m"), cylinder_.radius);
  out.put_real(key("cylinder_z_min_m"), cylinder_.z_min);
  out.put_real(key("cylinder_z_max_m"), cylinder_.z_max);
  out.put_real(key("floor_z_m"), floor_.z);
  out.put_int(key("moving"), moving_ ? 1 : 0);
  out.put(key("velocity"), vec(velocity_));
  out.put_real(key("radial_velocity_m_s"), radial_velocity_);
  out.put_real(key("travel_m"), travel_);
  out.put_int(key("travel_build"), static_cast<std::int64_t>(travel_build_));
}

void PreparedWall::restore_motion(const io::Checkpoint& in, const std::string& prefix) {
  const Reader r{in, prefix};
  const auto vertices = r.reals("vertices");
  if (vertices.size() != 3 * vertices_.size())
    throw io::InputError(
        fmt::format("{}: checkpoint entry \"{}\" holds {} vertices where the "
                    "scenario's wall has {}; the checkpoint belongs to another "
                    "scenario",
                    in.source, r.key("vertices"), vertices.size() / 3, vertices_.size()));
  point_ = r.vec3("point");
  vertices_ = vecs(vertices);
  cylinder_.center_x = r.real("cylinder_center_x_m");
  cylinder_.center_y = r.real("cylinder_center_y_m");
  cylinder_.radius = r.real("cylinder_radius_m");
  cylinder_.z_min = r.real("cylinder_z_min_m");
  cylinder_.z_max = r.real("cylinder_z_max_m");
  floor_.z = r.real("floor_z_m");
  moving_ = r.integer("moving") != 0;
  velocity_ = r.vec3("velocity");
  radial_velocity_ = r.real("radial_velocity_m_s");
  travel_ = r.real("travel_m");
  const auto build = r.integer("travel_build");
  if (build < 0)
    throw io::InputError(
        fmt::format("{}: checkpoint entry \"{}\" is negative; the file is "
                    "damaged",
                    in.source, r.key("travel_build")));
  travel_build_ = static_cast<std::size_t>(build);
}

// Entry names: docs/formats.md, "Checkpoint file". Arrays of one value per particle, per list
// entry or per contact slot hold x, y, z in turn where the value is a vector.
void Engine::save_state(io::Checkpoint& out, const std::string& prefix) const {
  const EngineState& s = impl_->s;
  const ParticleStore& p = s.particles;
  auto key = [&](const char* name) { return prefix + "." + name; };
  out.put(key("particles.id"), p.id);
  out.put(key("particles.material"), as_ints(p.material));
  out.put(key("particles.position"), flat(p.position));
  out.put(key("particles.velocity"), flat(p.velocity));
  out.put(key("particles.angular_velocity"), flat(p.angular_velocity));
  out.put(key("particles.force"), flat(p.force));
  out.put(key("particles.torque"), flat(p.torque));
  out.put(key("particles.velocity_pred"), flat(p.velocity_pred));
  out.put(key("particles.angular_velocity_pred"), flat(p.angular_velocity_pred));
  out.put(key("particles.radius"), p.radius);
  out.put(key("particles.inv_mass"), p.inv_mass);
  out.put(key("particles.inv_inertia"), p.inv_inertia);

  const NeighborLists& l = s.lists;
  out.put(key("lists.pair_begin"), as_ints(l.pair_begin));
  out.put(key("lists.partner"), as_ints(l.partner));
  out.put(key("lists.rev_begin"), as_ints(l.rev_begin));
  out.put(key("lists.rev_slot"), as_ints(l.rev_slot));
  out.put(key("lists.wall_begin"), as_ints(l.wall_begin));
  out.put(key("lists.wall_index"), as_ints(l.wall_index));
  out.put(key("lists.position_at_build"), flat(l.position_at_build));
  out.put_real(key("lists.skin_m"), s.skin);
  out.put_int(key("lists.rebuilds"), static_cast<std::int64_t>(s.rebuilds));

  const ContactSlots& c = s.slots;
  out.put_int(key("slots.stride"), c.stride);
  out.put(key("slots.history"), c.history);
  out.put(key("slots.force"), flat(c.force));
  out.put(key("slots.torque_j"), flat(c.torque_j));
  out.put(key("slots.overlap"), c.overlap);
  out.put(key("slots.wall_history"), c.wall_history);
  out.put(key("slots.wall_force"), flat(c.wall_force));
  out.put(key("slots.wall_overlap"), c.wall_overlap);

  out.put(key("walls.active"), as_ints(s.wall_active));
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const PreparedWall& wall = s.walls[w];
    const std::string wall_prefix = fmt::format("{}.wall_{}", prefix, w);
    std::vector<std::int64_t> open(wall.hole_count());
    for (std::size_t h = 0; h < open.size(); ++h) open[h] = wall.hole_open(h) ? 1 : 0;
    out.put(wall_prefix + ".holes_open", open);
    wall.save_motion(out, wall_prefix);
  }

  out.put_real(key("clock.time_s"), s.time);
  out.put_int(key("clock.step"), s.step);
  out.put_real(key("clock.time_step_s"), s.dt);
  out.put_real(key("clock.critical_time_step_s"), s.dt_critical);
  out.put(key("gravity"), vec(s.gravity));
  out.put(key("domain_min"), vec(s.domain_min));
  out.put(key("domain_max"), vec(s.domain_max));
  out.put_real(key("removed_mass_kg"), s.removed_mass);
  out.put_real(key("energy_start_j"), s.energy_start);
  out.put_real(key("energy_scale_j"), s.energy_scale);
  out.put_real(key("local_damping"), s.run.local_damping);
  std::vector<std::string> names;
  for (const auto& m : s.materials) names.push_back(m.name);
  out.put(key("materials"), fmt::format("{}", fmt::join(names, "\n")));
  out.put(key("contact_model"), s.run.contact_model);
}

Engine Engine::restore(SystemSpec spec, const io::Checkpoint& in, const std::string& prefix) {
  const Reader r{in, prefix};
  const std::string& file = in.source;
  std::vector<std::string> names;
  for (const auto& m : spec.materials) names.push_back(m.name);
  if (in.text(prefix + ".materials") != fmt::format("{}", fmt::join(names, "\n")) ||
      in.text(prefix + ".contact_model") != spec.run.contact_model)
    throw io::InputError(fmt::format(
        "{}: the checkpoint's materials or contact model differ from the scenario's; resume "
        "with the scenario text stored in the checkpoint",
        file));

  const auto ids = r.ints("particles.id");
  const std::size_t n = ids.size();
  const auto material = from_ints<std::int32_t>(r.ints("particles.material", n));
  const auto& radius = r.reals("particles.radius", n);
  const auto position = r.vec3s("particles.position", n);
  spec.particles.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (material[i] < 0 || static_cast<std::size_t>(material[i]) >= spec.materials.size())
      throw io::InputError(
          fmt::format("{}: particle {} has material index {}; the checkpoint is "
                      "damaged",
                      file, i, material[i]));
    ParticleSpec q;
    q.position = position[i];
    q.radius = radius[i];
    q.material = spec.materials[static_cast<std::size_t>(material[i])].name;
    q.id = ids[i];
    spec.particles.push_back(q);
  }
  // The saved step, whatever "auto" would give for the grains left now.
  spec.run.time_step_s = r.real("clock.time_step_s");
  Engine e(spec);
  EngineState& s = e.impl_->s;
  ParticleStore& p = s.particles;
  p.velocity = r.vec3s("particles.velocity", n);
  p.angular_velocity = r.vec3s("particles.angular_velocity", n);
  p.force = r.vec3s("particles.force", n);
  p.torque = r.vec3s("particles.torque", n);
  p.velocity_pred = r.vec3s("particles.velocity_pred", n);
  p.angular_velocity_pred = r.vec3s("particles.angular_velocity_pred", n);
  p.inv_mass = r.reals("particles.inv_mass", n);
  p.inv_inertia = r.reals("particles.inv_inertia", n);

  NeighborLists& l = s.lists;
  l.pair_begin = from_ints<std::uint32_t>(r.ints("lists.pair_begin", n + 1));
  l.partner = from_ints<std::uint32_t>(r.ints("lists.partner"));
  l.rev_begin = from_ints<std::uint32_t>(r.ints("lists.rev_begin", n + 1));
  l.rev_slot = from_ints<std::uint32_t>(r.ints("lists.rev_slot", l.partner.size()));
  l.wall_begin = from_ints<std::uint32_t>(r.ints("lists.wall_begin", n + 1));
  l.wall_index = from_ints<std::uint32_t>(r.ints("lists.wall_index"));
  l.position_at_build = r.vec3s("lists.position_at_build", n);
  const std::size_t pairs = l.partner.size(), walls = l.wall_index.size();
  if (!lists_consistent(l, n, s.walls.size()))
    throw io::InputError(
        fmt::format("{}: the checkpoint's neighbour lists are inconsistent; "
                    "the file is damaged",
                    file));
  s.skin = r.real("lists.skin_m");
  s.rebuilds = static_cast<std::size_t>(r.integer("lists.rebuilds"));

  ContactSlots& c = s.slots;
  if (r.integer("slots.stride") != c.stride)
    throw io::InputError(
        fmt::format("{}: contact history width differs from the model's; the "
                    "checkpoint is damaged",
                    file));
  const auto stride = static_cast<std::size_t>(c.stride);
  c.history = r.reals("slots.history", pairs * stride);
  c.force = r.vec3s("slots.force", pairs);
  c.torque_j = r.vec3s("slots.torque_j", pairs);
  c.overlap = r.reals("slots.overlap", pairs);
  c.wall_history = r.reals("slots.wall_history", walls * stride);
  c.wall_force = r.vec3s("slots.wall_force", walls);
  c.wall_overlap = r.reals("slots.wall_overlap", walls);

  s.wall_active = from_ints<char>(r.ints("walls.active", s.walls.size()));
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    PreparedWall& wall = s.walls[w];
    const std::string wall_prefix = fmt::format("{}.wall_{}", prefix, w);
    const auto& open = in.ints_of(wall_prefix + ".holes_open");
    if (open.size() != wall.hole_count())
      throw io::InputError(
          fmt::format("{}: checkpoint entry \"{}.holes_open\" holds {} holes "
                      "where the scenario's wall {} has {}; the checkpoint "
                      "belongs to another scenario",
                      file, wall_prefix, open.size(), w, wall.hole_count()));
    for (std::size_t h = 0; h < open.size(); ++h) wall.set_hole_open(h, open[h] != 0);
    wall.restore_motion(in, wall_prefix);
  }

  s.time = r.real("clock.time_s");
  s.step = r.integer("clock.step");
  s.dt = r.real("clock.time_step_s");
  s.dt_critical = r.real("clock.critical_time_step_s");
  s.gravity = r.vec3("gravity");
  s.domain_min = r.vec3("domain_min");
  s.domain_max = r.vec3("domain_max");
  s.removed_mass = r.real("removed_mass_kg");
  s.energy_start = r.real("energy_start_j");
  s.energy_scale = r.real("energy_scale_j");
  s.run.local_damping = r.real("local_damping");
  return e;
}

}  // namespace silosense::dem
