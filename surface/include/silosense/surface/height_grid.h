#pragma once
// Height fields on the regular grid of io::HeightField: node (i, j) at multiples of the spacing
// from the silo axis, so the axis is a node; NaN outside the wall circle.
#include <cstddef>
#include <functional>

#include "silosense/io/height_field.h"

namespace silosense::surface {

class ParticleBed;

// Height above the floor at (x, y) in the silo frame.
using HeightFunction = std::function<double(double x_m, double y_m)>;

struct GridOptions {
  double spacing_m = 0.0;  // > 0: used as is
  // else: this fraction of the smallest particle radius. At 1/4 the TIN is within 0.15 % of the
  // envelope integral on a disordered bed (0.3 % at 1/2: linear facets cut the grain caps).
  double spacing_fraction = 0.25;
};

// The grid spacing the options give for this bed (InputError when non-positive or when the grid
// would exceed 4096 x 4096 nodes).
double grid_spacing(const ParticleBed& bed, const GridOptions& options);

// A grid over the disc of radius silo_radius_m with every inside node set to h(x, y).
io::HeightField sample_height_field(double silo_radius_m, double spacing_m,
                                    const HeightFunction& h);

// The exact first hit of a vertical ray on the spheres at every node inside the wall.
io::HeightField make_height_field(const ParticleBed& bed, const GridOptions& options = {});

struct HeightStats {
  double min_m = 0.0;
  double max_m = 0.0;
  double mean_m = 0.0;
  double std_m = 0.0;
  std::size_t nodes = 0;  // nodes inside the wall
};
HeightStats height_stats(const io::HeightField& field);

// Height at (x, y) by bilinear interpolation over the valid corner nodes; the nearest valid node
// within two spacings when no corner is valid; NaN farther out.
double interpolate(const io::HeightField& field, double x_m, double y_m);

// Gaussian smoothing of scale sigma_m, as diffusion with no flux through the wall, so the sum of
// the node heights is conserved. The reference volume is left for the caller.
io::HeightField smooth(const io::HeightField& field, double sigma_m);

}  // namespace silosense::surface
