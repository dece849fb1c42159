#include "silosense/scenario/silo_run.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include "random.h"
#include "silo_driver_state.h"
#include "silo_fill.h"
#include "silosense/io/checkpoint_file.h"
#include "silosense/dem/engine.h"
#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/version.h"

namespace silosense::scenario {

const char* to_string(DischargeEnd end) {
  switch (end) {
    case DischargeEnd::kEmptied: return "emptied";
    case DischargeEnd::kStopFraction: return "stop fraction reached";
    case DischargeEnd::kMaxTime: return "maximum time reached";
    case DischargeEnd::kJammed: return "jammed";
    case DischargeEnd::kStalled: return "flow stopped (residual heap)";
  }
  return "unknown";
}

io::RunInfo silo_run_info(const SiloScenario& s) {
  io::RunInfo info;
  info.scenario_name = s.name;
  info.scenario_text = s.text;
  info.tool_version = io::version_string();
  info.silo = s.silo.geometry;
  for (const auto& m : s.system.materials) info.materials.push_back(m.record());
  return info;
}

std::vector<dem::WallSpec> silo_walls(const SiloScenario& s, double top_z) {
  const auto& g = s.silo.geometry;
  std::vector<dem::WallSpec> walls;
  walls.push_back({"wall", dem::CylinderWall{0.0, 0.0, g.radius_m, g.floor_z_m, top_z},
                   s.silo.wall_material, std::nullopt});
  dem::FloorWall floor;
  floor.z = g.floor_z_m;
  for (const auto& gate : g.gates) {
    dem::FloorHole hole;
    hole.name = gate.name;
    if (gate.shape == "circle") {
      hole.circle = true;
      hole.center_x = gate.center_x_m;
      hole.center_y = gate.center_y_m;
      hole.radius = gate.radius_m;
    } else {
      hole.polygon = gate_outline(gate);
    }
    floor.holes.push_back(hole);
  }
  walls.push_back({"floor", floor, s.silo.wall_material, std::nullopt});
  return walls;
}

namespace {

using Clock = std::chrono::steady_clock;

const dem::Material& find_material(const dem::SystemSpec& spec, const std::string& name) {
  for (const auto& m : spec.materials)
    if (m.name == name) return m;
  throw io::InputError(fmt::format("material \"{}\" is not defined", name));
}

struct Grains {
  std::vector<PlacedSphere> spheres;
  double radius_scale = 1.0;
};

// Final radii uniform in [rmin, rmax]; with a given count, scaled (ratio kept) so that the
// grains fill the region at the target porosity: PFC's radius expansion sets sizes this way.
std::vector<double> draw_radii(const FillSpec& f, double R, double& scale, Rng& rng) {
  std::size_t n = f.particles > 0 ? static_cast<std::size_t>(f.particles)
                                  : grains_for_fill(R, f.height_m, f.porosity, f.radius_min_m,
                                                    f.radius_max_m);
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

}  // namespace

double phase_eta_s(double wall_s, double simulated_s, double phase_time, double limit) {
  if (wall_s <= 0 || simulated_s <= 0 || limit <= phase_time) return -1.0;
  return wall_s / simulated_s * (limit - phase_time);
}

namespace {

class Reporter {
 public:
  Reporter(const SiloRunOptions& o) : options_(o), start_(Clock::now()), last_(start_) {}
  // A resumed run counts the wall time and grain steps of the processes before it.
  void carry_over(double wall_s, double particle_steps) {
    wall_before_ = wall_s;
    particle_steps_ = particle_steps;
  }
  void maybe(const dem::Engine& e, SiloPhase phase, double phase_time, double limit, double fraction,
             bool force = false) {
    if (!options_.progress) return;
    const auto now = Clock::now();
    if (!force && std::chrono::duration<double>(now - last_).count() < options_.progress_every_s)
      return;
    last_ = now;
    SiloProgress p;
    p.phase = phase;
    p.phase_time_s = phase_time;
    p.phase_limit_s = limit;
    p.particles = e.particle_count();
    p.discharged_fraction = fraction;
    p.mechanical_ratio = e.mechanical_ratio();
    const double wall = wall_before_ + std::chrono::duration<double>(now - start_).count();
    p.particle_steps_per_s = wall > 0 ? particle_steps_ / wall : 0.0;
    p.wall_time_s = wall;
    if (phase != phase_) {
      phase_ = phase;
      phase_start_ = now;
      phase_time_at_start_ = phase_time;  // > 0 when this process resumed mid-phase
    }
    const double phase_wall = std::chrono::duration<double>(now - phase_start_).count();
    if (phase != SiloPhase::kFill && phase != SiloPhase::kDone)
      p.eta_s = phase_eta_s(phase_wall, phase_time - phase_time_at_start_, phase_time, limit);
    options_.progress(p);
  }
  void count(const dem::Engine& e, std::int64_t steps) {
    particle_steps_ += static_cast<double>(e.particle_count()) * static_cast<double>(steps);
  }
  double wall_time() const {
    return wall_before_ + std::chrono::duration<double>(Clock::now() - start_).count();
  }
  double particle_steps() const { return particle_steps_; }

