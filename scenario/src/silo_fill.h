#pragma once
// Filling a silo: random sequential addition of non-overlapping spheres in a vertical cylinder
// (the start of PFC's radius expansion, and each batch of pluviation), and the two fill methods
// (fill_radius_expansion.cpp, fill_pluviation.cpp), each returning the engine holding the bed.
#include <cstddef>
#include <vector>

#include "random.h"
#include "silo_progress.h"
#include "silosense/dem/engine.h"
#include "silosense/dem/types.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::scenario {

struct PlacedSphere {
  dem::Vec3 position;
  double radius;
};

// Mean volume of a sphere whose radius is uniform in [a, b]: (4/3) pi E[r^3],
// E[r^3] = (b^4 - a^4) / (4 (b - a)).
double mean_sphere_volume(double radius_min, double radius_max);

// Number of grains with radii uniform in [rmin, rmax] that fill a cylinder of radius R and
// height h at porosity n: (1 - n) pi R^2 h / mean volume.
std::size_t grains_for_fill(double R, double h, double porosity, double rmin, double rmax);

// Places `radii.size()` spheres at random in the cylinder x^2 + y^2 <= (R - r)^2,
// z in [z_min + r, z_max - r], none overlapping each other nor `existing`. Tries up to
// `attempts_per_sphere` positions per sphere; returns those placed (fewer when it ran out).
std::vector<PlacedSphere> place_random_in_cylinder(double R, double z_min, double z_max,
                                                   const std::vector<double>& radii,
                                                   const std::vector<PlacedSphere>& existing,
                                                   Rng& rng, int attempts_per_sphere = 200);

// The cylinder of radius R around (center_x, center_y), cut by the silo wall of radius
// `wall_radius` around the axis: a sphere lies inside both. With the centre on the axis and
// R <= wall_radius this draws exactly as place_random_in_cylinder (an off-centre spout).
std::vector<PlacedSphere> place_random_in_cylinder_at(double R, double center_x, double center_y,
                                                      double wall_radius, double z_min,
                                                      double z_max,
                                                      const std::vector<double>& radii,
                                                      const std::vector<PlacedSphere>& existing,
                                                      Rng& rng, int attempts_per_sphere = 200);

// The material called `name`; io::InputError when the scenario does not define it.
const dem::Material& find_material(const dem::SystemSpec& spec, const std::string& name);

// Final radii uniform in [rmin, rmax]; with a given count, scaled (ratio kept) so that the
// grains fill the region at the target porosity: PFC's radius expansion sets sizes this way.
// The count (fill.particles = 0) fills the silo's volume below fill.height, hopper included.
std::vector<double> draw_radii(const FillSpec& f, const io::SiloGeometry& g, double& scale,
                               Rng& rng);
// grains_for_fill for the silo's volume below h: a hopper's frustum and the cylinder above it.
std::size_t grains_for_fill(const io::SiloGeometry& g, double h, double porosity, double rmin,
                            double rmax);

// The scenario's materials and run settings with `walls`, and no particles yet.
dem::SystemSpec phase_spec(const SiloScenario& s, const std::vector<dem::WallSpec>& walls);

// Spheres as particles of `material`, ids from `first_id` on.
std::vector<dem::ParticleSpec> to_particles(const std::vector<PlacedSphere>& spheres,
                                            const std::string& material, std::int64_t first_id);

// The engine's grains as spheres, in its store order.
std::vector<PlacedSphere> spheres_of(const dem::Engine& e);

// Radius expansion (thesis section 5): grains generated small at random, grown in stages with
// gravity and friction off. Sets summary.radius_scale, particles_generated and fill_time_s.
dem::Engine fill_radius_expansion(const SiloScenario& s, const std::vector<dem::WallSpec>& walls,
                                  SiloRunSummary& summary, Rng& rng, Reporter& rep);

// Pluviation: grains rained in batches from a slab at the top of the silo or from a spout.
// With fill.frame_interval_s > 0, `frames` receives a frame (stage "fill", time on the engine's
// clock) at the first batch's end after each interval, and one at the fill's end.
dem::Engine fill_pluviation(const SiloScenario& s, const std::vector<dem::WallSpec>& walls,
                            SiloRunSummary& summary, Rng& rng, Reporter& rep,
                            std::vector<io::Frame>* frames = nullptr);

}  // namespace silosense::scenario
