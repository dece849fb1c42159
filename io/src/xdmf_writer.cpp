#include "xdmf_writer.h"

#include <fmt/core.h>

#include <filesystem>
#include <fstream>

#include "silosense/io/errors.h"
#include "silosense/io/markup.h"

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
}  // namespace

void write_xdmf(const std::string& xmf_path, const std::string& h5_path,
                const std::vector<XdmfFrame>& frames) {
  // The sidecar sits beside the .h5, so it references it by file name only.
  const std::string h5 = markup_escape(std::filesystem::path(h5_path).filename().string());
  std::string out =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& f : frames) {
    const std::size_t n = f.particle_count;
    out += fmt::format("<Grid Name=\"frame_{}\" GridType=\"Uniform\">\n", f.name);
    out += fmt::format("<Time Value=\"{:.9g}\"/>\n", f.time_s);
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
  }
  out += "</Grid>\n</Domain>\n</Xdmf>\n";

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

}  // namespace silosense::io
