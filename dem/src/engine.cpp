// Building and stepping the engine. Integration is velocity Verlet for translation and rotation
// (spheres: isotropic inertia, no gyroscopic term). Velocity-dependent forces (dashpots, shear
// springs) are evaluated with the velocity predicted at the new time, v(t) + dt a(t), rather
// than the half-step velocity, which keeps the restitution error second order in dt (cf. the
// improved velocity Verlet of arXiv:2410.14798).
#include "silosense/dem/engine.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "engine_impl.h"
#include "wall_motion.h"

namespace silosense::dem {
namespace {

struct ModelEntry {
  std::string_view name;
  void (*check)(const std::vector<Material>&, io::Problems&);
  AnyContactLoop (*make)(const std::vector<Material>&, const ModelOptions&);
  int stride;
};

template <class M>
ModelEntry entry(std::string_view name) {
  return {name, &ContactLoop<M>::check,
          [](const std::vector<Material>& m, const ModelOptions& o) -> AnyContactLoop {
            return ContactLoop<M>(m, o);
          },
          M::kHistorySize};
}

// The registry of named models (one table, as LAMMPS' gran_sub_mod_register.cpp).
const std::vector<ModelEntry>& model_table() {
  static const std::vector<ModelEntry> table = {
      entry<LinearPfc>("linear_pfc"),
      entry<HertzMindlin>("hertz_mindlin"),
      entry<WithRollingEpsd<LinearPfc>>("linear_pfc+rolling_epsd"),
      entry<WithRollingEpsd<HertzMindlin>>("hertz_mindlin+rolling_epsd"),
      entry<LinearPfcBond>("linear_pfc+bond"),
  };
  return table;
}

bool finite(const Vec3& v) { return v.allFinite(); }

// PFC local damping (PFC3D manual, "local damping"): F_k - alpha |F_k| sign(v_k) per component.
Vec3 damped(const Vec3& f, const Vec3& v, double alpha) {
  if (alpha == 0.0) return f;
  Vec3 out;
  for (int k = 0; k < 3; ++k) {
    const double sign = v[k] > 0.0 ? 1.0 : (v[k] < 0.0 ? -1.0 : 0.0);
    out[k] = f[k] - alpha * std::abs(f[k]) * sign;
  }
  return out;
}

void check_run(const RunSettings& r, io::Problems& problems) {
  auto need = [&](bool ok, const std::string& line) {
    if (!ok) problems.add(line);
  };
  need(r.duration_s >= 0.0, fmt::format("run.duration_s = {} must be >= 0", r.duration_s));
  need(r.output_every_s >= 0.0,
       fmt::format("run.output_every_s = {} must be >= 0", r.output_every_s));
  if (r.time_step_s) {
    need(*r.time_step_s > 0.0,
         fmt::format("run.time_step_s = {} must be > 0 or \"auto\"", *r.time_step_s));
  }
  need(r.time_step_safety > 0.0 && r.time_step_safety <= 1.0,
       fmt::format("run.time_step_safety = {} must be in (0, 1]", r.time_step_safety));
  need(r.gravity.allFinite(), "run.gravity must be finite");
  need(r.threads >= 0, fmt::format("run.threads = {} must be >= 0 (0: all cores)", r.threads));
  need(r.local_damping >= 0.0 && r.local_damping < 1.0,
       fmt::format("run.local_damping = {} must be in [0, 1)", r.local_damping));
  need(r.neighbor_skin_ratio > 0.0,
       fmt::format("run.neighbor_skin_ratio = {} must be > 0", r.neighbor_skin_ratio));
  need(r.resort_every_rebuilds >= 0,
       fmt::format("run.resort_every_rebuilds = {} must be >= 0", r.resort_every_rebuilds));
  need(r.max_overlap_ratio > 0.0 && r.max_overlap_ratio < 1.0,
       fmt::format("run.max_overlap_ratio = {} must be in (0, 1)", r.max_overlap_ratio));
  need(r.energy_growth_limit > 0.0,
       fmt::format("run.energy_growth_limit = {} must be > 0", r.energy_growth_limit));
  need(r.guard_every_steps > 0,
       fmt::format("run.guard_every_steps = {} must be > 0", r.guard_every_steps));
}

// The largest viscous damping ratio of any pair the run can form (pair values are means of the
// two materials', so the largest material value bounds them). Hertz-Mindlin's dashpot
// g sqrt(S m*) against the tangent stiffness S is a damping ratio of g / 2.
double max_damping_ratio(const std::vector<Material>& materials,
                         const std::set<std::int32_t>& particle_materials,
                         const std::set<std::int32_t>& wall_materials, const std::string& model,
                         const ModelOptions& options) {
  const bool hertz = model.starts_with("hertz");
  double beta = 0.0;
  auto take = [&](std::int32_t index) {
    const Material& m = materials[static_cast<std::size_t>(index)];
    if (hertz)
      beta =
          std::max(beta, 0.5 * restitution_damping_factor(m.restitution, options.normal_tension));
    else
      beta = std::max({beta, m.damping_normal, m.damping_shear});
  };
  for (auto a : particle_materials) take(a);
  for (auto a : wall_materials) take(a);
  return beta;
}

}  // namespace

void init_particle(ParticleStore& p, std::size_t i, const ParticleSpec& q, std::int32_t material,
                   double density, std::int64_t id) {
  const double mass = density * 4.0 / 3.0 * std::numbers::pi * q.radius * q.radius * q.radius;
  p.position[i] = q.position;
  p.velocity[i] = q.velocity;
  p.angular_velocity[i] = q.angular_velocity;
  p.velocity_pred[i] = q.velocity;
  p.angular_velocity_pred[i] = q.angular_velocity;
  p.force[i].setZero();
  p.torque[i].setZero();
  p.radius[i] = q.radius;
  p.inv_mass[i] = 1.0 / mass;
  p.inv_inertia[i] = 1.0 / (0.4 * mass * q.radius * q.radius);
  p.material[i] = material;
  p.id[i] = id;
}

std::vector<std::string> contact_model_names() {
  std::vector<std::string> out;
  for (const auto& e : model_table()) out.emplace_back(e.name);
  return out;
}

Engine::Engine(const SystemSpec& spec) : impl_(std::make_unique<Impl>()) {
  EngineState& s = impl_->s;
  io::Problems problems;
  s.run = spec.run;
  check_run(spec.run, problems);

  const ModelEntry* model = nullptr;
  for (const auto& e : model_table()) {
    if (e.name == spec.run.contact_model) model = &e;
  }
  if (!model) {
    problems.add(fmt::format("run.contact_model = \"{}\" is not a contact model; valid: {}",
                             spec.run.contact_model, fmt::join(contact_model_names(), ", ")));
  }

  std::map<std::string, std::int32_t> material_index;
  for (const Material& m : spec.materials) {
    if (!material_index.emplace(m.name, static_cast<std::int32_t>(s.materials.size())).second) {
      problems.add(fmt::format("material.{} is defined twice", m.name));
    }
    s.materials.push_back(m);
  }
  if (model) model->check(s.materials, problems);
  auto known = [&] {
    std::vector<std::string> names;
    for (const auto& [name, index] : material_index) names.push_back(name);
    return fmt::format("{}", fmt::join(names, ", "));
  };

  // Particles.
  ParticleStore& p = s.particles;
  p.resize(spec.particles.size());
  std::set<std::int64_t> ids;
  std::set<std::int32_t> used_materials;
  for (std::size_t i = 0; i < spec.particles.size(); ++i) {
    const ParticleSpec& q = spec.particles[i];
    const auto it = material_index.find(q.material);
    if (it == material_index.end()) {
      problems.add(fmt::format("particle[{}].material = \"{}\" is not defined; known: {}", i,
                               q.material, known()));
      continue;
    }
    if (!(q.radius > 0.0) || !std::isfinite(q.radius)) {
      problems.add(fmt::format("particle[{}].radius = {} must be > 0", i, q.radius));
      continue;
    }
    if (!finite(q.position) || !finite(q.velocity) || !finite(q.angular_velocity)) {
      problems.add(fmt::format("particle[{}] has a non-finite position or velocity", i));
    }
    const Material& m = s.materials[static_cast<std::size_t>(it->second)];
    if (!(m.density > 0.0) || !std::isfinite(m.density)) {
      problems.add(fmt::format("material.{}.density = {} must be > 0 (particle[{}] uses it)",
                               m.name, m.density, i));
      continue;
    }
    const std::int64_t id = q.id >= 0 ? q.id : static_cast<std::int64_t>(i);
    if (!ids.insert(id).second)
      problems.add(fmt::format("particle[{}].id = {} is used twice", i, id));
    init_particle(p, i, q, it->second, m.density, id);
    used_materials.insert(it->second);
  }

  // Walls.
  std::set<std::int32_t> wall_materials;
  for (std::size_t w = 0; w < spec.walls.size(); ++w) {
    const WallSpec& ws = spec.walls[w];
    s.walls.emplace_back(ws, w, problems);
    const auto it = material_index.find(ws.material);
    if (it == material_index.end()) {
      problems.add(fmt::format("wall[{}].material = \"{}\" is not defined; known: {}", w,
                               ws.material, known()));
    }
    s.wall_material.push_back(it == material_index.end() ? 0 : it->second);
    if (it != material_index.end()) wall_materials.insert(it->second);
    s.wall_active.push_back(1);
    s.wall_remove_at.push_back(ws.remove_at_s);
    s.wall_names.push_back(ws.name);
    if (ws.remove_at_s && !(*ws.remove_at_s >= 0.0)) {
      problems.add(fmt::format("wall[{}].remove_at_s = {} must be >= 0", w, *ws.remove_at_s));
    }
  }
  problems.throw_if_any();

  impl_->loop = model->make(s.materials, s.run.model_options);
  s.slots.stride = model->stride;

  // Critical time step sqrt(m_min / k_max) over the pairs this run can form.
  double m_min = std::numeric_limits<double>::infinity();
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    m_min = std::min(m_min, p.mass(i));
    r_max = std::max(r_max, p.radius[i]);
  }
  double k_max = 0.0;
  std::visit(
      [&](const auto& l) {
        for (auto a : used_materials) {
          for (auto b : used_materials) {
            k_max = std::max(
                k_max, l.stiffness_bound(static_cast<std::size_t>(a), static_cast<std::size_t>(b),
                                         0.5 * r_max, s.run.max_overlap_ratio));
          }
          for (auto b : wall_materials) {
            k_max = std::max(
                k_max, l.stiffness_bound(static_cast<std::size_t>(a), static_cast<std::size_t>(b),
                                         r_max, s.run.max_overlap_ratio));
          }
        }
      },
      *impl_->loop);
  // Viscous damping shrinks the stable step. For a damped oscillator (frequency w, damping
  // ratio b) this integrator, whose dashpots see the predicted velocity v + dt a, is stable for
  // w dt < 2 (sqrt(1 + 4 b^2) - 2 b): the central-difference bound (Belytschko, Liu & Moran 2000,
  // eq. 6.2.13) with b doubled (amplification-matrix eigenvalues; see docs/dem_engine.md). With
  // b = 0.6 that is 0.36 of the undamped bound; without it dense, heavily damped beds go unstable
  // grain by grain (thesis model 1 tripped the overlap guard while settling).
  if (!std::isfinite(k_max)) {
    // A grain with an infinite spring has no stable step: the step would be 0 and the run
    // endless. Only walls may be rigid.
    for (auto a : used_materials) {
      const Material& m = s.materials[static_cast<std::size_t>(a)];
      for (const auto& [key, value] : {std::pair<const char*, double>{"kn", m.kn},
                                       {"ks", m.ks},
                                       {"young_modulus", m.young_modulus}}) {
        // 1e150: the series rule k1 k2 / (k1 + k2) overflows above about 1e154.
        if (!(value < 1e150))
          problems.add(fmt::format(
              "material.{}.{} = {:g}: a grain cannot be rigid (its stable time step would be 0); "
              "give a finite stiffness (inf is for walls only)",
              m.name, key, value));
      }
    }
    if (problems.empty())
      problems.add(
          "the stiffest contact of the run is infinite; give finite kn, ks and "
          "young_modulus to the grains' materials");
    problems.throw_if_any();
  }
  const double beta = max_damping_ratio(s.materials, used_materials, wall_materials,
                                        spec.run.contact_model, spec.run.model_options);
  const double damping_factor = std::sqrt(1.0 + 4.0 * beta * beta) - 2.0 * beta;
  s.dt_critical = k_max > 0.0 ? std::sqrt(m_min / k_max) * damping_factor
                              : std::numeric_limits<double>::infinity();
  if (s.run.time_step_s) {
    s.dt = *s.run.time_step_s;
    if (s.dt > s.dt_critical) {
      problems.add(fmt::format(
          "run.time_step_s = {:.6g} s is above the stable time step sqrt(m_min / k_max) x "
          "(sqrt(1 + 4 b^2) - 2 b) = {:.6g} s (m_min = {:.6g} kg, k_max = {:.6g} N/m, damping "
          "ratio b = {:.3g}); give a smaller step or \"auto\" (= run.time_step_safety {} x the "
          "stable step)",
          s.dt, s.dt_critical, m_min, k_max, beta, s.run.time_step_safety));
    }
  } else {
    s.dt = s.run.time_step_safety * s.dt_critical;
    if (!std::isfinite(s.dt)) {
      problems.add(
          "run.time_step_s = \"auto\" needs at least one particle with a stiff material; "
          "give run.time_step_s as a number");
    }
  }
  if (std::isfinite(s.dt) && s.dt > 0.0 && s.dt < kMinTimeStep) {
    problems.add(fmt::format(
        "the time step {:.3g} s is below the floor of {:.3g} s (stable step sqrt(m_min / k_max) "
        "= {:.3g} s with m_min = {:.3g} kg, k_max = {:.3g} N/m): such a run takes forever; lower "
        "the materials' kn / ks / young_modulus, raise their density or the smallest radius, or "
        "give a larger run.time_step_s",
        s.dt, kMinTimeStep, s.dt_critical, m_min, k_max));
  }
  problems.throw_if_any();