 private:
  const SiloRunOptions& options_;
  Clock::time_point start_, last_, phase_start_;
  SiloPhase phase_ = SiloPhase::kDone;
  double phase_time_at_start_ = 0.0;
  double particle_steps_ = 0.0;
  double wall_before_ = 0.0;
};

// Steps `e` for `seconds` of simulated time in chunks, counting throughput.
void advance_counted(dem::Engine& e, double seconds, Reporter& rep) {
  const std::int64_t before = e.step_index();
  e.advance(seconds);
  rep.count(e, e.step_index() - before);
}

// Radius expansion (thesis section 5; PFC manual): grains generated at radius/multiplier at
// random, then grown in stages m = ((1 - n) / (1 - n0))^(1/3) with gravity and friction off, each
// stage cycled until the overlaps relax.
dem::Engine fill_radius_expansion(const SiloScenario& s, const std::vector<dem::WallSpec>& walls,
                             SiloRunSummary& summary, Rng& rng, Reporter& rep) {
  const FillSpec& f = s.silo.fill;
  const double R = s.silo.geometry.radius_m;
  double scale = 1.0;
  auto radii = draw_radii(f, R, scale, rng);
  summary.radius_scale = scale;
  std::vector<double> start_radii(radii);
  for (auto& r : start_radii) r /= f.initial_multiplier;
  auto spheres = place_random_in_cylinder(R, s.silo.geometry.floor_z_m,
                                          s.silo.geometry.floor_z_m + f.height_m, start_radii, {},
                                          rng);
  if (spheres.size() < radii.size())
    throw io::InputError(fmt::format(
        "{}: only {} of {} grains fit into the fill region at radius / initial_multiplier; raise "
        "fill.initial_multiplier or fill.height, or lower fill.particles",
        s.name, spheres.size(), radii.size()));
  summary.particles_generated = spheres.size();

  // Frictionless, weightless copies of the materials for the expansion stages.
  dem::SystemSpec spec = phase_spec(s, walls);
  for (auto& m : spec.materials) m.friction = 0.0;
  spec.run.gravity = dem::Vec3::Zero();
  spec.run.local_damping = 0.7;
  spec.run.max_overlap_ratio = 0.5;
  const double growth_per_stage = 1.05;
  const int stages = static_cast<int>(std::ceil(std::log(f.initial_multiplier) /
                                                std::log(growth_per_stage)));
  double factor = 1.0;
  for (int k = 1; k <= std::max(stages, 1); ++k) {
    const double next = std::min(f.initial_multiplier, std::pow(growth_per_stage, k));
    const double m = next / factor;
    factor = next;
    for (auto& sp : spheres) sp.radius *= m;
    spec.particles = to_particles(spheres, f.material, 0);
    dem::Engine e(spec);
    // Cycle until the stage's overlaps have relaxed (or a generous cap of simulated time).
    for (int c = 0; c < 50; ++c) {
      advance_counted(e, 20 * e.time_step_s(), rep);
      if (e.max_overlap_ratio() < 0.01) break;
    }
    summary.fill_time_s += e.time_s();
    spheres = spheres_of(e);
    rep.maybe(e, SiloPhase::kFill, k, stages, 0.0);
  }
  // The stage factors multiply to initial_multiplier, so the radii are the drawn ones (to
  // rounding). The engine re-sorts particles, so take them from it, not from `radii`.
  dem::SystemSpec final_spec = phase_spec(s, walls);
  final_spec.particles = to_particles(spheres, f.material, 0);
  return dem::Engine(final_spec);
}

// Pluviation: grains rained from a slab at the top of the silo (or from a spout), a batch each
// time the previous batch has fallen out of the slab, until the count is reached.
dem::Engine fill_pluviation(const SiloScenario& s, const std::vector<dem::WallSpec>& walls,
                       SiloRunSummary& summary, Rng& rng, Reporter& rep) {
  const FillSpec& f = s.silo.fill;
  const auto& g = s.silo.geometry;
  double scale = 1.0;
  const auto radii = draw_radii(f, g.radius_m, scale, rng);
  const double rmax = f.radius_max_m;
  const double slab_top = g.floor_z_m + g.height_m - rmax;
  const double slab_bottom = slab_top - 6.0 * rmax;
  const double spout = f.spout_radius_m > 0.0 ? f.spout_radius_m : g.radius_m;
  const double rho = find_material(s.system, f.material).density;
  dem::SystemSpec spec = phase_spec(s, walls);
  // The engine starts empty, so its "auto" time step comes from a probe holding the lightest
  // and the largest grain this fill will create.
  if (!spec.run.time_step_s) {
    dem::SystemSpec probe = spec;
    const auto [lo, hi] = std::minmax_element(radii.begin(), radii.end());
    probe.particles = to_particles({{dem::Vec3(0, 0, 0.5 * g.height_m), *lo},
                                    {dem::Vec3(0, 0, 0.5 * g.height_m + 4 * rmax), *hi}},
                                   f.material, 0);
    spec.run.time_step_s = dem::Engine(probe).time_step_s();
  }
  // Built with the first batch: an engine needs grains to size its cells and skin.
  std::optional<dem::Engine> e;
  const double fall_speed = 1.0;  // initial downward speed of a batch [m/s]
  double batch_interval = (slab_top - slab_bottom) / fall_speed;
  if (f.rain_rate_kg_s > 0.0) {
    const double slab_mass = 0.25 * rho * std::numbers::pi * spout * spout * (slab_top - slab_bottom);
    batch_interval = std::max(batch_interval, slab_mass / f.rain_rate_kg_s);
  }
  // Radii still to place, in drawing order; a grain that finds no room waits for the next batch.
  std::vector<double> pending(radii.rbegin(), radii.rend());
  std::int64_t created = 0;
  int idle_batches = 0;
  const double slab_volume = std::numbers::pi * spout * spout * (slab_top - slab_bottom);
  while (!pending.empty()) {
    std::vector<PlacedSphere> in_slab;
    if (e) {
      for (const auto& sp : spheres_of(*e))
        if (sp.position.z() > slab_bottom - 2 * rmax) in_slab.push_back(sp);
    }
    // Aim at a quarter of the slab filled per batch: dense enough, and placement stays cheap.
    std::vector<double> batch;
    double vol = 0.0;
    while (!pending.empty() && vol < 0.25 * slab_volume) {
      batch.push_back(pending.back());
      pending.pop_back();
      vol += 4.0 / 3.0 * std::numbers::pi * std::pow(batch.back(), 3);
    }
    auto placed = place_random_in_cylinder(spout, slab_bottom, slab_top, batch, in_slab, rng, 50);
    // Unplaced radii go back (place_random_in_cylinder keeps the order of those it placed).
    std::vector<double> left;
    std::size_t k = 0;
    for (double r : batch) {
      if (k < placed.size() && placed[k].radius == r) ++k;
      else left.push_back(r);
    }
    pending.insert(pending.end(), left.rbegin(), left.rend());
    auto particles = to_particles(placed, f.material, created);
    created += static_cast<std::int64_t>(placed.size());
    for (auto& p : particles) p.velocity = dem::Vec3(0.0, 0.0, -fall_speed);
    if (particles.empty()) {
      if (++idle_batches > 1000 || !e)
        throw io::InputError(fmt::format(
            "{}: pluviation cannot place grains of radius up to {:.3g} m in the spout of radius "
            "{:.3g} m; widen fill.spout_radius",
            s.name, rmax, spout));
    } else {
      idle_batches = 0;
      if (!e) {
        spec.particles = particles;
        e.emplace(spec);
      } else {
        e->add_particles(particles);
      }
    }
    advance_counted(*e, batch_interval, rep);
    rep.maybe(*e, SiloPhase::kFill, static_cast<double>(created),
              static_cast<double>(radii.size()), 0.0);
  }
  if (!e)
    throw io::InputError(fmt::format("{}: pluviation placed no grain; check fill.spout_radius "
                                     "and the radii against the silo",
                                     s.name));
  summary.particles_generated = e->particle_count();
  summary.fill_time_s = e->time_s();
  return std::move(*e);
}

double bed_top(const dem::Engine& e) {
  const auto& ps = e.particles();
  double top = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    top = std::max(top, ps.position[i].z() + ps.radius[i]);
  return top;
}

// Bulk porosity under the bed's mean height. The top is taken per column of width about one
// grain diameter (a column holds a grain centre), coarse but enough for a summary line; the
// surface stage measures the bed properly.
double bed_porosity(const dem::Engine& e, double R) {
  const auto& ps = e.particles();
  double rmax = 0.0, solid = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    rmax = std::max(rmax, ps.radius[i]);
    solid += 4.0 / 3.0 * std::numbers::pi * std::pow(ps.radius[i], 3);
  }
  if (ps.size() == 0) return 0.0;
  const int n = std::max(1, static_cast<int>(R / rmax));
  std::vector<double> top(static_cast<std::size_t>(n * n), -1.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto& p = ps.position[i];
    const int ix = std::clamp(static_cast<int>((p.x() + R) / (2 * R) * n), 0, n - 1);
    const int iy = std::clamp(static_cast<int>((p.y() + R) / (2 * R) * n), 0, n - 1);
    auto& t = top[static_cast<std::size_t>(iy * n + ix)];
    t = std::max(t, p.z() + ps.radius[i]);
  }
  double sum = 0.0;
  int count = 0;
  for (double t : top)
    if (t >= 0.0) {
      sum += t;
      ++count;
    }
  const double bulk = std::numbers::pi * R * R * (count ? sum / count : 0.0);
  return bulk > 0 ? 1.0 - solid / bulk : 0.0;
}

// Grains resting on the rim may overhang the hole; only centres a radius inside it count.
bool material_over_gates(const dem::Engine& e, const io::SiloGeometry& g) {
  const auto& ps = e.particles();
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (const auto& gate : g.gates)
      if (gate_contains(gate, ps.position[i].x(), ps.position[i].y(), ps.radius[i])) return true;
  return false;
}

}  // namespace


namespace {

// One silo run, resumable: the fill makes the engine, then settle() and discharge() advance in
// chunks, and between chunks the engine and the driver state can go to a checkpoint.
class SiloDriver {
 public:
  SiloDriver(const SiloScenario& s, io::SnapshotWriter& w, const SiloRunOptions& o)
      : s_(s), writer_(w), options_(o), rep_(o), rng_(s.silo.fill.seed),
        walls_(silo_walls(s, s.silo.geometry.floor_z_m + s.silo.geometry.height_m +
                                 4.0 * s.silo.fill.radius_max_m)),
        last_checkpoint_(Clock::now()) {}

