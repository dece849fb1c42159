// Snapshot file: what is written is read back exactly, frame by frame, with history and silo.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"

namespace io = silosense::io;

namespace {
std::string temp_path(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / "silosense_io_tests";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

io::Frame make_frame(std::size_t n, double t) {
  io::Frame f;
  f.time_s = t;
  f.step = static_cast<std::int64_t>(t * 1000);
  f.discharged_mass_kg = 0.5 * t;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(i);
    f.id.push_back(static_cast<std::int64_t>(100 + i));
    f.position.push_back({0.01 * d, -0.02 * d, 0.3 + t});
    f.radius.push_back(0.01 + 1e-4 * d);
    f.velocity.push_back({d, 2 * d, -t});
    f.angular_velocity.push_back({-d, 0.5, 3.0});
  }
  return f;
}

io::RunInfo make_info() {
  io::RunInfo info;
  info.scenario_name = "roundtrip";
  info.scenario_text = "[run]\nduration_s = 1.0\n";
  io::SiloGeometry silo{0.8, 1.0, 0.0, {}};
  io::Gate g;
  g.name = "centre";
  g.size_x_m = 0.3;
  g.size_y_m = 0.1;
  silo.gates.push_back(g);
  info.silo = silo;
  info.materials.push_back({"corn", {{"density_kg_m3", 820.0}, {"kn_n_m", 4.5e5}}});
  return info;
}
}  // namespace

TEST(SnapshotFile, RoundTripFramesHistorySiloMaterial) {
  const auto path = temp_path("roundtrip.h5");
  {
    io::SnapshotWriter w(path, make_info());
    for (int k = 0; k < 3; ++k) {
      w.append_history({0.1 * k, k, 10.0 - k, 5 - k, 0.25 * k, 1e-3, 0.01, 7});
      w.write_frame(make_frame(5 + static_cast<std::size_t>(k), 0.1 * k));
    }
  }
  io::SnapshotReader r(path);
  EXPECT_EQ(r.info().scenario_name, "roundtrip");
  EXPECT_EQ(r.info().scenario_text, "[run]\nduration_s = 1.0\n");
  ASSERT_TRUE(r.info().silo.has_value());
  EXPECT_DOUBLE_EQ(r.info().silo->radius_m, 0.8);
  ASSERT_EQ(r.info().silo->gates.size(), 1u);
  EXPECT_EQ(r.info().silo->gates[0].name, "centre");
  EXPECT_DOUBLE_EQ(r.info().silo->gates[0].area_m2(), 0.03);
  ASSERT_EQ(r.info().materials.size(), 1u);
  EXPECT_EQ(r.info().materials[0].get("density_kg_m3"), 820.0);
  ASSERT_EQ(r.frame_count(), 3u);
  EXPECT_EQ(r.frames()[2].name, "000002");
  EXPECT_EQ(r.frames()[2].particle_count, 7u);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto expected = make_frame(5 + k, 0.1 * static_cast<double>(k));
    const auto got = r.frame(k);
    EXPECT_EQ(got.id, expected.id);
    EXPECT_EQ(got.position, expected.position);
    EXPECT_EQ(got.radius, expected.radius);
    EXPECT_EQ(got.velocity, expected.velocity);
    EXPECT_EQ(got.angular_velocity, expected.angular_velocity);
    EXPECT_DOUBLE_EQ(got.time_s, expected.time_s);
    EXPECT_EQ(got.step, expected.step);
    EXPECT_DOUBLE_EQ(got.discharged_mass_kg, expected.discharged_mass_kg);
  }
  const auto h = r.history();
  ASSERT_EQ(h.size(), 3u);
  EXPECT_DOUBLE_EQ(h[2].mass_inside_kg, 8.0);
  EXPECT_EQ(h[2].particles_inside, 3);
  EXPECT_EQ(h[1].contacts, 7);
  EXPECT_TRUE(std::filesystem::exists(io::xdmf_path_for(path)));
}

TEST(SnapshotFile, AppendModeContinuesNumbering) {
  const auto path = temp_path("append.h5");
  {
    io::SnapshotWriter w(path, make_info());
    w.write_frame(make_frame(3, 0.0));
  }
  {
    io::SnapshotWriter w(path, make_info(), io::SnapshotWriter::Mode::kAppend);
    EXPECT_EQ(w.frame_count(), 1u);
    w.write_frame(make_frame(3, 0.5));
  }
  io::SnapshotReader r(path);
  ASSERT_EQ(r.frame_count(), 2u);
  EXPECT_EQ(r.frames()[1].name, "000001");
  EXPECT_DOUBLE_EQ(r.frames()[1].time_s, 0.5);
  std::ifstream xmf(io::xdmf_path_for(path));
  std::string text((std::istreambuf_iterator<char>(xmf)), {});
  EXPECT_NE(text.find("append.h5:/frames/000001/position"), std::string::npos);
}

TEST(SnapshotFile, KilledWriterLeavesFinishedFramesReadable) {
  // A run killed with SIGKILL never closes its file: every frame written before must survive.
  const auto path = temp_path("killed.h5");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    io::SnapshotWriter w(path, make_info());
    w.write_frame(make_frame(4, 0.0));
    w.write_frame(make_frame(4, 0.1));
    raise(SIGKILL);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  io::SnapshotReader r(path);
  ASSERT_EQ(r.frame_count(), 2u);
  EXPECT_EQ(r.frame(1).position, make_frame(4, 0.1).position);
}

TEST(SnapshotFile, RejectsMissingAndForeignFiles) {
  try {
    io::SnapshotReader r(temp_path("does_not_exist.h5"));
    FAIL() << "expected InputError";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.h5: no such file"), std::string::npos);
  }
  const auto text = temp_path("not_hdf5.h5");
  std::ofstream(text) << "hello";
  try {
    io::SnapshotReader r(text);
    FAIL() << "expected InputError";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a readable HDF5 file"), std::string::npos);
  }
}

TEST(SnapshotFile, ReaderRejectsNonFiniteAndNonPositiveRadius) {
  const auto path = temp_path("bad_values.h5");
  {
    io::SnapshotWriter w(path, make_info());
    auto f = make_frame(3, 0.0);
    f.radius[1] = 0.0;
    w.write_frame(f);
    auto g = make_frame(3, 0.1);
    g.position[2][1] = std::numeric_limits<double>::quiet_NaN();
    w.write_frame(g);
  }
  io::SnapshotReader r(path);
  EXPECT_THROW(
      {
        try {
          r.frame(0);
        } catch (const io::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("frame 000000: particle 1 (id 101) has radius 0"),
                    std::string::npos);
          throw;
        }
      },
      io::InputError);
  EXPECT_THROW(
      {
        try {
          r.frame(1);
        } catch (const io::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("non-finite position"), std::string::npos);
          throw;
        }
      },
      io::InputError);
}
