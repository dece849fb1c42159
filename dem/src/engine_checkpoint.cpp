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
  const std::vector<std::int64_t>& ints(const char* name, std::optional<std::size_t> n = {}) const {
    return c.ints_of(key(name), n);
  }
  double real(const char* name) const { return c.real(key(name)); }
  std::int64_t integer(const char* name) const { return c.integer(key(name)); }
};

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

std::vector<double> PreparedWall::motion_state() const {
  std::vector<double> out{point_.x(), point_.y(), point_.z(), cylinder_.center_x,
                          cylinder_.center_y, cylinder_.radius, cylinder_.z_min, cylinder_.z_max,
                          floor_.z, velocity_.x(), velocity_.y(), velocity_.z(), radial_velocity_,
                          travel_, static_cast<double>(travel_build_), moving_ ? 1.0 : 0.0};
  for (const Vec3& v : vertices_) out.insert(out.end(), {v.x(), v.y(), v.z()});
  return out;
}

bool PreparedWall::set_motion_state(const std::vector<double>& s) {
  if (s.size() != 16 + 3 * vertices_.size()) return false;
  point_ = Vec3(s[0], s[1], s[2]);
  cylinder_.center_x = s[3];
  cylinder_.center_y = s[4];
  cylinder_.radius = s[5];
  cylinder_.z_min = s[6];
  cylinder_.z_max = s[7];
  floor_.z = s[8];
  velocity_ = Vec3(s[9], s[10], s[11]);
  radial_velocity_ = s[12];
  travel_ = s[13];
  travel_build_ = static_cast<std::size_t>(s[14]);
  moving_ = s[15] != 0.0;
  for (std::size_t k = 0; k < vertices_.size(); ++k)
    vertices_[k] = Vec3(s[16 + 3 * k], s[17 + 3 * k], s[18 + 3 * k]);
  return true;
}

