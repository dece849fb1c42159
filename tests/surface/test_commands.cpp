// `silosense volume` and `silosense sensors` end to end on a run file written in the test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command.h"
#include "run_guarded.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/surface/surface_file.h"
#include "synthetic_beds.h"

namespace silosense::surface {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

int run(std::vector<std::string> args) {
  CLI::App app{"test"};
  app.require_subcommand(1);
  app::CommandAction action;
  app::add_volume_command(app, action);
  app::add_sensors_command(app, action);
  std::vector<const char*> argv{"silosense"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const CLI::ParseError&) {
    return app::kExitBadInput;
  }
  return app::run_guarded(action);
}

class Commands : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test and process: ctest -j runs the fixture's tests side by side.
    const auto* test_info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / "silosense_surface_cmd" /
           (std::string(test_info->name()) + "." + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    run_ = (dir_ / "run.h5").string();
    io::RunInfo info;
    info.scenario_name = "lattice";
    info.silo = test::silo(0.15, 0.5);
    io::SnapshotWriter w(run_, info);
    for (double top : {0.12, 0.08}) {
      io::Frame f = test::fcc_bed(0.15, 0.01, top, 0.1, 0.2);
      f.time_s = top;
      w.write_frame(f);
    }
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
  std::string run_;
};

TEST_F(Commands, VolumeWritesSurfacesMeshesAndJson) {
  const std::string out = (dir_ / "surfaces.h5").string();
  ::testing::internal::CaptureStdout();
  const int rc = run({"volume", run_, "-o", out, "--mesh-dir", (dir_ / "mesh").string(), "--json"});
  const std::string text = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, app::kExitOk) << text;
  EXPECT_THAT(text, HasSubstr("\"tin_volume_m3\""));
  EXPECT_THAT(text, HasSubstr("\"scenario\": \"lattice\""));
  const auto fields = read_surface_file(out);
  ASSERT_EQ(fields.size(), 2u);
  EXPECT_GT(fields[0].reference_volume_m3, fields[1].reference_volume_m3);
  EXPECT_EQ(fields[0].scenario_name, "lattice");
  const auto silo = read_surface_silo(out);  // the run's geometry goes along
  ASSERT_TRUE(silo.has_value());
  EXPECT_EQ(silo->radius_m, 0.15);
  EXPECT_EQ(silo->height_m, 0.5);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "mesh" / "frame_000000.ply"));

  ::testing::internal::CaptureStdout();
  const int rc2 =
      run({"sensors", out, "--at", "0,0", "--at", "0.05,30", "--type", "plumb-bob", "--json"});
  const std::string readings = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc2, app::kExitOk) << readings;
  EXPECT_THAT(readings, HasSubstr("\"valid\": true"));
}

// The fixture's beds (0.12 and 0.08 m of 0.01 m grains) are too shallow for a measurement
// sphere: the table prints "-" for the particle-based volume and porosity, and a line says why.
TEST_F(Commands, VolumeSaysWhyPorosityIsMissing) {
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(run({"volume", run_}), app::kExitOk);
  const std::string text = ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(text, Not(HasSubstr("nan")));
  EXPECT_THAT(text, HasSubstr("particle_m3, poros.: - in 2 of 2 frames (000000 to 000001): no "
                              "measurement sphere fits in the bed"));
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(run({"volume", run_, "--json"}), app::kExitOk);
  const auto doc = nlohmann::json::parse(::testing::internal::GetCapturedStdout());
  for (const auto& f : doc["frames"]) {
    EXPECT_TRUE(f["porosity"].is_null());
    EXPECT_THAT(f["porosity_note"].get<std::string>(), HasSubstr("no measurement sphere fits"));
  }
}

TEST_F(Commands, SensorsReadARunFileExactly) {
  ::testing::internal::CaptureStdout();
  const int rc = run({"sensors", run_, "--at", "0.02,45", "--type", "radar", "--half-angle", "3"});
  const std::string text = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, app::kExitOk) << text;
  EXPECT_THAT(text, HasSubstr("exact rays on the spheres"));
}

