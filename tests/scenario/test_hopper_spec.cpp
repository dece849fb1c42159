// Hopper and roof geometry: the [silo] keys read strictly (each error names its key, the range
// and the fix), and io/silo_shape.h's depth, bottom surface, volumes and mount heights against
// their closed forms.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "preset_text.h"
#include "silosense/io/errors.h"
#include "silosense/io/silo_shape.h"
#include "silosense/scenario/silo_run.h"

namespace scenario = silosense::scenario;
namespace io = silosense::io;
using ::testing::HasSubstr;

namespace {
constexpr double kPi = std::numbers::pi;

std::string hopper_text() { return silosense::dem::testing::preset_text("small_hopper"); }

void replace(std::string& text, const std::string& from, const std::string& to) {
  silosense::dem::testing::replace_once(text, from, to);
}

std::string problems_of(const std::string& text) {
  try {
    scenario::parse_silo_scenario(text, "case.toml");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(HopperSpec, PresetParsesIntoAHopperWithItsOutletAsTheOneGate) {
  const auto s = scenario::parse_silo_scenario(hopper_text(), "small_hopper.toml");
  const io::SiloGeometry& g = s.silo.geometry;
  ASSERT_TRUE(g.hopper);
  EXPECT_DOUBLE_EQ(g.hopper->half_angle_deg, 30.0);
  EXPECT_DOUBLE_EQ(g.hopper->outlet_radius_m, 0.045);
  ASSERT_EQ(g.gates.size(), 1u);
  EXPECT_EQ(g.gates[0].name, "outlet");
  EXPECT_EQ(g.gates[0].shape, "circle");
  EXPECT_NEAR(io::hopper_depth_m(g), 0.055 / std::tan(kPi / 6.0), 1e-12);
  const auto walls = scenario::silo_walls(s, 0.5);
  ASSERT_EQ(walls.size(), 3u);
  EXPECT_EQ(walls[1].name, "hopper");
}

TEST(HopperSpec, ErrorsNameTheKeyAndTheFix) {
  std::string t = hopper_text();
  replace(t, "hopper_outlet_diameter = 0.09",
          "hopper_outlet_r = 0.09\nhopper_outlet_diameter = 0.09");
  EXPECT_THAT(problems_of(t), HasSubstr("silo.hopper_outlet_r"));
  EXPECT_THAT(problems_of(t), HasSubstr("outside the floor circle"));
  EXPECT_THAT(problems_of(t), HasSubstr("move it inwards or make it smaller"));

  t = hopper_text();
  replace(t, "hopper_outlet_diameter = 0.09\n", "");
  EXPECT_THAT(problems_of(t), HasSubstr("silo.hopper_outlet_diameter"));
  EXPECT_THAT(problems_of(t), HasSubstr("missing"));

  t = hopper_text();
  replace(t, "hopper_half_angle_deg = 30.0", "hopper_half_angle_deg = 95.0");
  EXPECT_THAT(problems_of(t), HasSubstr("silo.hopper_half_angle_deg"));

  t = hopper_text();  // 5 deg: 0.63 m deep in a 0.4 m silo
  replace(t, "hopper_half_angle_deg = 30.0", "hopper_half_angle_deg = 5.0");
  EXPECT_THAT(problems_of(t), HasSubstr("deep, not less than silo.height"));
  EXPECT_THAT(problems_of(t), HasSubstr("make the silo taller"));

  t = hopper_text();
  replace(t, "method = \"pluviation\"", "method = \"radius_expansion\"");
  EXPECT_THAT(problems_of(t), HasSubstr("fill.method"));
  EXPECT_THAT(problems_of(t), HasSubstr("set fill.method = \"pluviation\""));

  t = hopper_text() + "\n[[gate]]\nshape = \"circle\"\ndiameter = 0.05\n";
  EXPECT_THAT(problems_of(t), HasSubstr("remove the [[gate]] tables"));

  t = hopper_text();
  replace(t, "hopper_half_angle_deg = 30.0\n", "");
  EXPECT_THAT(problems_of(t), HasSubstr("applies to a hopper bottom"));

  t = hopper_text();
  replace(t, "wall_material = \"wall\"", "wall_material = \"wall\"\nroof_angle_deg = 85.0");
  EXPECT_THAT(problems_of(t), HasSubstr("silo.roof_angle_deg"));
}

io::SiloGeometry hopper_silo(double r_outlet, double e) {
  io::SiloGeometry g;
  g.radius_m = 0.5;
  g.height_m = 2.0;
  g.hopper = io::Hopper{30.0, r_outlet, e, 0.0};
  return g;
}

// Reference: a frustum's volume pi h (a^2 + a b + b^2) / 3 (oblique ones too, by Cavalieri),
// exactly (to rounding).
TEST(SiloShape, VolumesAreTheFrustumPlusTheCylinder) {
  const io::SiloGeometry g = hopper_silo(0.1, 0.0);
  const double H = 0.4 / std::tan(kPi / 6.0);
  const double frustum = kPi * H * (0.01 + 0.05 + 0.25) / 3.0;
  EXPECT_NEAR(io::volume_below_m3(g, H), frustum, 1e-12);
  EXPECT_NEAR(io::volume_below_m3(g, H + 1.0), frustum + kPi * 0.25, 1e-12);
  EXPECT_NEAR(io::bottom_solid_volume_m3(g), kPi * 0.25 * H - frustum, 1e-12);
  io::SiloGeometry flat = g;
  flat.hopper.reset();
  EXPECT_DOUBLE_EQ(io::volume_below_m3(flat, 1.0), kPi * 0.25);
  EXPECT_DOUBLE_EQ(io::bottom_solid_volume_m3(flat), 0.0);
}

// The bottom surface's integral over the disc equals bottom_solid_volume_m3 (midpoint rule on a
// 1 mm grid: within 0.2 %), centric and eccentric; it is 0 over the outlet and H at the wall.
TEST(SiloShape, BottomSurfaceIntegratesToTheSolidUnderIt) {
  for (double e : {0.0, 0.25}) {
    const io::SiloGeometry g = hopper_silo(0.1, e);
    const double H = io::hopper_depth_m(g);
    EXPECT_DOUBLE_EQ(io::bottom_height_at(g, e, 0.0), 0.0);
    EXPECT_NEAR(io::bottom_height_at(g, -0.5, 0.0), H, 1e-12);
    EXPECT_NEAR(io::bottom_height_at(g, 0.0, 0.5), H, 1e-12);
    const double h = 0.001;
    double sum = 0.0;
    for (double x = -0.5 + h / 2; x < 0.5; x += h)
      for (double y = -0.5 + h / 2; y < 0.5; y += h)
        if (x * x + y * y <= 0.25) sum += io::bottom_height_at(g, x, y) * h * h;
    EXPECT_NEAR(sum, io::bottom_solid_volume_m3(g), 2e-3 * io::bottom_solid_volume_m3(g))
        << "outlet at x = " << e;
  }
}

TEST(SiloShape, RoofMountHeight) {
  io::SiloGeometry g;
  g.radius_m = 1.0;
  g.height_m = 3.0;
  EXPECT_DOUBLE_EQ(io::mount_height_at(g, 0.3, 0.4), 3.0);  // flat lid
  g.roof_angle_deg = 30.0;
  EXPECT_NEAR(io::mount_height_at(g, 0.3, 0.4), 3.0 + 0.5 * std::tan(kPi / 6.0), 1e-12);
  EXPECT_NEAR(io::mount_height_at(g, 0.0, 0.0), 3.0 + std::tan(kPi / 6.0), 1e-12);
  EXPECT_DOUBLE_EQ(io::mount_height_at(g, 1.0, 0.0), 3.0);  // at the eaves
}

}  // namespace
