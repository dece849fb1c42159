#pragma once
// The silo's walls as triangle meshes for viewing (the XDMF sidecars, docs/formats.md): the
// cylinder, the floor with a hole cut at each gate, and one cover per gate that is shown until
// the gate opens. Meshed from io::SiloGeometry alone, in the silo frame (axis at x = y = 0).
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "silosense/io/snapshot.h"

namespace silosense::io {

struct WallMesh {
  std::string name;  // "wall", "hopper", "roof", "floor", "gate_<gate name>"
  std::vector<Vec3> points;
  std::vector<std::array<std::int64_t, 3>> triangles;  // indices into points, counter-clockwise
  // Hidden from this time on (frame time, from the gates' opening); a gate cover hides when its
  // gate opens, every other piece is always shown.
  double hidden_from_s = std::numeric_limits<double>::infinity();
};

// The pieces in drawing order: "wall" (the cylinder from the floor, or a hopper's transition, to
// the silo's height), "hopper" (from the outlet circle to the wall's foot, oblique for an
// eccentric outlet) and "roof" (eaves to apex) when the silo has them, "floor" (the disk less
// the gates' openings; under a hopper the outlet's plane only, so nothing once the outlet is
// cut), then "gate_NAME" per gate (the opening, closed).
// `segments` is the number of sides of the polygon standing for the circle of the wall (and of
// a circular gate).
std::vector<WallMesh> silo_wall_meshes(const SiloGeometry& silo, int segments = 96);

// A truncated cone (a cylinder when the radii are equal) around the vertical axis through
// (center_x, center_y), from z0 with radius r0 to z1 with radius r1, as `segments` quads split
// into triangles; for the pieces a silo geometry adds (the wall, a hopper, a roof).
WallMesh frustum_mesh(const std::string& name, double center_x, double center_y, double z0,
                      double r0, double z1, double r1, int segments);

}  // namespace silosense::io
