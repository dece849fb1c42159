// The snapshot file's guards: fixed-length strings (format version 2), version 1 files with
// variable-length strings still read, numbers checked at the reader, frames without particles
// accepted, and a failed write that names the file and the frame.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/resource.h>

#include <csignal>
#include <filesystem>
#include <limits>

#include "silosense/io/errors.h"
#include "silosense/io/h5_util.h"
#include "silosense/io/snapshot_file.h"

namespace io = silosense::io;
namespace h5 = silosense::io::h5;
using ::testing::HasSubstr;

namespace {

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "silosense_guard_tests" / info->name();
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

io::Frame frame_of(std::size_t n, double t) {
  io::Frame f;
  f.time_s = t;
  for (std::size_t i = 0; i < n; ++i) {
    f.id.push_back(static_cast<std::int64_t>(i));
    f.position.push_back({0.01 * static_cast<double>(i), 0.0, 0.1});
    f.radius.push_back(0.01);
    f.velocity.push_back({0.0, 0.0, 0.0});
    f.angular_velocity.push_back({0.0, 0.0, 0.0});
  }
  return f;
}

io::RunInfo info_with_silo() {
  io::RunInfo info;
  info.scenario_name = "guards";
  info.scenario_text = "name = \"guards\"\n";
  io::SiloGeometry silo;
  silo.radius_m = 0.5;
  silo.height_m = 1.0;
  io::Gate g;
  g.name = "centre";
  g.size_x_m = g.size_y_m = 0.1;
  silo.gates = {g};
  info.silo = silo;
  return info;
}

std::string input_error(const std::string& path) {
  try {
    io::SnapshotReader r(path);
    for (std::size_t i = 0; i < r.frame_count(); ++i) r.frame(i);
    r.history();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

// Rewrites a root (or group) string attribute as a variable-length string, as version 1 did.
void make_variable(hid_t obj, const char* name) {
  const auto value = h5::read_attr_string(obj, name);
  ASSERT_TRUE(value.has_value()) << name;
  H5Adelete(obj, name);
  h5::Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), H5T_VARIABLE);
  h5::Handle space(H5Screate(H5S_SCALAR));
  h5::Handle attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  const char* c = value->c_str();
  ASSERT_GE(H5Awrite(attr.get(), type.get(), &c), 0);
}

}  // namespace

// Fixed-length strings since version 2; the writer writes the current version.
TEST(SnapshotGuards, StringsAreFixedLengthFromVersion2On) {
  const auto path = temp_path("run.h5");
  { io::SnapshotWriter w(path, info_with_silo()); }
  {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    for (const char* name : {"format", "scenario_name", "scenario", "tool_version"}) {
      h5::Handle attr(H5Aopen(file.get(), name, H5P_DEFAULT));
      h5::Handle type(H5Aget_type(attr.get()));
      EXPECT_EQ(H5Tis_variable_str(type.get()), 0) << name;
    }
    EXPECT_EQ(h5::read_attr_int(file.get(), "version"), io::kSnapshotVersion);
  }
  EXPECT_EQ(io::SnapshotReader(path).info().format_version, io::kSnapshotVersion);
}

TEST(SnapshotGuards, Version1FileWithVariableLengthStringsIsRead) {
  const auto path = temp_path("v1.h5");
  {
    io::SnapshotWriter w(path, info_with_silo());
    w.write_frame(frame_of(3, 0.0));
  }
  {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    for (const char* name : {"format", "scenario_name", "scenario", "tool_version"})
      make_variable(file.get(), name);
    h5::Handle gate(H5Gopen2(file.get(), "silo/gates/000", H5P_DEFAULT));
    make_variable(gate.get(), "name");
    const std::int64_t one = 1;
    H5Adelete(file.get(), "version");
    h5::write_attr(file.get(), "version", one);
  }
  const io::SnapshotReader r(path);
  EXPECT_EQ(r.info().format_version, 1);
  EXPECT_EQ(r.info().scenario_name, "guards");
  EXPECT_EQ(r.info().scenario_text, "name = \"guards\"\n");
  ASSERT_TRUE(r.info().silo.has_value());
  EXPECT_EQ(r.info().silo->gates.at(0).name, "centre");
  EXPECT_EQ(r.frame(0).size(), 3u);
}

TEST(SnapshotGuards, NonFiniteFrameTimeNamesFileFrameAndAttribute) {
  const auto path = temp_path("nan.h5");
  {
    io::SnapshotWriter w(path, info_with_silo());
    w.write_frame(frame_of(3, std::numeric_limits<double>::quiet_NaN()));
  }
  EXPECT_THAT(input_error(path), HasSubstr(path + ": frame 000000: attribute 'time_s' is nan"));
}

TEST(SnapshotGuards, RadiusLargerThanTheSiloIsRefused) {
  const auto path = temp_path("big.h5");
  {
    io::SnapshotWriter w(path, info_with_silo());
    io::Frame f = frame_of(3, 0.0);
    f.radius[2] = 2.0;
    w.write_frame(f);
  }
  EXPECT_THAT(input_error(path), HasSubstr("frame 000000: particle 2 (id 2) has radius 2"));
}

TEST(SnapshotGuards, FrameWithoutParticlesIsRead) {
  const auto path = temp_path("empty.h5");
  {
    io::SnapshotWriter w(path, info_with_silo());
    w.write_frame(frame_of(4, 0.0));
    w.write_frame(frame_of(0, 1.0));
  }
  const io::SnapshotReader r(path);
  ASSERT_EQ(r.frame_count(), 2u);
  EXPECT_EQ(r.frames()[1].particle_count, 0u);
  EXPECT_EQ(r.frame(1).size(), 0u);
}

TEST(SnapshotGuards, WrongKindOfAttributeIsAnInputError) {
  const auto path = temp_path("kind.h5");
  { io::SnapshotWriter w(path, info_with_silo()); }
  {
    h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    h5::Handle silo(H5Gopen2(file.get(), "silo", H5P_DEFAULT));
    H5Adelete(silo.get(), "radius_m");
    h5::write_attr(silo.get(), "radius_m", std::string("wide"));
  }
  EXPECT_THAT(input_error(path), HasSubstr(path + ": /silo: attribute 'radius_m' is not a number"));
}

// A write past the file size limit (SIGXFSZ ignored: write() fails with EFBIG, as on a full
// disk) names the file and the frame; the process goes on (and exits cleanly, see the matrix).
TEST(SnapshotGuards, FailedWriteNamesFileAndFrame) {
  const auto path = temp_path("full.h5");
  std::filesystem::remove(path);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old{};
  getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = 64 * 1024;
  setrlimit(RLIMIT_FSIZE, &small);
  std::string message;
  try {
    io::SnapshotWriter w(path, info_with_silo());
    for (int k = 0; k < 20; ++k) w.write_frame(frame_of(2000, k));
  } catch (const io::RuntimeFailure& e) {
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_THAT(message, HasSubstr(path + ": cannot write frame 0000"));
  EXPECT_THAT(message, HasSubstr("File too large"));
}
