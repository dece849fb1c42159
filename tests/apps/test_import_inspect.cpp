// The silosense binary end to end: import of LIGGGHTS dumps (plain and gzip) into a snapshot
// file, inspect of that file as text and JSON, and exit code 2 with file:line for bad input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "silosense/io/snapshot_file.h"

using namespace silosense::test;
namespace io = silosense::io;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

void write_gz(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
}

}  // namespace

TEST(CliImport, ImportThenInspectJson) {
  const auto a = temp_path("dump.a.liggghts"), b = temp_path("dump.b.liggghts.gz");
  // Axis at (1, 2), floor at z = 0.3 in the dump's frame; the later file named first.
  write_text(a, liggghts_frame(0, 36, 1.0, 2.0, 0.3) + liggghts_frame(5000, 36, 1.0, 2.0, 0.3));
  write_gz(b, liggghts_frame(10000, 24, 1.0, 2.0, 0.3));
  const auto out = temp_path("run.h5");
  const auto imp = run_silosense(fmt::format(
      "import {} {} -o {} --silo-diameter 1 --silo-height 1.5 --silo-axis 1,2 --floor-z 0.3 "
      "--timestep-s 1e-5 --name peer_run",
      quoted(b), quoted(a), quoted(out)));
  ASSERT_EQ(imp.code, 0) << imp.err;
  EXPECT_THAT(imp.out, HasSubstr("3 frames, timesteps 0..10000, 36 -> 24 particles"));
  EXPECT_THAT(imp.err, Not(HasSubstr("warning")));  // the shift puts every grain inside

  const auto js = run_silosense("inspect --json " + quoted(out));
  ASSERT_EQ(js.code, 0) << js.err;
  EXPECT_EQ(js.out.front(), '{');
  EXPECT_EQ(js.out.substr(js.out.size() - 2), "}\n");
  for (const char* expected :
       {"\"format\": \"silosense-snapshots\"", "\"version\": 3", "\"scenario_name\": \"peer_run\"",
        "\"tool_version\": \"silosense ", "\"radius_m\": 0.5", "\"height_m\": 1.5",
        "\"floor_z_m\": 0", "\"gates\": []", "\"materials\": []", "\"history_length\": 3",
        "\"frame_count\": 3", "\"name\": \"000002\"", "\"time_s\": 0.1", "\"step\": 10000",
        "\"particle_count\": 24", "\"particle_count\": 36"})
    EXPECT_THAT(js.out, HasSubstr(expected));
  // Grains of radius 0.02 on rings of 0.3 and 0.4 m around the shifted axis (exact values are
  // checked against h5py in apps_snapshot_h5py_test).
  EXPECT_THAT(js.out, HasSubstr("\"bounding_box_m\": {"));
  const nlohmann::json info = nlohmann::json::parse(js.out);
  bool min_x_on_outer_ring = false;  // a frame whose box starts at x = -0.4..-0.5
  for (const auto& frame : info["frames"]) {
    if (!frame["bounding_box_m"].is_object()) continue;
    const double x = frame["bounding_box_m"]["min"][0];
    min_x_on_outer_ring |= x <= -0.4 && x > -0.5;
  }
  EXPECT_TRUE(min_x_on_outer_ring) << js.out;
  // One scenario line per source file, escaped: a newline inside a JSON string is \n.
  EXPECT_THAT(js.out, HasSubstr("LAMMPS/LIGGGHTS dumps:\\n#   "));

  const auto text = run_silosense("inspect " + quoted(out));
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_THAT(text.out, HasSubstr("silosense-snapshots, version 3"));
  EXPECT_THAT(text.out, HasSubstr("radius 0.5 m (diameter 1 m), height 1.5 m"));
  EXPECT_THAT(text.out, HasSubstr("frames        3"));
  EXPECT_THAT(text.out, HasSubstr("history       3 samples"));
}

TEST(CliImport, BadDumpExitsTwoNamingFileAndLine) {
  const auto dump = temp_path("noradius.dump");
  std::string frame = liggghts_frame(0, 3, 0, 0, 0);
  frame.replace(frame.find(" radius mass"), 12, " mass");
  write_text(dump, frame);
  const auto out = temp_path("never.h5");
  const auto r = run_silosense(fmt::format("import {} -o {}", quoted(dump), quoted(out)));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("error: " + dump +
                               ":9: the ATOMS header has no 'radius' or "
                               "'diameter' column"));
  EXPECT_FALSE(std::filesystem::exists(out));

  const auto missing =
      run_silosense("import " + quoted(temp_path("nope.dump")) + " -o " + quoted(out));
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.err, HasSubstr("nope.dump: cannot open the dump"));
}

