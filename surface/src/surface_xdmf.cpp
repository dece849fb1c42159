#include "surface_xdmf.h"

#include <fmt/core.h>

#include <filesystem>

#include "silosense/io/markup.h"
#include "silosense/io/wall_mesh.h"
#include "silosense/io/xdmf.h"

namespace silosense::surface {

std::string surface_xdmf_path_for(const std::string& h5_path) {
  std::filesystem::path p(h5_path);
  p.replace_extension(".xmf");
  return p.string();
}

void write_surface_xdmf(const std::string& xmf_path, const std::string& h5_path,
                        const std::vector<SurfaceXdmfFrame>& frames,
                        const std::optional<io::SiloGeometry>& silo) {
  // The sidecar sits beside the .h5, so it references it by file name only.
  const std::string h5 = io::markup_escape(std::filesystem::path(h5_path).filename().string());
  const std::vector<io::WallMesh> walls =
      silo ? io::silo_wall_meshes(*silo) : std::vector<io::WallMesh>{};
  const double floor_z = silo ? silo->floor_z_m : 0.0;
  std::string out = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n";
  out += "<Grid Name=\"surfaces\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& f : frames) {
    out += fmt::format(
        "<Grid Name=\"frame_{}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n", f.name);
    out += fmt::format("<Time Value=\"{:.9g}\"/>\n", f.time_s);
    if (!f.stage.empty())
      out +=
          fmt::format("<Information Name=\"stage\" Value=\"{}\"/>\n", io::markup_escape(f.stage));
    out += "<Grid Name=\"surface\" GridType=\"Uniform\">\n";
    // XDMF orders a structured grid's dimensions slowest first: z (one layer), y, x.
    out += fmt::format("<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"1 {} {}\"/>\n", f.ny,
                       f.nx);
    out += "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
    out += fmt::format(
        "<DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{:.10g} "
        "{:.10g} {:.10g}</DataItem>\n",
        floor_z, f.origin_y_m, f.origin_x_m);
    out += fmt::format(
        "<DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">1 {:.10g} "
        "{:.10g}</DataItem>\n",
        f.spacing_m, f.spacing_m);
    out += "</Geometry>\n";
    out += fmt::format(
        "<Attribute Name=\"height_m\" AttributeType=\"Scalar\" Center=\"Node\">"
        "<DataItem Dimensions=\"{} {}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
        "{}:/frames/{}/height_m</DataItem></Attribute>\n",
        f.ny, f.nx, h5, f.name);
    out += "</Grid>\n";
    out += io::xdmf_wall_grids(walls, f.time_s);
    out += "</Grid>\n";
  }
  out += "</Grid>\n</Domain>\n</Xdmf>\n";
  io::write_xdmf_text(xmf_path, out);
}

}  // namespace silosense::surface
