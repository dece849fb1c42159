#include "silosense/surface/mesh_export.h"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <fstream>

#include "silosense/io/errors.h"

namespace silosense::surface {
namespace {

template <class T>
void put(std::ofstream& out, T v) {
  static_assert(std::endian::native == std::endian::little, "PLY writer assumes little endian");
  out.write(reinterpret_cast<const char*>(&v), sizeof v);
}

}  // namespace

void write_ply(const std::string& path, const TinMesh& mesh, double floor_z_m) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw io::RuntimeFailure(fmt::format("{}: cannot create the mesh file", path));
  out << "ply\nformat binary_little_endian 1.0\ncomment silosense bed surface (TIN)\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property double x\nproperty double y\nproperty double z\nproperty double height\n"
      << "element face " << mesh.triangles.size() << "\n"
      << "property list uchar uint vertex_indices\nend_header\n";
  for (const auto& v : mesh.vertices) {
    put(out, v.x());
    put(out, v.y());
    put(out, floor_z_m + v.z());
    put(out, v.z());
  }
  for (const auto& t : mesh.triangles) {
    put(out, std::uint8_t{3});
    for (std::uint32_t i : t) put(out, i);
  }
  if (!out) throw io::RuntimeFailure(fmt::format("{}: writing the mesh failed (disk full?)", path));
}

}  // namespace silosense::surface
