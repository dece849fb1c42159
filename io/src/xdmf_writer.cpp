#include "xdmf_writer.h"

#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <optional>

#include "silosense/io/errors.h"
#include "silosense/io/markup.h"
#include "silosense/io/xdmf.h"

namespace silosense::io {

namespace {

std::string data_item(const std::string& h5, const std::string& frame, const char* dataset,
                      std::size_t n, int cols, const char* number_type, int precision) {
  const std::string dims = cols > 1 ? fmt::format("{} {}", n, cols) : fmt::format("{}", n);
  return fmt::format(
      "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">"
      "{}:/frames/{}/{}</DataItem>",
      dims, number_type, precision, h5, frame, dataset);
}

std::string points_item(const WallMesh& m) {
  std::string out = fmt::format(
      "<DataItem Dimensions=\"{} 3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">\n",
      m.points.size());
  for (const auto& p : m.points) out += fmt::format("{:.10g} {:.10g} {:.10g}\n", p[0], p[1], p[2]);
  return out + "</DataItem>";
}

std::string triangles_item(const WallMesh& m) {
  std::string out = fmt::format(
      "<DataItem Dimensions=\"{} 3\" NumberType=\"Int\" Precision=\"8\" Format=\"XML\">\n",
      m.triangles.size());
  for (const auto& t : m.triangles) out += fmt::format("{} {} {}\n", t[0], t[1], t[2]);
  return out + "</DataItem>";
}
}  // namespace

std::string xdmf_wall_grids(const std::vector<WallMesh>& meshes, double time_s) {
  std::string out;
  for (const auto& m : meshes) {
    if (m.triangles.empty()) continue;
    const std::string name = markup_escape(m.name);
    out += fmt::format("<Grid Name=\"{}\" GridType=\"Uniform\">\n", name);
    if (time_s >= m.hidden_from_s) {
      // Hidden: the grid stays (so the blocks do not change over time) with no cells; it keeps
      // the mesh's first point, as the XDMF 3 reader refuses an empty DataItem.
      const Vec3& p = m.points.front();
      out += "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"0\"/>\n";
      out += fmt::format(
          "<Geometry GeometryType=\"XYZ\"><DataItem Dimensions=\"1 3\" NumberType=\"Float\" "
          "Precision=\"8\" Format=\"XML\">{:.10g} {:.10g} {:.10g}</DataItem></Geometry>\n",
          p[0], p[1], p[2]);
    } else {
      out +=
          fmt::format("<Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">{}</Topology>\n",
                      m.triangles.size(), triangles_item(m));
      out += fmt::format("<Geometry GeometryType=\"XYZ\">{}</Geometry>\n", points_item(m));
    }
    out += "</Grid>\n";
  }
  return out;
}

void write_xdmf_text(const std::string& xmf_path, const std::string& out) {
  const std::string tmp = xmf_path + ".tmp";
  bool written = false;
  {
    std::ofstream os(tmp, std::ios::trunc);
    os << out;
    os.flush();
    written = static_cast<bool>(os);
  }
  std::error_code ec;
  if (written) std::filesystem::rename(tmp, xmf_path, ec);
  if (!written || ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw RuntimeFailure(fmt::format(
        "{}: cannot write the XDMF sidecar ({}); free space on the disk or write the run "
        "elsewhere",
        xmf_path, written ? ec.message() : std::string("the disk is full or not writable")));
  }
}

void write_xdmf(const std::string& xmf_path, const std::string& h5_path,
                const std::vector<XdmfFrame>& frames, const std::optional<SiloGeometry>& silo) {
  // The sidecar sits beside the .h5, so it references it by file name only.
  const std::string h5 = markup_escape(std::filesystem::path(h5_path).filename().string());
  const std::vector<WallMesh> walls = silo ? silo_wall_meshes(*silo) : std::vector<WallMesh>{};
  std::string out = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n";
  out += "<Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& f : frames) {
    const std::size_t n = f.particle_count;
    // Each time step is a spatial collection: the grains, then the walls as they stand then.
    out += fmt::format(
        "<Grid Name=\"frame_{}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n", f.name);
    out += fmt::format("<Time Value=\"{:.9g}\"/>\n", f.time_s);
    if (!f.stage.empty())
      out += fmt::format("<Information Name=\"stage\" Value=\"{}\"/>\n", markup_escape(f.stage));
    out += "<Grid Name=\"particles\" GridType=\"Uniform\">\n";
    out += fmt::format("<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", n);
    out += "<Geometry GeometryType=\"XYZ\">" + data_item(h5, f.name, "position", n, 3, "Float", 8) +
           "</Geometry>\n";
    const struct {
      const char* name;
      const char* type;
      int cols;
      const char* number;
    } attrs[] = {{"radius", "Scalar", 1, "Float"},
                 {"id", "Scalar", 1, "Int"},
                 {"velocity", "Vector", 3, "Float"},
                 {"angular_velocity", "Vector", 3, "Float"}};
    for (const auto& a : attrs)
      out += fmt::format(
          "<Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">{}"
          "</Attribute>\n",
          a.name, a.type, data_item(h5, f.name, a.name, n, a.cols, a.number, 8));
    out += "</Grid>\n";
    out += xdmf_wall_grids(walls, f.time_s);
    out += "</Grid>\n";
  }
  out += "</Grid>\n</Domain>\n</Xdmf>\n";
  write_xdmf_text(xmf_path, out);
}

}  // namespace silosense::io
