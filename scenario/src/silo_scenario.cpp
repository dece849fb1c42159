#include <fmt/core.h>

#include <cmath>
#include <numbers>

#include "run_limits.h"
#include "silo_fill.h"
#include "silosense/io/silo_shape.h"
#include "silosense/scenario/scenario.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::scenario {
namespace {

// Runaway guards of a silo run, before anything is allocated: the grain count (given, or
// derived in floating point so that no integer overflows), the memory it needs, the time step
// its materials give and the work of fill, settle and discharge at that step.
void check_silo_limits(const SiloScenario& s, const std::string& path) {
  io::Problems problems;
  const FillSpec& f = s.silo.fill;
  const double R = s.silo.geometry.radius_m;
  const double solid = s.silo.geometry.hopper
                           ? (1.0 - f.porosity) * io::volume_below_m3(s.silo.geometry, f.height_m)
                           : (1.0 - f.porosity) * std::numbers::pi * R * R * f.height_m;
  const double mean_volume = mean_sphere_volume(f.radius_min_m, f.radius_max_m);
  const bool given = f.particles > 0;
  const double n = given ? static_cast<double>(f.particles) : solid / mean_volume;
  const std::string count_keys =
      given ? std::string("fill.particles")
            : std::string(
                  "fill.particles = 0 (auto) with fill.radius_min / fill.radius_max, "
                  "fill.height, fill.porosity and silo.diameter");
  if (!given && !(n <= kMaxGrains)) {
    problems.add(fmt::format(
        "{}: the fill would need {:.4g} grains ({}), above the limit of {:.0f}; raise "
        "fill.radius_min / fill.radius_max, lower fill.height or silo.diameter, or give "
        "fill.particles",
        path, n, count_keys, kMaxGrains));
    problems.throw_if_any();
  }
  check_particle_memory(problems, n, fmt::format("{}: {}", path, count_keys));
  problems.throw_if_any();

  // A fixed count in a radius expansion rescales the radii to the porosity (draw_radii).
  double scale = 1.0;
  if (given && f.method == FillSpec::Method::kRadiusExpansion)
    scale = std::cbrt(solid / (n * mean_volume));
  const double dt = probe_time_step(
      s.system, f.material, s.silo.wall_material, scale * f.radius_min_m, scale * f.radius_max_m,
      fmt::format("{}: the grains of fill.material = \"{}\" against silo.wall_material = \"{}\"",
                  path, f.material, s.silo.wall_material));
  // Fill: a radius expansion cycles at most 50 x 20 steps per growth stage of 5 %; a
  // pluviation rains the whole mass at fill.rain_rate_kg_s.
  double fill_steps = 0.0;
  if (f.method == FillSpec::Method::kRadiusExpansion) {
    fill_steps = 1000.0 * std::max(1.0, std::ceil(std::log(f.initial_multiplier) / std::log(1.05)));
  } else if (f.rain_rate_kg_s > 0.0) {
    double density = 0.0;
    for (const auto& m : s.system.materials)
      if (m.name == f.material) density = m.density;
    fill_steps = density * n * mean_volume * scale * scale * scale / f.rain_rate_kg_s / dt;
  }
  const double simulated = s.silo.settle.max_time_s + s.silo.discharge.max_time_s;
  check_run_cost(
      problems, n, fill_steps + simulated / dt, dt, s.system.run.max_particle_steps,
      fmt::format("{}: the fill{}, settle.max_time_s + discharge.max_time_s = {:g} s", path,
                  f.method == FillSpec::Method::kPluviation && f.rain_rate_kg_s > 0.0
                      ? fmt::format(" at fill.rain_rate_kg_s = {:g}", f.rain_rate_kg_s)
                      : std::string(),
                  simulated),
      fmt::format("run.time_step_s, or for \"auto\" material.{}.kn / ks / young_modulus and "
                  "density and fill.radius_min",
                  f.material));
  const double every = s.silo.discharge.snapshot_every_s;
  if (every > 0.0 && s.silo.discharge.max_time_s / every > kMaxFrames)
    problems.add(fmt::format(
        "{}: discharge.snapshot_every_s = {:g} s writes {:.3g} frames over "
        "discharge.max_time_s = {:g} s, above {:g}; raise discharge.snapshot_every_s",
        path, every, s.silo.discharge.max_time_s / every, s.silo.discharge.max_time_s, kMaxFrames));
  problems.throw_if_any();
}

}  // namespace

SiloScenario parse_silo_scenario(const std::string& text, const std::string& path) {
  const auto doc = io::parse_toml_text(text, path);
  io::Problems problems;
  io::TableReader root(doc.root, doc.path, "", problems);
  SiloScenario s;
  s.text = doc.text;
  s.name = root.string("name", "silo");
  s.system.run = read_run_settings(root);
  s.system.materials = read_materials(root);
  std::vector<std::string> names;
  for (const auto& m : s.system.materials) names.push_back(m.name);
  s.silo = parse_silo_spec(root, names);
  root.finish();
  problems.throw_if_any();
  check_silo_limits(s, path);
  return s;
}

}  // namespace silosense::scenario
