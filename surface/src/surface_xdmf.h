#pragma once
// The XDMF sidecar of a surface file (SURFACES.xmf beside SURFACES.h5), which ParaView opens:
// per frame the height grid with the height as a point array, and the silo's walls.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "silosense/io/snapshot.h"

namespace silosense::surface {

struct SurfaceXdmfFrame {
  std::string name;  // "000042", the group under /frames
  double time_s = 0.0;
  std::string stage;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double spacing_m = 0.0;
  std::size_t nx = 0;
  std::size_t ny = 0;
};

// SURFACES.h5 -> SURFACES.xmf.
std::string surface_xdmf_path_for(const std::string& h5_path);

// A temporal collection of the frames: each a spatial collection of the grid (a flat 3D
// co-rectilinear mesh of one layer at the floor, nodes where the height field's nodes are,
// point array "height_m" from /frames/NNNNNN/height_m: NaN outside the wall) and, given the
// silo, the wall meshes of io::silo_wall_meshes. Atomic; io::RuntimeFailure when it cannot.
void write_surface_xdmf(const std::string& xmf_path, const std::string& h5_path,
                        const std::vector<SurfaceXdmfFrame>& frames,
                        const std::optional<io::SiloGeometry>& silo);

}  // namespace silosense::surface
