#pragma once
// Generation of grains for filling a silo: random sequential addition of non-overlapping spheres
// in a vertical cylinder (the start of PFC's radius expansion, and each batch of pluviation).
#include <cstddef>
#include <vector>

#include "random.h"
#include "silosense/dem/types.h"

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

}  // namespace silosense::scenario