  SiloRunSummary run() {
    if (options_.resume) {
      resume(*options_.resume);
    } else {
      dem::Engine e = s_.silo.fill.method == FillSpec::Method::kPluviation
                     ? fill_pluviation(s_, walls_, st_.summary, rng_, rep_)
                     : fill_radius_expansion(s_, walls_, st_.summary, rng_, rep_);
      e_.emplace(std::move(e));
      st_.phase = SiloPhase::kSettle;
      st_.t_settle0 = e_->time_s();
      st_.step_settle0 = e_->step_index();
      st_.opened.assign(s_.silo.geometry.gates.size(), 0);
      if (checkpointing()) checkpoint();
    }
    if (options_.threads > 0) e_->set_threads(options_.threads);
    if (st_.phase == SiloPhase::kSettle) {
      try {
        settle();
      } catch (const io::RuntimeFailure&) {
        // Keep the settling history for the diagnosis, its times counted to the failure.
        for (auto h : st_.settle_history) {
          h.time_s -= e_->time_s();
          writer_.append_history(h);
        }
        writer_.flush();
        throw;
      }
      open_gates_clock();
    }
    discharge();
    return finish();
  }

 private:
  bool checkpointing() const {
    return !options_.checkpoint_path.empty() && options_.checkpoint_every_s > 0.0;
  }