  s.threads = s.run.threads > 0 ? s.run.threads : omp_get_max_threads();
  s.gravity = s.run.gravity;
  s.skin = s.run.neighbor_skin_ratio * r_max;

  // Domain: given, or the initial extent (particles and finite walls) generously padded.
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = lo.cwiseMin(p.position[i] - Vec3::Constant(p.radius[i]));
    hi = hi.cwiseMax(p.position[i] + Vec3::Constant(p.radius[i]));
  }
  for (const auto& w : s.walls) {
    for (const Vec3& v : w.extent_points()) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  }
  if (p.size() == 0 && !lo.allFinite()) lo = hi = Vec3::Zero();
  const double pad = std::max(2.0 * (hi - lo).maxCoeff(), 100.0 * r_max);
  s.domain_min = s.run.domain_min.value_or(lo - Vec3::Constant(pad));
  s.domain_max = s.run.domain_max.value_or(hi + Vec3::Constant(pad));

  build_neighbor_lists(p, s.walls, s.wall_active, s.skin, s.threads, s.lists);
  restore_history({}, {}, s);
  impl_->compute_forces();

  const EnergyBudget e = energy();
  s.energy_start = e.total_j();
  const double height = std::abs((s.domain_max - s.domain_min).dot(s.gravity.normalized()));
  s.energy_scale = e.kinetic_j + e.elastic_j +
                   (s.gravity.norm() > 0.0 ? total_mass_kg() * s.gravity.norm() * height : 0.0);
}

Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