TEST(CliImport, BadOptionsExitTwoWithTheFix) {
  const auto dump = temp_path("ok.dump");
  write_text(dump, liggghts_frame(0, 3, 0, 0, 0));
  const auto out = temp_path("run.h5");
  auto r =
      run_silosense(fmt::format("import {} -o {} --silo-diameter 1", quoted(dump), quoted(out)));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--silo-diameter and --silo-height go together"));
  r = run_silosense(fmt::format("import {} -o {} --silo-axis 1,abc", quoted(dump), quoted(out)));
  EXPECT_EQ(r.code, 2);
  r = run_silosense(fmt::format("import {} -o {} --silo-axis 1:2", quoted(dump), quoted(out)));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--silo-axis '1:2' should be two numbers X,Y"));
  r = run_silosense(fmt::format("import {} -o {} --timestep-s -1", quoted(dump), quoted(out)));
  EXPECT_EQ(r.code, 2);
  r = run_silosense(fmt::format("import {} -o {}", quoted(dump), quoted(dump)));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("is one of the input dumps"));
  r = run_silosense(fmt::format("import {} -o /nonexistent/dir/run.h5", quoted(dump)));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("does not exist; create it first"));
  r = run_silosense(fmt::format("import {}", quoted(dump)));  // no -o
  EXPECT_EQ(r.code, 2);
  const auto help = run_silosense("import --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_THAT(help.out, HasSubstr("default 1"));
}

TEST(CliInspect, NotASnapshotFileExitsTwo) {
  const auto txt = temp_path("notes.txt");
  write_text(txt, "hello\n");
  const auto r = run_silosense("inspect --json " + quoted(txt));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("error: " + txt + ": not a readable HDF5 file"));
  EXPECT_EQ(run_silosense("inspect " + quoted(temp_path("missing.h5"))).code, 2);
}

TEST(CliInspect, DamagedFrameIsListedAndExitsTwo) {
  const auto path = temp_path("damaged.h5");
  {
    io::SnapshotWriter w(path, io::RunInfo{});
    io::Frame f;
    f.id = {1, 2};
    f.position = {{0, 0, 0}, {1, 1, 1}};
    f.radius = {0.01, 0.01};
    f.velocity = f.angular_velocity = {{0, 0, 0}, {0, 0, 0}};
    w.write_frame(f);
    f.radius[1] = -0.01;  // the reader rejects it; inspect must still list the frame
    f.step = 7;
    w.write_frame(f);
  }
  const auto r = run_silosense("inspect --json " + quoted(path));
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.out, HasSubstr("\"frame_count\": 2"));
  EXPECT_THAT(r.out, HasSubstr("\"error\": \"" + path +
                               ": frame 000001: particle 1 (id 2) has "
                               "radius -0.01"));
  EXPECT_THAT(r.err, HasSubstr("error: " + path + ": frame 000001: particle 1"));
  const auto text = run_silosense("inspect " + quoted(path));
  EXPECT_EQ(text.code, 2);
  EXPECT_THAT(text.out, HasSubstr("DAMAGED: "));
}

// A gate at theta_deg = 90, r = 0.25 is stored at (0.25 cos(pi/2), 0.25) = (1.53e-17, 0.25);
// inspect prints it (0, 0.25), and at theta_deg = 270 (0, -0.25), while the file keeps the
// stored value.
TEST(CliInspect, GateOnAnAxisPrintsZeroNotRoundOff) {
  const auto path = temp_path("gate90.h5");
  {
    io::RunInfo info;
    io::SiloGeometry silo;
    silo.radius_m = 0.5;
    silo.height_m = 1.0;
    for (double deg : {90.0, 270.0}) {
      io::Gate g;
      g.name = fmt::format("at{}", deg);
      g.size_x_m = g.size_y_m = 0.1;
      g.center_x_m = 0.25 * std::cos(deg * M_PI / 180.0);
      g.center_y_m = 0.25 * std::sin(deg * M_PI / 180.0);
      silo.gates.push_back(g);
    }
    info.silo = silo;
    io::SnapshotWriter w(path, info);
  }
  ASSERT_NE(io::SnapshotReader(path).info().silo->gates[0].center_x_m, 0.0);
  const auto r = run_silosense("inspect " + quoted(path));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("at90: 0.1 x 0.1 m at (0, 0.25) m"));
  EXPECT_THAT(r.out, HasSubstr("at270: 0.1 x 0.1 m at (0, -0.25) m"));
  EXPECT_THAT(r.out, Not(HasSubstr("e-17")));
}
