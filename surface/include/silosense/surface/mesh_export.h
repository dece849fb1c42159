#pragma once
// A TIN as a binary PLY mesh for ParaView, CloudCompare or MeshLab: vertices in the silo frame
// (z = floor_z_m + height) with the height as a vertex property, triangles counter-clockwise.
#include <string>

#include "silosense/surface/tin_volume.h"

namespace silosense::surface {

// Throws io::RuntimeFailure when the file cannot be written.
void write_ply(const std::string& path, const TinMesh& mesh, double floor_z_m = 0.0);

}  // namespace silosense::surface
