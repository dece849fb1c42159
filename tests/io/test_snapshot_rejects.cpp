// The snapshot reader rejects damaged files with an InputError that names the file: a file cut
// to half its size (a full disk, an interrupted copy) and datasets of the wrong shape, which
// our writer never produces, so they are written here through the HDF5 C API.
#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>

#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"

namespace io = silosense::io;
using ::testing::HasSubstr;

namespace {

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "silosense_reject_tests" / info->name();
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

io::Frame make_frame(std::size_t n, double t) {
  io::Frame f;
  f.time_s = t;
  f.step = static_cast<std::int64_t>(1000 * t);
  for (std::size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(i);
    f.id.push_back(static_cast<std::int64_t>(i));
    f.position.push_back({0.001 * d, 0.002 * d, 0.5 + t});
    f.radius.push_back(0.01);
    f.velocity.push_back({0.0, 0.0, -t});
    f.angular_velocity.push_back({0.0, 0.0, 0.0});
  }
  return f;
}

void write_run(const std::string& path, std::size_t frames, std::size_t particles) {
  io::RunInfo info;
  info.scenario_name = "rejects";
  io::SnapshotWriter w(path, info);
  for (std::size_t k = 0; k < frames; ++k)
    w.write_frame(make_frame(particles, 0.1 * static_cast<double>(k)));
}

// Opens every part of the file the way a stage would; the InputError text, or "".
std::string read_everything(const std::string& path) {
  try {
    io::SnapshotReader r(path);
    for (std::size_t i = 0; i < r.frame_count(); ++i) r.frame(i);
    r.history();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

// Replaces dataset `name` of frame 000000 by doubles of shape `dims`.
void replace_dataset(const std::string& path, const char* name, std::vector<hsize_t> dims) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const std::string full = fmt::format("/frames/000000/{}", name);
  ASSERT_GE(H5Ldelete(file, full.c_str(), H5P_DEFAULT), 0);
  if (!dims.empty()) {
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t ds = H5Dcreate2(file, full.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT,
                                H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    std::size_t count = 1;
    for (auto d : dims) count *= d;
    std::vector<double> zeros(count, 0.01);
    EXPECT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros.data()), 0);
    H5Dclose(ds);
    H5Sclose(space);
  }
  H5Fclose(file);
}

}  // namespace

TEST(SnapshotRejects, FileTruncatedToHalfItsSize) {
  const auto path = temp_path("cut.h5");
  write_run(path, 4, 2000);
  ASSERT_TRUE(read_everything(path).empty());
  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  const auto msg = read_everything(path);
  EXPECT_THAT(msg, HasSubstr(path + ": "));
  EXPECT_THAT(msg, HasSubstr("truncated"));
}

TEST(SnapshotRejects, PositionOfShapeNx2) {
  const auto path = temp_path("flat.h5");
  write_run(path, 1, 5);
  replace_dataset(path, "position", {5, 2});
  EXPECT_THAT(read_everything(path),
              HasSubstr(path + ": frame 000000: dataset 'position' is 5x2 (expected 5x3)"));
}

TEST(SnapshotRejects, RadiusOfWrongLengthAndMissingVelocity) {
  const auto path = temp_path("radius.h5");
  write_run(path, 1, 5);
  replace_dataset(path, "radius", {4});
  EXPECT_THAT(read_everything(path),
              HasSubstr(path + ": frame 000000: dataset 'radius' is 4 (expected 5)"));
  write_run(path, 1, 5);
  replace_dataset(path, "velocity", {});
  EXPECT_THAT(read_everything(path),
              HasSubstr(path + ": frame 000000: dataset 'velocity' is missing (expected 5x3)"));
}