void Engine::Impl::rebuild(const std::vector<char>* erase) {
  const HistoryArchive archive = save_history(s);
  ParticleStore& p = s.particles;
  // Where each particle was when the archive was saved, through the removal and the re-sort.
  std::vector<std::uint32_t> old_of_new(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    old_of_new[i] = i < archive.rows ? static_cast<std::uint32_t>(i) : HistoryArchive::kNone;
  }
  std::vector<char> leaving;
  if (s.exit_below_z) {
    leaving = erase ? *erase : std::vector<char>(p.size(), 0);
    bool any = false;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.position[i].z() < *s.exit_below_z) leaving[i] = 1;
      any |= leaving[i] != 0;
    }
    erase = any ? &leaving : nullptr;
  }
  if (erase) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if ((*erase)[i])
        s.removed_mass += p.mass(i);
      else
        old_of_new[kept++] = old_of_new[i];
    }
    old_of_new.resize(kept);
    p.erase_flagged(*erase);
  }
  const int every = s.run.resort_every_rebuilds;
  if (every > 0 && s.rebuilds % static_cast<std::size_t>(every) == 0 && p.size() > 0) {
    double r_max = 0.0;
    for (double r : p.radius) r_max = std::max(r_max, r);
    const std::vector<std::uint32_t> order = cell_order(p, 2.0 * r_max + s.skin);
    p.permute(order);
    std::vector<std::uint32_t> moved(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) moved[i] = old_of_new[order[i]];
    old_of_new.swap(moved);
  }
  build_neighbor_lists(p, s.walls, s.wall_active, s.skin, s.threads, s.lists);
  restore_history(archive, old_of_new, s);
  ++s.rebuilds;
}