TEST_F(Commands, BadInputExitsTwo) {
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"sensors", run_, "--at", "0.5;30"}), app::kExitBadInput);
  EXPECT_EQ(run({"sensors", run_, "--at", "0,0", "--type", "sonar"}), app::kExitBadInput);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(err, HasSubstr("expected r,theta"));
  EXPECT_THAT(err, HasSubstr("valid types"));
  // A surface file without /silo (as written before the group existed) does not know the
  // silo height: the radar and the scanner then need --mount-height.
  const std::string surf = (dir_ / "s.h5").string();
  {
    const FrameSurface s = analyse_frame(io::SnapshotReader(run_).frame(0), test::silo(0.15, 0.5));
    SurfaceWriter w(surf, "lattice", run_);
    w.write_frame(s.field, s.volume);
  }
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"sensors", surf, "--at", "0,0", "--type", "radar"}), app::kExitBadInput);
  EXPECT_EQ(run({"sensors", surf, "--at", "0,0", "--type", "scanner"}), app::kExitBadInput);
  const std::string no_height = ::testing::internal::GetCapturedStderr();
  EXPECT_THAT(no_height, HasSubstr("give the radar's --mount-height"));
  EXPECT_THAT(no_height, HasSubstr("give the scanner's --mount-height"));
  // One written by `volume` carries the silo: its height is the default mount.
  const std::string with_silo = (dir_ / "s_silo.h5").string();
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(run({"volume", run_, "-o", with_silo}), app::kExitOk);
  EXPECT_EQ(run({"sensors", with_silo, "--at", "0,0", "--type", "radar"}), app::kExitOk);
  ::testing::internal::GetCapturedStdout();
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(run({"sensors", run_, "--at", "0,0", "--type", "scanner", "--max-polar-angle", "95"}),
            app::kExitBadInput);
  EXPECT_EQ(run({"sensors", run_, "--at", "0.1,0", "--type", "scanner"}), app::kExitOk);
  // Outside the wall (R = 0.15 m) a scanner would scan the floor beyond it as if inside.
  EXPECT_EQ(run({"sensors", run_, "--at", "0.3,0", "--type", "scanner"}), app::kExitBadInput);
  ::testing::internal::GetCapturedStderr();
}

// The 3D scanner (docs/surface.md): one point cloud per frame and scanner; the text lists its
// point count and heights, --json the points. References: without noise a point lies on its ray,
// range^2 = dx^2 + dy^2 + (mount - height)^2; the straight-down ray (the first) reads what a
// laser at the mount reads; every ray of a 5 degree fan from the axis hits the bed inside the
// wall, at most at the highest grain top.
TEST_F(Commands, ScannerGivesAPointCloudPerFrame) {
  const std::vector<std::string> fan{"--type", "scanner", "--rings", "1", "--max-polar-angle", "5"};
  const auto with_fan = [&](std::vector<std::string> args) {
    args.insert(args.end(), fan.begin(), fan.end());
    return args;
  };
  ::testing::internal::CaptureStdout();
  const int rc = run(with_fan({"sensors", run_, "--at", "0,0"}));
  const std::string text = ::testing::internal::GetCapturedStdout();
  ASSERT_EQ(rc, app::kExitOk) << text;
  EXPECT_THAT(text, HasSubstr("1 scanner(s), 37 rays each (up to 5 deg from vertical), mounted "
                              "0.5 m above the floor (run file: exact rays on the spheres)"));
  EXPECT_THAT(text, HasSubstr("points"));
  EXPECT_THAT(text, HasSubstr("mean_m"));

  ::testing::internal::CaptureStdout();
  ASSERT_EQ(run(with_fan({"sensors", run_, "--at", "0,0", "--at", "0.05,90", "--json"})),
            app::kExitOk);
  const auto doc = nlohmann::json::parse(::testing::internal::GetCapturedStdout());
  ::testing::internal::CaptureStdout();
  ASSERT_EQ(run({"sensors", run_, "--at", "0,0", "--at", "0.05,90", "--json"}), app::kExitOk);
  const auto laser = nlohmann::json::parse(::testing::internal::GetCapturedStdout());
  EXPECT_EQ(doc["type"], "scanner");
  ASSERT_EQ(doc["scanners"].size(), 2u);
  EXPECT_EQ(doc["scanners"][0]["rays"], 37);
  ASSERT_EQ(doc["frames"].size(), 2u);
  const io::SnapshotReader reader(run_);
  for (std::size_t i = 0; i < 2; ++i) {
    const io::Frame frame = reader.frame(i);
    double top = 0.0;
    for (std::size_t k = 0; k < frame.size(); ++k)
      top = std::max(top, frame.position[k][2] + frame.radius[k]);
    const auto& scans = doc["frames"][i]["scans"];
    ASSERT_EQ(scans.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const auto& scan = scans[k];
      const double x0 = doc["scanners"][k]["x_m"], y0 = doc["scanners"][k]["y_m"];
      ASSERT_EQ(scan["point_count"], 37);
      ASSERT_EQ(scan["points"].size(), 37u);
      double lo = 1e9, hi = -1e9, sum = 0.0;
      for (const auto& p : scan["points"]) {
        const double x = p["x_m"], y = p["y_m"], h = p["height_m"], range = p["range_m"];
        lo = std::min(lo, h);
        hi = std::max(hi, h);
        sum += h;
        EXPECT_NEAR(range * range,
                    (x - x0) * (x - x0) + (y - y0) * (y - y0) + (0.5 - h) * (0.5 - h), 1e-12);
        EXPECT_LE(std::hypot(x, y), 0.15);
      }
      EXPECT_NEAR(scan["points"][0]["height_m"].get<double>(),
                  laser["frames"][i]["readings"][k]["level_m"].get<double>(), 1e-12);
      EXPECT_DOUBLE_EQ(scan["min_height_m"].get<double>(), lo);
      EXPECT_DOUBLE_EQ(scan["max_height_m"].get<double>(), hi);
      EXPECT_NEAR(scan["mean_height_m"].get<double>(), sum / 37, 1e-12);
      EXPECT_GT(lo, 0.0);
      EXPECT_LE(hi, top + 1e-12);
    }
  }
}

}  // namespace
}  // namespace silosense::surface
