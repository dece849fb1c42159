#pragma once
// Presenting one discharge at several gate angles. A flat-bottom silo is symmetric about its
// axis, so a side discharge through a gate at azimuth phi, turned by alpha, is the same physics
// with the gate at phi + alpha. Rotating the surfaces of one run therefore gives the optimizer
// side discharge from every direction without simulating each (docs/optimize.md).
#include <span>
#include <vector>

#include "silosense/io/height_field.h"

namespace silosense::optimize {

// The field turned by angle_rad counter-clockwise about the axis, resampled on the same grid by
// bilinear interpolation (NaN-aware at the wall: only corners inside contribute). The reference
// volume is kept: rotation preserves it, and the resampled grid is only an approximation of the
// rotated surface. frame_name gains "@<deg>deg".
io::HeightField rotated_about_axis(const io::HeightField& field, double angle_rad);

// Every field at every angle (field-major order).
std::vector<io::HeightField> at_gate_angles(std::span<const io::HeightField> fields,
                                            std::span<const double> angles_rad);
// n angles evenly spaced over a full turn, starting at 0.
std::vector<double> even_angles(int n);

}  // namespace silosense::optimize