namespace {

// Walls whose removal time has come are switched off; true when one was (the lists change).
bool remove_due_walls(EngineState& s) {
  bool removed = false;
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    if (s.wall_active[w] && s.wall_remove_at[w] && s.time >= *s.wall_remove_at[w] - 0.5 * s.dt) {
      s.wall_active[w] = 0;
      removed = true;
    }
  }
  return removed;
}

// The opening half kick and the drift of particle i, and the predicted velocities the dashpots
// use; returns its squared displacement since the last list build (infinite for NaN, which forces
// a rebuild). Locals, stored once at the end: the arrays might alias as far as the compiler
// knows, so in-place updates would be reloaded after every store.
template <class Damp>
[[gnu::always_inline]] inline double open_particle(ParticleStore& p, const NeighborLists& lists,
                                                   std::size_t i, double dt, Damp damp) {
  const double half = 0.5 * dt;
  const Vec3 a = damp(p.force[i], p.velocity[i]) * p.inv_mass[i];
  const Vec3 b = damp(p.torque[i], p.angular_velocity[i]) * p.inv_inertia[i];
  const Vec3 v = p.velocity[i] + half * a;
  const Vec3 w = p.angular_velocity[i] + half * b;
  const Vec3 x = p.position[i] + dt * v;
  const double d2 = (x - lists.position_at_build[i]).squaredNorm();
  p.velocity[i] = v;
  p.angular_velocity[i] = w;
  p.position[i] = x;
  p.velocity_pred[i] = v + half * a;
  p.angular_velocity_pred[i] = w + half * b;
  return d2 == d2 ? d2 : std::numeric_limits<double>::infinity();
}

