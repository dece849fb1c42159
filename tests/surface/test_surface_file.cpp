// Surface file round trip, PLY export, and the height-field speed the issue asks for.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "silosense/io/errors.h"
#include "silosense/surface/frame_volume.h"
#include "silosense/surface/mesh_export.h"
#include "silosense/surface/surface_file.h"
#include "synthetic_beds.h"

namespace silosense::surface {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / name).string();
}

TEST(SurfaceFile, RoundTripKeepsGridNaNAndAttributes) {
  const double wall = 0.15;
  FrameSurface s = analyse_frame(test::fcc_bed(wall, 0.01, 0.1, 0.1, 0.2), test::silo(wall));
  s.field.scenario_name = "lattice";
  s.field.frame_name = "000003";
  const std::string path = temp_path("silosense_surface_roundtrip.h5");
  {
    SurfaceWriter w(path, "lattice", "run.h5");
    w.write_frame(s.field, s.volume);
    s.field.time_s = 2.5;
    w.write_frame(s.field, s.volume);
  }
  EXPECT_TRUE(is_surface_file(path));
  const auto frames = read_surface_file(path);
  ASSERT_EQ(frames.size(), 2u);
  const io::HeightField& f = frames[1];
  EXPECT_EQ(f.nx, s.field.nx);
  EXPECT_EQ(f.ny, s.field.ny);
  EXPECT_DOUBLE_EQ(f.time_s, 2.5);
  EXPECT_DOUBLE_EQ(f.spacing_m, s.field.spacing_m);
  EXPECT_DOUBLE_EQ(f.origin_x_m, s.field.origin_x_m);
  EXPECT_DOUBLE_EQ(f.reference_volume_m3, s.volume.tin_volume_m3);
  EXPECT_DOUBLE_EQ(f.silo_radius_m, wall);
  EXPECT_EQ(f.scenario_name, "lattice");
  EXPECT_EQ(f.frame_name, "000003");
  for (std::size_t p = 0; p < f.height_m.size(); ++p) {
    if (std::isnan(s.field.height_m[p]))
      EXPECT_TRUE(std::isnan(f.height_m[p]));
    else
      EXPECT_EQ(f.height_m[p], s.field.height_m[p]);
  }
  std::filesystem::remove(path);
}

TEST(SurfaceFile, NotASurfaceFileIsAnInputError) {
  const std::string path = temp_path("silosense_not_surface.h5");
  std::ofstream(path) << "plain text";
  EXPECT_FALSE(is_surface_file(path));
  EXPECT_THROW(read_surface_file(path), io::InputError);
  EXPECT_THROW(read_surface_file(temp_path("silosense_missing.h5")), io::InputError);
  std::filesystem::remove(path);
}

TEST(SurfaceFile, PlyHasTheMeshCounts) {
  const double wall = 0.1;
  const FrameSurface s = analyse_frame(test::fcc_bed(wall, 0.01, 0.05), test::silo(wall));
  const std::string path = temp_path("silosense_mesh.ply");
  write_ply(path, s.mesh);
  std::ifstream in(path, std::ios::binary);
  std::string line, header;
  while (std::getline(in, line) && line != "end_header") header += line + "\n";
  EXPECT_NE(header.find("element vertex " + std::to_string(s.mesh.vertices.size())),
            std::string::npos);
  EXPECT_NE(header.find("element face " + std::to_string(s.mesh.triangles.size())),
            std::string::npos);
  const auto body = std::filesystem::file_size(path) - static_cast<std::uintmax_t>(in.tellg());
  EXPECT_EQ(body, s.mesh.vertices.size() * 32 + s.mesh.triangles.size() * 13);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace silosense::surface
