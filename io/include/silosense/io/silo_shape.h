#pragma once
// The shape of a silo's inside from io::SiloGeometry: the hopper's depth, the height of the
// bottom surface under a point, interior volumes below a height, and where a sensor hanging
// from the roof is mounted. Heights are above the floor (floor_z_m), the convention of every
// stage after the DEM.
#include "silosense/io/snapshot.h"

namespace silosense::io {

// Height of the hopper's transition to the cylinder above the outlet; 0 for a flat floor.
double hopper_depth_m(const SiloGeometry& silo);

// Height of the silo's bottom surface above (x, y): 0 on a flat floor and inside a hopper's
// outlet, the cone's height elsewhere under a hopper, hopper_depth_m() at the wall.
double bottom_height_at(const SiloGeometry& silo, double x_m, double y_m);

// Interior volume between the floor and the height h above it: the hopper's frustum part and
// the cylinder part (Cavalieri: an oblique frustum has a right one's volume).
double volume_below_m3(const SiloGeometry& silo, double h_m);

// The volume under the bottom surface inside the wall circle: the integral of bottom_height_at
// over the disc, pi R^2 H - V_hopper (0 for a flat floor). A height field that reads the bottom
// surface where no grain lies integrates to bed volume + this.
double bottom_solid_volume_m3(const SiloGeometry& silo);

// Height above the floor of a sensor mounted on the roof at (x, y): the lid, or on a conical
// roof height_m + (R - r) tan(roof_angle_deg), r the distance from the axis.
double mount_height_at(const SiloGeometry& silo, double x_m, double y_m);

}  // namespace silosense::io