// The closing half kick of particle i, from the force just gathered.
template <class Damp>
[[gnu::always_inline]] inline void close_particle(ParticleStore& p, std::size_t i, double dt,
                                                  Damp damp) {
  const double half = 0.5 * dt;
  p.velocity[i] += half * damp(p.force[i], p.velocity_pred[i]) * p.inv_mass[i];
  p.angular_velocity[i] += half * damp(p.torque[i], p.angular_velocity_pred[i]) * p.inv_inertia[i];
}

}  // namespace

void Engine::step() { run_steps(1); }

void Engine::advance(double seconds) {
  run_steps(static_cast<std::int64_t>(std::llround(seconds / impl_->s.dt)));
}

void Engine::run_steps(std::int64_t steps) {
  // Without local damping (all of a discharge) the damping term is compiled out.
  const double alpha = impl_->s.run.local_damping;
  if (alpha == 0.0) {
    run_steps_as(steps, [](const Vec3& f, const Vec3&) { return f; });
  } else {
    run_steps_as(steps, [alpha](const Vec3& f, const Vec3& v) { return damped(f, v, alpha); });
  }
}

// Velocity Verlet: per step the opening half kick and drift, the clock and the walls, a list
// rebuild when due, then the forces with each particle's closing half kick in the same pass.
// Inside a run of steps the next step's opening kick and drift join that pass too (the same
// arithmetic on the same values, so the same bits), which saves a pass over the particles and
// a join per step; a step that checks the guards, and the last, close alone, so the guards and
// the caller see whole steps.
template <class Damp>
void Engine::run_steps_as(std::int64_t steps, Damp damp) {
  if (steps <= 0) return;
  EngineState& s = impl_->s;
  ParticleStore& p = s.particles;
  const double dt = s.dt;
  auto open_all = [&] {
    return parallel_max(s.threads, p.size(),
                        [&](std::size_t i) { return open_particle(p, s.lists, i, dt, damp); });
  };
  bool rebuild = remove_due_walls(s);
  double moved = open_all();
  for (std::int64_t k = 0; k < steps; ++k) {
    s.particle_steps += static_cast<double>(p.size());
    ++s.step;
    s.time = static_cast<double>(s.step) * dt;
    if (advance_walls(s)) rebuild = true;
    // A non-finite position would size the cell grid from NaN: fail with the guard's message
    // (which names the time step) before the lists are built.
    if (!std::isfinite(moved)) check_guards();
    if (rebuild || moved > 0.25 * s.skin * s.skin) impl_->rebuild();
    const bool guard = s.step % s.run.guard_every_steps == 0;
    const bool fuse = k + 1 < steps && !guard;
    if (fuse) {
      std::atomic<double> largest{0.0};
      auto close_open = [&](std::size_t i) {
        close_particle(p, i, dt, damp);
        return open_particle(p, s.lists, i, dt, damp);
      };
      MaxAfter<decltype(close_open)> after{close_open, &largest};
      impl_->compute_forces(after);
      moved = largest.load(std::memory_order_relaxed);
    } else {
      impl_->compute_forces([&](std::size_t i) { close_particle(p, i, dt, damp); });
      if (guard) check_guards();
    }
    if (k + 1 == steps) break;
    // The next step's start, in the order an unfused step has it: walls due, then the drift.
    rebuild = remove_due_walls(s);
    if (!fuse) moved = open_all();
  }
}

