#pragma once
// What a calibration measures on a silo snapshot: the level a lid sensor reads at a point and
// the angle of repose of the bed's surface.
#include "silosense/io/snapshot.h"

namespace silosense::calibrate {

// Height above `floor_z` at which a horizontal disc of radius `footprint` centred over (x, y)
// comes to rest on the spheres (a plumb-bob; 0: a thin vertical laser ray): the largest
// z + sqrt(r^2 - max(0, d - footprint)^2) over spheres whose centre lies at horizontal distance
// d < r + footprint. An empty column reads 0.
double surface_level(const io::Frame& frame, double x, double y, double footprint, double floor_z);

// Angle of repose [deg] of an axisymmetric bed in a silo of radius R: the tops of the grains are
// binned on a polar grid (rings one largest-grain diameter wide between 0.1 R and 0.9 R, 16
// sectors), the highest top per bin is taken as the surface there, and a straight line h(r) is
// fitted through them; the angle is atan(|slope|). Cone-up (pluviation) or crater (centre
// discharge) alike. Returns 0 when fewer than three rings hold grains.
double repose_angle_deg(const io::Frame& frame, double silo_radius, double floor_z);

}  // namespace silosense::calibrate
