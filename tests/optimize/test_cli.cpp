// `silosense optimize` and `silosense evaluate` end to end on surface files of synthetic side
// discharges: exit codes, the layouts.json they exchange, and bad input (exit 2).
#include <gtest/gtest.h>

#include <cstring>
#include <numbers>

#include "cli_run.h"
#include "silosense/optimize/heuristics.h"
#include "silosense/optimize/layout_file.h"
#include "silosense/optimize/member_set.h"
#include "silosense/optimize/scenario_set.h"
#include "silosense/surface/surface_file.h"
#include "synthetic_fields.h"

namespace silosense::optimize {
namespace {

using silosense::test::quoted;
using silosense::test::run_silosense;
using silosense::test::temp_path;

std::string write_surfaces(const std::string& name, std::vector<double> gates,
                           double radius = testing::kRadius) {
  const std::string path = temp_path(name);
  surface::SurfaceWriter w(path, "synthetic-side", "none");
  int n = 0;
  for (double level : {0.35, 0.55}) {
    for (double g : gates) {
      io::HeightField f = testing::make_field(testing::side_crater(level, 0.6, g),
                                              fmt::format("f{}", n++), 60, radius, false);
      w.write_frame(f, surface::FrameVolume{});
    }
  }
  return path;
}

TEST(OptimizeCli, OptimizeThenEvaluateTheWrittenLayouts) {
  const std::string train = write_surfaces("train.h5", {0.0, 1.0, 2.0, 3.0, 4.0, 5.0});
  const std::string test = write_surfaces("test.h5", {0.5, 2.5, 4.5});
  const std::string layouts = temp_path("layouts.json");
  const auto opt = run_silosense(fmt::format("optimize {} --test {} --sensors 1-2 -q -o {}",
                                             quoted(train), quoted(test), quoted(layouts)));
  ASSERT_EQ(opt.code, 0) << opt.err;
  EXPECT_NE(opt.out.find("optimized-k2"), std::string::npos) << opt.out;
  const std::vector<Layout> back = read_layout_file(layouts);
  // k = 1, 2, and the gate-oriented rules of thumb for comparison.
  ASSERT_EQ(back.size(), 2u + gate_oriented_rules(back[0].silo_radius_m).size());
  EXPECT_EQ(back[1].size(), 2u);

  const auto ev = run_silosense(
      fmt::format("evaluate {} --train {} --layout {} --layout random:40 --sensors 2 --json",
                  quoted(test), quoted(train), quoted(layouts)));
  ASSERT_EQ(ev.code, 0) << ev.err;
  // The layouts.json document with "random" appended; each entry's first key is its name, and
  // each held-out layout has a "test" block that opens with its value.
  const auto doc = nlohmann::ordered_json::parse(ev.out);
  ASSERT_EQ(doc.back(), doc["random"]) << ev.out;
  ASSERT_FALSE(doc["random"].empty()) << ev.out;
  EXPECT_EQ(doc["random"][0].begin().key(), "name");
  EXPECT_EQ(doc["random"][0]["name"], "random:40 (k=2)");
  ASSERT_FALSE(doc["layouts"].empty());
  for (const auto& l : doc["layouts"]) {
    ASSERT_TRUE(l.contains("test")) << l.dump();
    EXPECT_EQ(l["test"].begin().key(), "value");
  }

  const auto table = run_silosense(
      fmt::format("evaluate {} --layout thesis-18 --estimator voronoi", quoted(train)));
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_NE(table.out.find("thesis-18"), std::string::npos);
}

// The installer rule is the default and is printed; a number overrides it; the robust cases
// run end to end and say what they found. Each file is one member, whatever its gate angles.
TEST(OptimizeCli, MountDefaultsAndRobustObjectives) {
  const std::string a = write_surfaces("member_a.h5", {0.0, 2.0});
  const std::string b = write_surfaces("member_b.h5", {1.0});
  ScenarioSetOptions load;
  load.gate_angles_deg = {0.0, 90.0};
  const ScenarioSet set = load_scenario_set({a, b}, load);
  EXPECT_EQ(set.member_of, (std::vector<std::size_t>{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1}));

  const auto plain =
      run_silosense(fmt::format("evaluate {} {} --layout 1/6D-pair", quoted(a), quoted(b)));
  ASSERT_EQ(plain.code, 0) << plain.err;
  // R = 0.8 m, laser: D / 20 = 0.08 m from the wall, twice that apart.
  EXPECT_NE(plain.out.find("wall clearance 0.08 m (auto), sensor spacing 0.16 m (auto); robust "
                           "none"),
            std::string::npos)
      << plain.out;
  const auto given = run_silosense(
      fmt::format("evaluate {} --layout 1/6D --clearance 0 --spacing 0.1", quoted(a)));
  EXPECT_NE(given.out.find("wall clearance 0 m (given), sensor spacing 0.1 m (given)"),
            std::string::npos)
      << given.out;

  const auto robust = run_silosense(
      fmt::format("optimize {} {} --sensors 2 --global none --random-starts 1 --robust "
                  "member,mount,failed-sensor",
                  quoted(a), quoted(b)));
  ASSERT_EQ(robust.code, 0) << robust.err;
  EXPECT_NE(robust.out.find("mount tolerance 0.01333 m (auto), 2 member(s)"), std::string::npos)
      << robust.out;
  EXPECT_NE(robust.out.find("robust objective"), std::string::npos) << robust.out;
  EXPECT_NE(robust.out.find("lost"), std::string::npos) << robust.out;
}

TEST(OptimizeCli, BadInputExitsTwoWithTheReason) {
  const std::string train = write_surfaces("train.h5", {0.0, 3.0});
  const std::string other = write_surfaces("other.h5", {0.0}, 1.0);
  struct Case {
    std::string args;
    std::string says;
  };
  const std::vector<Case> cases{
      {fmt::format("optimize {} --sensors 0", quoted(train)), "--sensors '0'"},
      {fmt::format("optimize {} --sensors 1-9 --spacing 1.0", quoted(train)),
       "cannot keep min_spacing_m"},
      {fmt::format("optimize {} {} -q", quoted(train), quoted(other)), "silo radius"},
      {fmt::format("optimize {} --estimator magic", quoted(train)), "valid estimators"},
      {fmt::format("evaluate {} --layout 1/5D", quoted(train)), "neither a layout file"},
      {"optimize --sensors 1", "no surface or snapshot files"},
      {fmt::format("optimize {} --robust fast", quoted(train)), "unknown case 'fast'"},
      {fmt::format("optimize {} --mount-tolerance 0.01", quoted(train)), "add mount to --robust"},
      {fmt::format("evaluate {} --clearance near", quoted(train)),
       "--clearance 'near': expected auto or a distance"},
  };
  for (const Case& c : cases) {
    const auto r = run_silosense(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
  }
}

}  // namespace
}  // namespace silosense::optimize

namespace silosense::optimize {
namespace {

// A side discharge whose gate is at `gate_deg`, with its /silo recording that gate.
std::string write_side_run_surfaces(const std::string& name, double gate_deg) {
  const std::string path = silosense::test::temp_path(name);
  io::SiloGeometry silo;
  silo.radius_m = testing::kRadius;
  silo.height_m = 1.0;
  io::Gate g;
  g.name = "side";
  g.shape = "circle";
  g.radius_m = 0.05;
  const double phi = gate_deg * std::numbers::pi / 180.0;
  g.center_x_m = 0.75 * testing::kRadius * std::cos(phi);
  g.center_y_m = 0.75 * testing::kRadius * std::sin(phi);
  silo.gates = {g};
  surface::SurfaceWriter w(path, name, "none", silo);
  for (double level : {0.35, 0.55}) {
    io::HeightField f = testing::make_field(testing::side_crater(level, 0.6, phi), "f", 60,
                                            testing::kRadius, false);
    w.write_frame(f, surface::FrameVolume{});
  }
  return path;
}

// The gate frame: a discharge through a gate at 90 degrees is turned so its crater lies on
// theta = 0; one at 0 degrees is used as written (bit for bit); the common gate direction is
// what the install drawing is turned by.
TEST(MemberSet, EachDischargeIsTurnedToItsGate) {
  const std::string at90 = write_side_run_surfaces("gate90.h5", 90.0);
  const std::string at0 = write_side_run_surfaces("gate0.h5", 0.0);
  MemberSetOptions o;
  const MemberSet set = load_members({at90, at0}, o);
  ASSERT_EQ(set.members.size(), 2u);
  EXPECT_NEAR(set.members[0].gate_theta_rad, std::numbers::pi / 2, 1e-12);
  EXPECT_FALSE(set.members[0].gate_on_axis);
  EXPECT_TRUE(set.members[0].gate_known);
  EXPECT_EQ(set.members[1].gate_theta_rad, 0.0);
  EXPECT_FALSE(set.gates_agree);
  EXPECT_EQ(set.silo_height_m, 1.0);
  const std::vector<io::HeightField> raw0 = surface::read_surface_file(at0);
  const auto& kept = set.members[1].fields[0].height_m;
  ASSERT_EQ(kept.size(), raw0[0].height_m.size());
  EXPECT_EQ(std::memcmp(kept.data(), raw0[0].height_m.data(), kept.size() * sizeof(double)), 0);
  // The turned crater: low on +x, high on +y, as the 0-degree discharge.
  const HeightSampler h = testing::bilinear_sampler();
  const io::HeightField& turned = set.members[0].fields[0];
  const io::HeightField& straight = set.members[1].fields[0];
  for (auto [x, y] : {std::pair{0.6, 0.0}, std::pair{0.0, 0.6}, std::pair{-0.5, 0.2}}) {
    EXPECT_NEAR(h(turned, x, y), h(straight, x, y), 0.02) << x << "," << y;
  }
  EXPECT_LT(h(turned, 0.6, 0.0), h(turned, 0.0, 0.6) - 0.1);
  // With the frame off the 90-degree discharge keeps its crater on +y.
  o.gate_frame = false;
  const MemberSet absolute = load_members({at90}, o);
  EXPECT_LT(h(absolute.members[0].fields[0], 0.0, 0.6), h(absolute.members[0].fields[0], 0.6, 0.0));
}

}  // namespace
}  // namespace silosense::optimize

namespace silosense::optimize {
namespace {

// Numbers that would give silent nonsense are refused with the option named (exit 2).
TEST(OptimizeCli, NonFiniteGateAnglesAndNegativeSeedsAreRefused) {
  const std::string train = write_side_run_surfaces("refuse.h5", 0.0);
  const auto nan_angles = silosense::test::run_silosense(fmt::format(
      "optimize {} --gate-angles 0,nan --sensors 1 -q", silosense::test::quoted(train)));
  EXPECT_EQ(nan_angles.code, 2);
  EXPECT_NE(nan_angles.err.find("--gate-angles: nan is not a finite number"), std::string::npos)
      << nan_angles.err;
  const auto negative = silosense::test::run_silosense(
      fmt::format("optimize {} --seed -3 --sensors 1 -q", silosense::test::quoted(train)));
  EXPECT_EQ(negative.code, 2);
  EXPECT_NE(negative.err.find("--seed"), std::string::npos) << negative.err;
}

}  // namespace
}  // namespace silosense::optimize
