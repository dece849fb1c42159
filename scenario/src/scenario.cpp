#include "silosense/scenario/scenario.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "run_limits.h"
#include "silosense/dem/engine.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/version.h"

namespace silosense::scenario {

using io::Range;

namespace {
dem::Vec3 to_vec(const io::Vec3& v) { return dem::Vec3(v[0], v[1], v[2]); }

constexpr double kMaxDensity = 1e5;       // kg/m3
constexpr double kMaxCoordinate = 1e6;    // m: positions and wall geometry
constexpr double kMaxSpeed = 1e4;         // m/s
constexpr double kMaxAngularSpeed = 1e7;  // rad/s

// A vector key whose components must stay within +-limit (a point a million kilometres away
// makes the cell grid and the domain meaningless).
std::optional<dem::Vec3> bounded_vec3(io::TableReader& t, std::string_view key, double limit,
                                      const char* unit) {
  auto v = t.vec3(key);
  if (!v) return std::nullopt;
  const dem::Vec3 out = to_vec(*v);
  if (out.cwiseAbs().maxCoeff() > limit) {
    t.problem(key, fmt::format("[{:g}, {:g}, {:g}] is out of range: each component must be in "
                               "[-{:g}, {:g}] {}",
                               out.x(), out.y(), out.z(), limit, limit, unit));
    return std::nullopt;
  }
  return out;
}
}  // namespace

dem::RunSettings read_run_settings(io::TableReader& root) {
  dem::RunSettings r;
  auto run = root.table("run");
  if (!run) return r;
  r.duration_s = run->number("duration_s", 0.0, Range::non_negative(), "s");
  if (auto dt = run->number_or_word("time_step_s", Range::positive(), {"auto"});
      dt && std::holds_alternative<double>(*dt))
    r.time_step_s = std::get<double>(*dt);
  r.time_step_safety =
      run->number("time_step_safety", r.time_step_safety, Range{0.0, 1.0, true, false});
  r.output_every_s = run->number("output_every_s", 0.0, Range::non_negative(), "s");
  if (auto g = run->vec3("gravity")) r.gravity = to_vec(*g);
  r.threads = static_cast<int>(run->integer("threads", 0, 0, 1024));
  r.contact_model = run->choice("contact_model", r.contact_model, dem::contact_model_names());
  r.model_options.normal_tension = run->boolean("normal_tension", false);
  r.local_damping = run->number("local_damping", 0.0, Range::half_open(0.0, 1.0));
  // A skin of many radii puts every grain in every other's list: memory and time grow as N^2.
  r.neighbor_skin_ratio =
      run->number("neighbor_skin_ratio", r.neighbor_skin_ratio, Range{0.0, 5.0, true, false});
  r.resort_every_rebuilds =
      static_cast<int>(run->integer("resort_every_rebuilds", r.resort_every_rebuilds, 0, 1 << 20));
  r.max_overlap_ratio =
      run->number("max_overlap_ratio", r.max_overlap_ratio, Range::open(0.0, 1.0));
  r.energy_growth_limit =
      run->number("energy_growth_limit", r.energy_growth_limit, Range::positive());
  r.guard_every_steps = static_cast<int>(run->integer("guard_every_steps", 100, 1, 1 << 30));
  r.max_particle_steps =
      run->number("max_particle_steps", r.max_particle_steps, Range::positive(), "particle-steps");
  if (auto lo = run->vec3("domain_min")) r.domain_min = to_vec(*lo);
  if (auto hi = run->vec3("domain_max")) r.domain_max = to_vec(*hi);
  run->finish();
  return r;
}

std::vector<dem::Material> read_materials(io::TableReader& root) {
  std::vector<dem::Material> out;
  for (auto& [name, t] : root.named_tables("material")) {
    dem::Material m;
    m.name = name;
    // The densest solid (osmium) is 22,600 kg/m3; far above, the masses overflow.
    m.density = t.number("density", 0.0, Range::closed(0.0, kMaxDensity), "kg/m3");
    m.kn = t.number("kn", 0.0, Range::positive_or_infinite(), "N/m");
    m.ks = t.number("ks", 0.0, Range::positive_or_infinite(), "N/m");
    m.friction = t.number("friction", 0.0, Range::non_negative());
    m.damping_normal = t.number("damping_normal", 0.0, Range::half_open(0.0, 1.0));
    m.damping_shear = t.number("damping_shear", 0.0, Range::half_open(0.0, 1.0));
    m.young_modulus = t.number("young_modulus", 0.0, Range::positive_or_infinite(), "Pa");
    m.poisson_ratio = t.number("poisson_ratio", 0.0, Range::half_open(-1.0, 0.5));
    m.restitution = t.number("restitution", 1.0, Range{0.0, 1.0, true, false});
    m.rolling_friction = t.number("rolling_friction", 0.0, Range::non_negative());
    m.rolling_damping = t.number("rolling_damping", 0.0, Range::half_open(0.0, 1.0));
    m.bond_normal_strength = t.number("bond_normal_strength", 0.0, Range::non_negative(), "N");
    m.bond_shear_strength = t.number("bond_shear_strength", 0.0, Range::non_negative(), "N");
    t.finish();
    out.push_back(m);
  }
  return out;
}

std::vector<dem::ParticleSpec> read_particles(io::TableReader& root) {
  std::vector<dem::ParticleSpec> out;
  for (auto& t : root.array_of_tables("particle")) {
    dem::ParticleSpec p;
    if (auto x = bounded_vec3(t, "position", kMaxCoordinate, "m"))
      p.position = *x;
    else if (!t.has("position"))
      t.problem("position", "missing; give [x, y, z] in metres");
    if (auto v = bounded_vec3(t, "velocity", kMaxSpeed, "m/s")) p.velocity = *v;
    if (auto w = bounded_vec3(t, "angular_velocity", kMaxAngularSpeed, "rad/s"))
      p.angular_velocity = *w;
    p.radius = t.required_number("radius", Range{0.0, kMaxCoordinate, true, false}, "m", 1.0);
    p.material = t.string("material", "");
    if (p.material.empty()) t.problem("material", "missing; name a [material.NAME] table");
    p.id = t.integer("id", -1, -1, std::numeric_limits<std::int64_t>::max());
    t.finish();
    out.push_back(p);
  }
  return out;
}

std::vector<dem::WallSpec> read_walls(io::TableReader& root) {
  std::vector<dem::WallSpec> out;
  for (auto& t : root.array_of_tables("wall")) {
    dem::WallSpec w;
    w.name = t.string("name", "");
    w.material = t.string("material", "");
    if (w.material.empty()) t.problem("material", "missing; name a [material.NAME] table");
    w.remove_at_s = t.optional_number("remove_at_s", Range::non_negative(), "s");
    const auto type = t.choice("type", "plane", {"plane", "polygon", "cylinder"});
    if (type == "plane") {
      dem::PlaneWall g;
      if (auto p = bounded_vec3(t, "point", kMaxCoordinate, "m")) g.point = *p;
      if (auto n = t.vec3("normal")) g.normal = to_vec(*n);
      w.geometry = g;
    } else if (type == "polygon") {
      dem::PolygonWall g;
      if (auto v = t.vec3_list("vertices")) {
        for (const auto& p : *v) g.vertices.push_back(to_vec(p));
        for (const auto& p : g.vertices)
          if (p.cwiseAbs().maxCoeff() > kMaxCoordinate) {
            t.problem("vertices", fmt::format("a vertex lies beyond {:g} m of the origin; bring "
                                              "it within [-{:g}, {:g}] m",
                                              kMaxCoordinate, kMaxCoordinate, kMaxCoordinate));
            break;
          }
      } else if (!t.has("vertices"))
        t.problem("vertices", "missing; give [[x, y, z], ...] of a planar convex polygon");
      w.geometry = g;
    } else {
      dem::CylinderWall g;
      const Range coordinate = Range::closed(-kMaxCoordinate, kMaxCoordinate);
      g.center_x = t.number("center_x", 0.0, coordinate, "m");
      g.center_y = t.number("center_y", 0.0, coordinate, "m");
      g.radius = t.required_number("radius", Range{0.0, kMaxCoordinate, true, false}, "m", 1.0);
      g.z_min = t.required_number("z_min", coordinate, "m");
      g.z_max = t.required_number("z_max", coordinate, "m", 1.0);
      w.geometry = g;
    }
    t.finish();
    out.push_back(std::move(w));
  }
  return out;
}

Scenario parse_scenario(const std::string& text, const std::string& path) {
  const auto doc = io::parse_toml_text(text, path);
  io::Problems problems;
  io::TableReader root(doc.root, doc.path, "", problems);
  Scenario s;
  s.text = doc.text;
  s.name = root.string("name", "scenario");
  s.system.run = read_run_settings(root);
  s.system.materials = read_materials(root);
  s.system.particles = read_particles(root);
  s.system.walls = read_walls(root);
  root.finish();
  if (s.system.particles.empty() && problems.empty())
    problems.add(
        fmt::format("{}: no [[particle]] given; a generic scenario lists its particles "
                    "(a silo scenario has a [silo] table instead)",
                    path));
  if (!root.has("run") && problems.empty())
    problems.add(fmt::format("{}: missing table [run] with duration_s", path));
  problems.throw_if_any();
  // Material references, ranges per model and the time step are checked by the engine; build
  // one now so that a bad scenario fails before any file is written.
  const dem::Engine check(s.system);
  // Bounded running time and output: the steps the run takes and the frames it writes.
  const double n = static_cast<double>(s.system.particles.size());
  const double steps = s.system.run.duration_s / check.time_step_s();
  check_particle_memory(problems, n, fmt::format("the {} [[particle]] entries", n));
  check_run_cost(problems, n, steps, check.time_step_s(), s.system.run.max_particle_steps,
                 fmt::format("run.duration_s = {:g} s", s.system.run.duration_s),
                 "run.time_step_s, or for \"auto\" the stable step of the materials' kn / "
                 "young_modulus, density and the smallest particle radius");
  const double every = s.system.run.output_every_s;
  if (every > 0.0 && std::min(steps, s.system.run.duration_s / every) > kMaxFrames)
    problems.add(fmt::format(
        "{}: run.output_every_s = {:g} s writes {:.3g} frames over run.duration_s = {:g} s, "
        "above {:g}; raise run.output_every_s",
        path, every, std::min(steps, s.system.run.duration_s / every), s.system.run.duration_s,
        kMaxFrames));
  problems.throw_if_any();
  return s;
}

io::RunInfo scenario_run_info(const Scenario& s) {
  io::RunInfo info;
  info.scenario_name = s.name;
  info.scenario_text = s.text;
  info.tool_version = io::version_string();
  for (const auto& m : s.system.materials) info.materials.push_back(m.record());
  return info;
}

ScenarioRunSummary run_scenario(const Scenario& s, io::SnapshotWriter& writer, int threads,
                                const std::function<void(double)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  dem::Engine e(s.system);
  if (threads > 0) e.set_threads(threads);
  ScenarioRunSummary out;
  out.time_step_s = e.time_step_s();
  out.critical_time_step_s = e.critical_time_step_s();
  const double duration = s.system.run.duration_s;
  const auto total = static_cast<std::int64_t>(std::llround(duration / e.time_step_s()));
  const double every = s.system.run.output_every_s;
  const std::int64_t frame_every =
      every > 0 ? std::max<std::int64_t>(1, std::llround(every / e.time_step_s())) : 0;
  const std::int64_t sample_every = std::max<std::int64_t>(1, total / 100);
  writer.append_history(e.history_sample());
  writer.write_frame(e.frame());
  ++out.frames;
  auto last_report = start;
  // Steps run in stretches up to the next sample, frame or progress check (Engine::run_steps:
  // the same bits as one at a time, with a pass fewer per step).
  for (std::int64_t k = 0; k < total;) {
    std::int64_t next = std::min(total, (k / sample_every + 1) * sample_every);
    if (frame_every > 0) next = std::min(next, (k / frame_every + 1) * frame_every);
    if (progress) next = std::min(next, (k / 1024 + 1) * 1024);
    e.run_steps(next - k);
    k = next;
    if (k % sample_every == 0) writer.append_history(e.history_sample());
    if ((frame_every > 0 && k % frame_every == 0) || k == total) {
      writer.write_frame(e.frame());
      ++out.frames;
    }
    if (progress && (k & 1023) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_report).count() > 1.0) {
        last_report = now;
        progress(static_cast<double>(k) / static_cast<double>(total));
      }
    }
  }
  writer.flush();
  out.steps = e.step_index();
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace silosense::scenario
