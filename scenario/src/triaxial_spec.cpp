// [triaxial] scenario tables: the sample (thesis section 6.8.2) and the servo and loading path.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "run_limits.h"
#include "silo_fill.h"
#include "silosense/scenario/scenario.h"
#include "silosense/scenario/triaxial.h"

namespace silosense::scenario {

using io::Range;

namespace {

void check_material_name(io::TableReader& t, const char* key, const std::string& name,
                         const std::vector<dem::Material>& materials) {
  if (name.empty()) {
    t.problem(key, "missing; name a [material.NAME] table");
    return;
  }
  for (const auto& m : materials)
    if (m.name == name) return;
  std::vector<std::string> names;
  for (const auto& m : materials) names.push_back(m.name);
  t.problem(key,
            fmt::format("material \"{}\" is not defined; define [material.{}] or use one of: {}",
                        name, name, fmt::join(names, ", ")));
}

// Runaway guards before the sample is built: the grain count against memory, the time step
// of the materials and the simulated time of consolidation and loading at that step.
void check_triaxial_limits(const TriaxialScenario& s, const std::string& path) {
  io::Problems problems;
  const TriaxialSampleSpec& m = s.sample;
  const double R = 0.5 * m.diameter_m;
  const double solid = (1.0 - m.porosity) * std::numbers::pi * R * R * m.height_m;
  const double mean_volume = mean_sphere_volume(m.radius_min_m, m.radius_max_m);
  const bool given = m.particles > 0;
  const double n = given ? static_cast<double>(m.particles) : solid / mean_volume;
  const std::string count_keys =
      given ? std::string("triaxial.particles")
            : std::string(
                  "triaxial.particles = 0 (auto) with triaxial.radius_min / "
                  "radius_max, height, diameter and porosity");
  if (!given && !(n <= kMaxGrains))
    problems.add(
        fmt::format("{}: the sample would need {:.4g} grains ({}), above the limit of "
                    "{:.0f}; raise triaxial.radius_min / radius_max or shrink the sample",
                    path, n, count_keys, kMaxGrains));
  else
    check_particle_memory(problems, n, fmt::format("{}: {}", path, count_keys));
  problems.throw_if_any();
  const double scale = given ? std::cbrt(solid / (n * mean_volume)) : 1.0;
  const double dt = probe_time_step(
      s.system, m.material, m.wall_material, scale * m.radius_min_m, scale * m.radius_max_m,
      fmt::format("{}: the grains of triaxial.material = \"{}\" against "
                  "triaxial.wall_material = \"{}\"",
                  path, m.material, m.wall_material));
  const TriaxialLoading& l = s.loading;
  double strain = 0.0, at = 0.0;
  for (double target : l.strain_path) {
    strain += std::abs(target - at);
    at = target;
  }
  const double simulated = l.consolidation_max_time_s + strain / l.strain_rate_per_s;
  check_run_cost(problems, n, simulated / dt, dt, s.system.run.max_particle_steps,
                 fmt::format("{}: triaxial.consolidation_max_time = {:g} s and the strain path "
                             "at triaxial.strain_rate = {:g} /s, {:g} s",
                             path, l.consolidation_max_time_s, l.strain_rate_per_s, simulated),
                 fmt::format("run.time_step_s, or for \"auto\" material.{}.kn / ks and density "
                             "and triaxial.radius_min",
                             m.material));
  problems.throw_if_any();
}

}  // namespace

TriaxialScenario parse_triaxial_scenario(const std::string& text, const std::string& path) {
  const auto doc = io::parse_toml_text(text, path);
  io::Problems problems;
  io::TableReader root(doc.root, doc.path, "", problems);
  TriaxialScenario s;
  s.text = doc.text;
  s.name = root.string("name", "triaxial");
  s.system.run = read_run_settings(root);
  s.system.materials = read_materials(root);
  if (s.system.run.contact_model.rfind("linear_pfc", 0) != 0)
    root.problem("run", fmt::format("run.contact_model = \"{}\": the triaxial servo needs a "
                                    "constant contact stiffness; use linear_pfc, "
                                    "linear_pfc+rolling_epsd or linear_pfc+bond",
                                    s.system.run.contact_model));
  auto t = root.table("triaxial");
  if (!t) {
    root.problem("triaxial", "missing table [triaxial] (material, wall_material, sample size)");
  } else {
    TriaxialSampleSpec& m = s.sample;
    TriaxialLoading& l = s.loading;
    m.material = t->string("material", "");
    check_material_name(*t, "material", m.material, s.system.materials);
    m.wall_material = t->string("wall_material", "");
    check_material_name(*t, "wall_material", m.wall_material, s.system.materials);
    m.height_m = t->number("height", m.height_m, Range::positive(), "m");
    m.diameter_m = t->number("diameter", m.diameter_m, Range::positive(), "m");
    m.particles = t->integer("particles", m.particles, 0, 50'000'000);
    m.radius_min_m = t->number("radius_min", m.radius_min_m, Range::positive(), "m");
    m.radius_max_m = t->number("radius_max", m.radius_max_m, Range::positive(), "m");
    if (m.radius_min_m > m.radius_max_m)
      t->problem("radius_min", fmt::format("radius_min {:g} m exceeds radius_max {:g} m",
                                           m.radius_min_m, m.radius_max_m));
    if (2.0 * m.radius_max_m * 4.0 > std::min(m.height_m, m.diameter_m))
      t->problem("radius_max",
                 fmt::format("radius_max {:g} m: the sample ({:g} m x {:g} m) must be "
                             "at least 4 grain diameters across; shrink the grains",
                             m.radius_max_m, m.diameter_m, m.height_m));
    m.porosity = t->number("porosity", m.porosity, Range::open(0.26, 0.95));
    m.initial_multiplier =
        t->number("initial_multiplier", m.initial_multiplier, Range::closed(1.0, 4.0));
    m.seed = static_cast<std::uint64_t>(t->integer("seed", 1, 0, INT64_MAX));
    l.confining_stress_pa =
        t->number("confining_stress", l.confining_stress_pa, Range::positive(), "Pa");
    l.stress_tolerance = t->number("stress_tolerance", l.stress_tolerance, Range::open(0.0, 1.0));
    l.servo_gain = t->number("servo_gain", l.servo_gain, Range{0.0, 1.0, true, false});
    l.servo_max_speed_m_s =
        t->number("servo_max_speed", l.servo_max_speed_m_s, Range::positive(), "m/s");
    l.local_damping = t->number("local_damping", l.local_damping, Range::half_open(0.0, 1.0));
    l.consolidation_max_time_s =
        t->number("consolidation_max_time", l.consolidation_max_time_s, Range::positive(), "s");
    l.strain_rate_per_s = t->number("strain_rate", l.strain_rate_per_s, Range::positive(), "1/s");
    if (auto path_values = t->numbers("strain_path", Range::open(-0.5, 0.5))) {
      l.strain_path = *path_values;
      if (l.strain_path.empty())
        t->problem("strain_path",
                   "is empty; give axial strain turning points, e.g. [0.004, 0.002, 0.006]");
      double prev = 0.0;
      for (std::size_t k = 0; k < l.strain_path.size(); ++k) {
        if (l.strain_path[k] == prev)
          t->problem("strain_path",
                     fmt::format("entry {} ({:g}) equals {}; each turning point must differ from "
                                 "the one before",
                                 k, l.strain_path[k],
                                 k == 0 ? "the consolidated state's 0" : "the previous entry"));
        prev = l.strain_path[k];
      }
    }
    if (auto w = t->numbers("loading_fit_window", Range::open(0.0, 0.5))) {
      if (w->size() != 2 || !((*w)[0] < (*w)[1]))
        t->problem("loading_fit_window",
                   "needs two increasing axial strains [from, to], e.g. [0.0006, 0.0016]");
      else {
        l.loading_fit_from = (*w)[0];
        l.loading_fit_to = (*w)[1];
      }
    }
    l.consolidation_friction = t->optional_number("consolidation_friction", Range::non_negative());
    l.record_every_steps =
        static_cast<int>(t->integer("record_every_steps", l.record_every_steps, 1, 1 << 30));
    t->finish();
  }
  root.finish();
  problems.throw_if_any();
  check_triaxial_limits(s, path);
  return s;
}

}  // namespace silosense::scenario
