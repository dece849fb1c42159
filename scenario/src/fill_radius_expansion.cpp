#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "silo_fill.h"
#include "silosense/io/errors.h"

namespace silosense::scenario {

// Radius expansion (thesis section 5; PFC manual): grains generated at radius/multiplier at
// random, then grown in stages m = ((1 - n) / (1 - n0))^(1/3) with gravity and friction off, each
// stage cycled until the overlaps relax.
dem::Engine fill_radius_expansion(const SiloScenario& s, const std::vector<dem::WallSpec>& walls,
                                  SiloRunSummary& summary, Rng& rng, Reporter& rep) {
  const FillSpec& f = s.silo.fill;
  const double R = s.silo.geometry.radius_m;
  double scale = 1.0;
  auto radii = draw_radii(f, s.silo.geometry, scale, rng);
  summary.radius_scale = scale;
  std::vector<double> start_radii(radii);
  for (auto& r : start_radii) r /= f.initial_multiplier;
  auto spheres = place_random_in_cylinder(
      R, s.silo.geometry.floor_z_m, s.silo.geometry.floor_z_m + f.height_m, start_radii, {}, rng);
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
  const int stages =
      static_cast<int>(std::ceil(std::log(f.initial_multiplier) / std::log(growth_per_stage)));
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

}  // namespace silosense::scenario
