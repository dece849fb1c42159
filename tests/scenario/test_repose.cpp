// Angle of repose of corn (label verification: about 25 s on one core).
// The heap preset (data/scenarios/repose_corn.toml, corn of the thesis'
// Table 5.3 with EPSD rolling resistance, poured from a central spout onto a flat floor, no
// gate) must stand at corn's 20-28 degrees, measured from its free surface the way
// bench/repose does (surface::measure_heap_angle): a height field of the settled heap, binned by
// radius, and a least-squares line through the flank where the binned height is between 20 % and
// 80 % of the peak.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "preset_text.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/scenario/silo_run.h"
#include "silosense/surface/heap_angle.h"

namespace dem = silosense::dem;
namespace scenario = silosense::scenario;
namespace io = silosense::io;

namespace {

std::string preset(const std::string& name) { return silosense::dem::testing::preset_text(name); }

}  // namespace

TEST(Repose, CornHeapStandsAtCornsAngleOfRepose) {
  // The full preset (1,200 grains, about 25 s): a heap of half as many grains peaks
  // below 3 diameters, its top flattened by the spout, and measured 17 degrees.
  const auto s = scenario::parse_silo_scenario(preset("repose_corn"), "repose_corn.toml");
  ASSERT_TRUE(s.silo.geometry.gates.empty());
  ASSERT_TRUE(s.silo.warnings.empty());
  const auto dir = std::filesystem::temp_directory_path() / "silosense_repose_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "repose_corn.h5").string();
  scenario::SiloRunSummary summary;
  {
    io::SnapshotWriter w(path, scenario::silo_run_info(s));
    summary = scenario::run_silo(s, w);
  }
  EXPECT_EQ(summary.discharged_mass_kg, 0.0) << summary.message;
  io::SnapshotReader reader(path);
  const auto f = reader.frame(reader.frame_count() - 1);
  const double R = reader.info().silo->radius_m;
  const auto heap = silosense::surface::measure_heap_angle(f, *reader.info().silo);
  // Reference: shelled corn, 20-28 degrees. Tolerance: the range itself; the fit's
  // own scatter is about 1 degree on this heap.
  EXPECT_GE(heap.angle_deg, 20.0) << "flank " << heap.flank_in_m << "-" << heap.flank_out_m;
  EXPECT_LE(heap.angle_deg, 28.0) << "flank " << heap.flank_in_m << "-" << heap.flank_out_m;
  // The measurement needs a real flank (several diameters) and a heap clear of the wall.
  EXPECT_GT(heap.flank_out_m - heap.flank_in_m, 5 * 0.05);
  EXPECT_GT(heap.peak_m, 4 * 0.05);
  EXPECT_GT(heap.points, 1000u);
  EXPECT_LT(heap.toe_m, R - 2 * 0.05) << "the heap reaches the wall";
  RecordProperty("angle_deg", std::to_string(heap.angle_deg));
  std::cout << "angle of repose " << heap.angle_deg << " deg, peak " << heap.peak_m << " m, flank "
            << heap.flank_in_m << "-" << heap.flank_out_m << " m, toe " << heap.toe_m << " m, "
            << f.size() << " grains\n";
}
