#pragma once
// Pieces of the XDMF 3 sidecars that ParaView opens beside the run and surface files
// (docs/formats.md, "ParaView"): the silo's walls as triangle meshes, and the atomic write.
#include <string>
#include <vector>

#include "silosense/io/wall_mesh.h"

namespace silosense::io {

// The wall grids of one time step at frame time `time_s` (to go inside that step's spatial
// collection), the points and triangles inline (ParaView 5.11's XDMF 3 reader follows neither
// XDMF 2 references nor XInclude pointers). Every mesh has a grid at every
// step, so ParaView's block structure stays the same over time; a mesh hidden at `time_s` (an
// open gate's cover) has no triangles then.
std::string xdmf_wall_grids(const std::vector<WallMesh>& meshes, double time_s);

// Writes `text` to `path` through a temporary file and a rename, so ParaView never reads half a
// file; io::RuntimeFailure naming the path when it cannot.
void write_xdmf_text(const std::string& path, const std::string& text);

}  // namespace silosense::io