  void checkpoint() {
    writer_.flush();  // the file then holds exactly what the checkpoint says it holds
    st_.rng = rng_.state();
    st_.wall_time_before_s = rep_.wall_time();
    st_.particle_steps = rep_.particle_steps();
    st_.frames_in_file = writer_.frame_count();
    st_.history_in_file = writer_.history_count();
    io::Checkpoint c;
    c.put("run.scenario_name", s_.name);
    c.put("run.scenario_text", s_.text);
    for (const auto& [key, text] : options_.checkpoint_texts) c.put(key, text);
    save_driver_state(st_, c);
    e_->save_state(c, "engine");
    io::write_checkpoint(options_.checkpoint_path, c);
    last_checkpoint_ = Clock::now();
  }

  void maybe_checkpoint() {
    if (checkpointing() && std::chrono::duration<double>(Clock::now() - last_checkpoint_).count() >=
                               options_.checkpoint_every_s)
      checkpoint();
  }

  void resume(const io::Checkpoint& c) {
    if (c.text("run.scenario_text") != s_.text)
      throw io::InputError(fmt::format(
          "{}: the checkpoint belongs to another scenario: its scenario \"{}\" differs from "
          "\"{}\" given to continue it; run the scenario afresh (without --resume), or resume "
          "with the scenario text the checkpoint holds",
          c.source, c.text("run.scenario_name"), s_.name));
    st_ = load_driver_state(c, s_.silo.geometry.gates.size());
    rng_.set_state(st_.rng);
    rep_.carry_over(st_.wall_time_before_s, st_.particle_steps);
    e_.emplace(dem::Engine::restore(phase_spec(s_, walls_), c, "engine"));
    writer_.truncate(st_.frames_in_file, st_.history_in_file);
  }

