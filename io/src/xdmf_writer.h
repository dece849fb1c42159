#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace silosense::io {

struct XdmfFrame {
  std::string name;
  double time_s = 0.0;
  std::size_t particle_count = 0;
};

// Writes an XDMF 3 temporal collection of polyvertex grids referencing the frames' datasets in
// the HDF5 file, atomically (temporary file + rename) so ParaView never sees half a file.
void write_xdmf(const std::string& xmf_path, const std::string& h5_path,
                const std::vector<XdmfFrame>& frames);

}  // namespace silosense::io
