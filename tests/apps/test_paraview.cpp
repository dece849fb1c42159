// ParaView reads what silosense writes for it: pvpython (ParaView 5.11's XDMF 3 reader) loads the
// XDMF sidecar of a small run and of its surface file and checks the grain count per time step,
// the wall meshes (cylinder, floor) at the silo's bounds, the gate's cover until the gate opens,
// the time steps, and the surface's height as a point array (tests/apps/check_paraview.py).
// Skipped when pvpython is not installed (`apt-get install paraview`; not a build dependency).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "cli_run.h"
#include "silosense/io/snapshot_file.h"
#include "tiny_silo.h"

using namespace silosense::test;
namespace io = silosense::io;

namespace {

std::string find_pvpython() {
  const RunResult r = run_command("/bin/sh", "-c 'command -v pvpython'");
  std::string path = r.out;
  while (!path.empty() && (path.back() == '\n' || path.back() == ' ')) path.pop_back();
  return r.code == 0 ? path : std::string();
}

// The tiny silo with its gate opening 0.2 s into the discharge and a frame every 0.25 s, so the
// cover is shown on frame 0 and gone afterwards.
std::string scenario_text() {
  std::string text = kTinySilo;
  const std::string gate = "size_y = 0.12\n";
  text.replace(text.find(gate), gate.size(), gate + "open_at_s = 0.2\n");
  const std::string dis = "[discharge]\n";
  text.replace(text.find(dis), dis.size(), dis + "snapshot_every_s = 0.25\n");
  return text;
}

}  // namespace

TEST(ParaView, LoadsTheRunAndSurfaceSidecarsWithTheirWalls) {
  const std::string pvpython = find_pvpython();
  if (pvpython.empty())
    GTEST_SKIP() << "pvpython not found: install ParaView (apt-get install paraview) to run it";
  const auto toml = temp_path("tiny.toml"), run = temp_path("run.h5"),
             surf = temp_path("surfaces.h5");
  write_text(toml, scenario_text());
  const auto sim = run_silosense(fmt::format("simulate {} -o {} -q", quoted(toml), quoted(run)));
  ASSERT_EQ(sim.code, 0) << sim.err;
  const auto vol = run_silosense(fmt::format("volume {} -o {}", quoted(run), quoted(surf)));
  ASSERT_EQ(vol.code, 0) << vol.err;

  const io::SnapshotReader reader(run);
  ASSERT_GE(reader.frame_count(), 2u);
  std::string times, grains;
  for (const auto& m : reader.frames()) {
    times += fmt::format("{}{:.9g}", times.empty() ? "" : ",", m.time_s);
    grains += fmt::format("{}{}", grains.empty() ? "" : ",", m.particle_count);
  }
  const auto& silo = *reader.info().silo;
  const std::string script = SILOSENSE_SOURCE_DIR "/tests/apps/check_paraview.py";
  const std::string common =
      fmt::format("--times {} --radius {:.9g} --height {:.9g} --floor {:.9g}", times, silo.radius_m,
                  silo.height_m, silo.floor_z_m);
  const auto r = run_command(
      pvpython, fmt::format("{} --run {} --grains {} --gates centre@0.2 {}", quoted(script),
                            quoted(io::xdmf_path_for(run)), grains, common));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("paraview ok"), std::string::npos) << r.out << r.err;
  const auto s = run_command(pvpython, fmt::format("{} --surface {} {}", quoted(script),
                                                   quoted(temp_path("surfaces.xmf")), common));
  EXPECT_EQ(s.code, 0) << s.out << s.err;
  EXPECT_NE(s.out.find("paraview ok"), std::string::npos) << s.out << s.err;
}
