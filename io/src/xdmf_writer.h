#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "silosense/io/snapshot.h"

namespace silosense::io {

struct XdmfFrame {
  std::string name;
  double time_s = 0.0;
  std::size_t particle_count = 0;
  std::string stage;  // "fill", "settle", "discharge"; empty when the file does not say
};

// Writes an XDMF 3 temporal collection, one spatial collection per frame: the grains (a
// polyvertex grid referencing the frame's datasets in the HDF5 file) and, given the silo, its
// walls (io::silo_wall_meshes, inline). Atomic (temporary file + rename), so ParaView never
// sees half a file.
void write_xdmf(const std::string& xmf_path, const std::string& h5_path,
                const std::vector<XdmfFrame>& frames,
                const std::optional<SiloGeometry>& silo = std::nullopt);

}  // namespace silosense::io