void Engine::save_state(io::Checkpoint& out, const std::string& prefix) const {
  const EngineState& s = impl_->s;
  const ParticleStore& p = s.particles;
  auto key = [&](const char* name) { return prefix + "." + name; };
  out.put(key("position"), flat(p.position));
  out.put(key("velocity"), flat(p.velocity));
  out.put(key("angular_velocity"), flat(p.angular_velocity));
  out.put(key("force"), flat(p.force));
  out.put(key("torque"), flat(p.torque));
  out.put(key("velocity_pred"), flat(p.velocity_pred));
  out.put(key("angular_velocity_pred"), flat(p.angular_velocity_pred));
  out.put(key("radius"), p.radius);
  out.put(key("inv_mass"), p.inv_mass);
  out.put(key("inv_inertia"), p.inv_inertia);
  out.put(key("material"), as_ints(p.material));
  out.put(key("id"), p.id);

  const NeighborLists& l = s.lists;
  out.put(key("list_pair_begin"), as_ints(l.pair_begin));
  out.put(key("list_partner"), as_ints(l.partner));
  out.put(key("list_rev_begin"), as_ints(l.rev_begin));
  out.put(key("list_rev_slot"), as_ints(l.rev_slot));
  out.put(key("list_wall_begin"), as_ints(l.wall_begin));
  out.put(key("list_wall_index"), as_ints(l.wall_index));
  out.put(key("list_position_at_build"), flat(l.position_at_build));

  const ContactSlots& c = s.slots;
  out.put_int(key("slot_stride"), c.stride);
  out.put(key("slot_history"), c.history);
  out.put(key("slot_force"), flat(c.force));
  out.put(key("slot_torque_j"), flat(c.torque_j));
  out.put(key("slot_overlap"), c.overlap);
  out.put(key("slot_wall_history"), c.wall_history);
  out.put(key("slot_wall_force"), flat(c.wall_force));
  out.put(key("slot_wall_overlap"), c.wall_overlap);

  std::vector<std::int64_t> holes;  // per wall: count, then 0/1 per hole
  for (const auto& w : s.walls) {
    holes.push_back(static_cast<std::int64_t>(w.hole_count()));
    for (std::size_t h = 0; h < w.hole_count(); ++h) holes.push_back(w.hole_open(h) ? 1 : 0);
  }
  out.put(key("wall_holes_open"), holes);
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    out.put(fmt::format("{}.wall_motion_{}", prefix, w), s.walls[w].motion_state());
  out.put(key("wall_active"), as_ints(s.wall_active));

  out.put(key("gravity"), std::vector<double>{s.gravity.x(), s.gravity.y(), s.gravity.z()});
  out.put(key("domain"), std::vector<double>{s.domain_min.x(), s.domain_min.y(), s.domain_min.z(),
                                             s.domain_max.x(), s.domain_max.y(), s.domain_max.z()});
  out.put_real(key("dt"), s.dt);
  out.put_real(key("dt_critical"), s.dt_critical);
  out.put_real(key("time"), s.time);
  out.put_int(key("step"), s.step);
  out.put_real(key("skin"), s.skin);
  out.put_int(key("rebuilds"), static_cast<std::int64_t>(s.rebuilds));
  out.put_real(key("removed_mass"), s.removed_mass);
  out.put_real(key("energy_start"), s.energy_start);
  out.put_real(key("energy_scale"), s.energy_scale);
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

  const auto ids = r.ints("id");
  const std::size_t n = ids.size();
  const auto material = from_ints<std::int32_t>(r.ints("material", n));
  const auto& radius = r.reals("radius", n);
  const auto position = r.vec3s("position", n);
  spec.particles.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (material[i] < 0 || static_cast<std::size_t>(material[i]) >= spec.materials.size())
      throw io::InputError(fmt::format("{}: particle {} has material index {}; the checkpoint is "
                                       "damaged", file, i, material[i]));
    ParticleSpec q;
    q.position = position[i];
    q.radius = radius[i];
    q.material = spec.materials[static_cast<std::size_t>(material[i])].name;
    q.id = ids[i];
    spec.particles.push_back(q);
  }
  // The saved step, whatever "auto" would give for the grains left now.
  spec.run.time_step_s = r.real("dt");
  Engine e(spec);
  EngineState& s = e.impl_->s;
  ParticleStore& p = s.particles;
  p.velocity = r.vec3s("velocity", n);
  p.angular_velocity = r.vec3s("angular_velocity", n);
  p.force = r.vec3s("force", n);
  p.torque = r.vec3s("torque", n);
  p.velocity_pred = r.vec3s("velocity_pred", n);
  p.angular_velocity_pred = r.vec3s("angular_velocity_pred", n);
  p.inv_mass = r.reals("inv_mass", n);
  p.inv_inertia = r.reals("inv_inertia", n);

  NeighborLists& l = s.lists;
  l.pair_begin = from_ints<std::uint32_t>(r.ints("list_pair_begin", n + 1));
  l.partner = from_ints<std::uint32_t>(r.ints("list_partner"));
  l.rev_begin = from_ints<std::uint32_t>(r.ints("list_rev_begin", n + 1));
  l.rev_slot = from_ints<std::uint32_t>(r.ints("list_rev_slot", l.partner.size()));
  l.wall_begin = from_ints<std::uint32_t>(r.ints("list_wall_begin", n + 1));
  l.wall_index = from_ints<std::uint32_t>(r.ints("list_wall_index"));
  l.position_at_build = r.vec3s("list_position_at_build", n);
  const std::size_t pairs = l.partner.size(), walls = l.wall_index.size();
  if (!lists_consistent(l, n, s.walls.size()))
    throw io::InputError(fmt::format("{}: the checkpoint's neighbour lists are inconsistent; "
                                     "the file is damaged",
                                     file));

  ContactSlots& c = s.slots;
  if (r.integer("slot_stride") != c.stride)
    throw io::InputError(fmt::format("{}: contact history width differs from the model's; the "
                                     "checkpoint is damaged", file));
  const auto stride = static_cast<std::size_t>(c.stride);
  c.history = r.reals("slot_history", pairs * stride);
  c.force = r.vec3s("slot_force", pairs);
  c.torque_j = r.vec3s("slot_torque_j", pairs);
  c.overlap = r.reals("slot_overlap", pairs);
  c.wall_history = r.reals("slot_wall_history", walls * stride);
  c.wall_force = r.vec3s("slot_wall_force", walls);
  c.wall_overlap = r.reals("slot_wall_overlap", walls);

  const auto& holes = r.ints("wall_holes_open");
  s.wall_active = from_ints<char>(r.ints("wall_active", s.walls.size()));
  std::size_t k = 0;
  for (auto& w : s.walls) {
    if (k >= holes.size() || holes[k] != static_cast<std::int64_t>(w.hole_count()))
      throw io::InputError(fmt::format("{}: the checkpoint's walls differ from the scenario's",
                                       file));
    ++k;
    for (std::size_t h = 0; h < w.hole_count(); ++h, ++k) w.set_hole_open(h, holes.at(k) != 0);
  }
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (!s.walls[w].set_motion_state(in.reals_of(fmt::format("{}.wall_motion_{}", prefix, w))))
      throw io::InputError(fmt::format("{}: the checkpoint's wall {} differs from the scenario's",
                                       file, w));

  const auto& g = r.reals("gravity", 3);
  s.gravity = Vec3(g[0], g[1], g[2]);
  const auto& d = r.reals("domain", 6);
  s.domain_min = Vec3(d[0], d[1], d[2]);
  s.domain_max = Vec3(d[3], d[4], d[5]);
  s.dt = r.real("dt");
  s.dt_critical = r.real("dt_critical");
  s.time = r.real("time");
  s.step = r.integer("step");
  s.skin = r.real("skin");
  s.rebuilds = static_cast<std::size_t>(r.integer("rebuilds"));
  s.removed_mass = r.real("removed_mass");
  s.energy_start = r.real("energy_start");
  s.energy_scale = r.real("energy_scale");
  s.run.local_damping = r.real("local_damping");
  return e;
}

}  // namespace silosense::dem