  // Settling with gravity and friction, PFC local damping on, until the mechanical ratio falls
  // below the threshold (thesis: 1e-3) or the kinetic energy per grain below its own.
  void settle() {
    dem::Engine& e = *e_;
    const SettleSpec& sp = s_.silo.settle;
    e.set_local_damping(sp.local_damping);
    const double chunk = std::max(0.01, 50 * e.time_step_s());
    bool settled = false;
    while (e.time_s() - st_.t_settle0 < sp.max_time_s) {
      advance_counted(e, chunk, rep_);
      st_.settle_history.push_back(e.history_sample());
      const double ke_per = e.energy().kinetic_j / std::max<std::size_t>(1, e.particle_count());
      const bool mr_ok = e.mechanical_ratio() <= sp.mechanical_ratio;
      const bool ke_ok = sp.kinetic_energy_per_particle_j > 0.0 &&
                         ke_per <= sp.kinetic_energy_per_particle_j;
      rep_.maybe(e, SiloPhase::kSettle, e.time_s() - st_.t_settle0, sp.max_time_s, 0.0);
      // Early in the fall the ratio is meaningless (no contacts yet): require some time first.
      if ((mr_ok || ke_ok) && e.time_s() - st_.t_settle0 > 0.2) {
        settled = true;
        break;
      }
      maybe_checkpoint();
    }
    SiloRunSummary& sum = st_.summary;
    sum.settled = settled;
    sum.settle_time_s = e.time_s() - st_.t_settle0;
    sum.settle_steps = e.step_index() - st_.step_settle0;
    sum.settled_mechanical_ratio = e.mechanical_ratio();
    sum.bed_height_m = bed_top(e);
    sum.bed_porosity = bed_porosity(e, s_.silo.geometry.radius_m);
    sum.initial_mass_kg = e.total_mass_kg();
  }

  // The gates' clock starts: settling samples go out on it (negative times), frame 0 is the bed.
  void open_gates_clock() {
    dem::Engine& e = *e_;
    e.set_local_damping(0.0);
    st_.phase = SiloPhase::kDischarge;
    st_.t_open = e.time_s();
    for (auto h : st_.settle_history) {
      h.time_s -= st_.t_open;
      writer_.append_history(h);
    }
    st_.settle_history.clear();
    st_.removed0 = e.removed_mass_kg();
    const DischargeSpec& ds = s_.silo.discharge;
    st_.next_every = ds.snapshot_every_s > 0 ? ds.snapshot_every_s : 1e300;
    frame(0.0);
  }

  double discharged() const { return e_->removed_mass_kg() - st_.removed0; }

  void frame(double t) {
    io::Frame fr = e_->frame();
    fr.time_s = t;
    fr.discharged_mass_kg = discharged();
    writer_.write_frame(fr);
    ++st_.summary.frames;
  }