void Engine::set_threads(int threads) {
  impl_->s.threads = threads > 0 ? threads : omp_get_max_threads();
}

std::size_t Engine::remove_particles_if(
    const std::function<bool(const ParticleStore&, std::size_t)>& remove) {
  const ParticleStore& p = impl_->s.particles;
  std::vector<char> flags(p.size(), 0);
  std::size_t count = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (remove(p, i)) {
      flags[i] = 1;
      ++count;
    }
  }
  if (count > 0) impl_->rebuild(&flags);
  return count;
}

void Engine::remove_below_at_rebuilds(std::optional<double> z_m) { impl_->s.exit_below_z = z_m; }

std::size_t Engine::remove_particles_below(double z_m) {
  return remove_particles_if(
      [z_m](const ParticleStore& p, std::size_t i) { return p.position[i].z() < z_m; });
}

WallId Engine::wall(std::string_view name) const {
  const EngineState& s = impl_->s;
  for (std::size_t w = 0; w < s.walls.size(); ++w)
    if (s.wall_names[w] == name) return WallId(w);
  throw io::InputError(
      fmt::format("no wall named \"{}\"; the walls are: {}", name, fmt::join(s.wall_names, ", ")));
}

void Engine::remove_wall(WallId wall) {
  EngineState& s = impl_->s;
  if (wall.index_ >= s.walls.size() || !s.wall_active[wall.index_]) return;
  s.wall_active[wall.index_] = 0;
  impl_->rebuild();
}

}  // namespace silosense::dem