  // Dynamics without local damping; gates open at their times; grains that fall below the floor
  // leave the silo. Snapshots by time, by interval and by discharged fraction.
  void discharge() {
    dem::Engine& e = *e_;
    const auto& g = s_.silo.geometry;
    const DischargeSpec& ds = s_.silo.discharge;
    SiloRunSummary& sum = st_.summary;
    const double exit_z = g.floor_z_m - 4.0 * s_.silo.fill.radius_max_m;
    const double sample_dt = std::max(0.01, 10 * e.time_step_s());
    end_ = DischargeEnd::kMaxTime;
    while (st_.t < ds.max_time_s) {
      for (std::size_t k = 0; k < g.gates.size(); ++k)
        if (!st_.opened[k] && st_.t >= g.gates[k].open_time_s) {
          e.set_hole_open(e.wall("floor"), g.gates[k].name, true);
          st_.opened[k] = 1;
        }
      const double before = discharged();
      advance_counted(e, sample_dt, rep_);
      const double t = st_.t = e.time_s() - st_.t_open;
      e.remove_particles_below(exit_z);
      const double out = discharged();
      if (out > before) st_.last_exit_t = t;
      const double fraction = sum.initial_mass_kg > 0 ? out / sum.initial_mass_kg : 0.0;
      // Flow rate from the middle of the discharge (20 % to 60 % gone), where Beverloo applies.
      if (st_.t20 < 0 && fraction >= 0.2) st_.t20 = t;
      if (st_.t60 < 0 && fraction >= 0.6) st_.t60 = t;
      io::HistorySample h = e.history_sample();
      h.time_s = t;
      h.mass_inside_kg = e.total_mass_kg();
      writer_.append_history(h);
      bool snap = false;
      while (st_.next_time < ds.snapshot_times_s.size() && t >= ds.snapshot_times_s[st_.next_time]) {
        ++st_.next_time;
        snap = true;
      }
      while (st_.next_fraction < ds.snapshot_mass_fractions.size() &&
             fraction >= ds.snapshot_mass_fractions[st_.next_fraction]) {
        ++st_.next_fraction;
        snap = true;
      }
      if (t >= st_.next_every) {
        snap = true;
        while (st_.next_every <= t) st_.next_every += ds.snapshot_every_s;
      }
      if (snap) frame(t);
      rep_.maybe(e, SiloPhase::kDischarge, t, ds.max_time_s, fraction);
      if (e.particle_count() == 0) {
        end_ = DischargeEnd::kEmptied;
        break;
      }
      if (fraction >= ds.stop_mass_fraction) {
        end_ = DischargeEnd::kStopFraction;
        break;
      }
      const bool all_open =
          std::all_of(st_.opened.begin(), st_.opened.end(), [](char b) { return b != 0; });
      if (all_open && t - st_.last_exit_t >= ds.jam_time_s) {
        end_ = material_over_gates(e, g) ? DischargeEnd::kJammed : DischargeEnd::kStalled;
        break;
      }
      maybe_checkpoint();
    }
  }

  SiloRunSummary finish() {
    dem::Engine& e = *e_;
    SiloRunSummary sum = st_.summary;
    const double t = st_.t;
    if (st_.summary.frames == 0 || e.time_s() - st_.t_open > 0) frame(t);
    sum.frames = st_.summary.frames;
    writer_.flush();
    sum.end = end_;
    sum.discharge_time_s = t;
    sum.discharged_mass_kg = discharged();
    if (st_.t20 >= 0 && st_.t60 > st_.t20)
      sum.mean_flow_rate_kg_s = 0.4 * sum.initial_mass_kg / (st_.t60 - st_.t20);
    else if (t > 0)
      sum.mean_flow_rate_kg_s = sum.discharged_mass_kg / t;
    sum.total_steps = e.step_index();
    sum.wall_time_s = rep_.wall_time();
    const DischargeSpec& ds = s_.silo.discharge;
    rep_.maybe(e, SiloPhase::kDone, t, ds.max_time_s,
               sum.initial_mass_kg > 0 ? sum.discharged_mass_kg / sum.initial_mass_kg : 0, true);
    const double left = sum.initial_mass_kg - sum.discharged_mass_kg;
    sum.message = fmt::format(
        "{}: {} after {:.3g} s; {:.4g} kg of {:.4g} kg discharged, {:.4g} kg left{}", s_.name,
        to_string(sum.end), t, sum.discharged_mass_kg, sum.initial_mass_kg, left,
        sum.end == DischargeEnd::kJammed ? " above the gate (arching: widen the gate)" : "");
    return sum;
  }

  const SiloScenario& s_;
  io::SnapshotWriter& writer_;
  const SiloRunOptions& options_;
  Reporter rep_;
  Rng rng_;
  std::vector<dem::WallSpec> walls_;
  std::optional<dem::Engine> e_;
  SiloDriverState st_;
  DischargeEnd end_ = DischargeEnd::kMaxTime;
  Clock::time_point last_checkpoint_;
};

}  // namespace

SiloRunSummary run_silo(const SiloScenario& s, io::SnapshotWriter& writer,
                        const SiloRunOptions& options) {
  return SiloDriver(s, writer, options).run();
}

}  // namespace silosense::scenario
