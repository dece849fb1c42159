// The silo's wall meshes (io/wall_mesh.h): each piece where the geometry puts it, with the area
// the geometry gives it. Reference: the analytic areas of a cylinder, a disc less its gate, a
// cone's lateral surface, a polygon of n sides standing for a circle (area n/2 r^2 sin(2 pi/n)).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "silosense/io/silo_shape.h"
#include "silosense/io/wall_mesh.h"

namespace silosense::io {
namespace {

constexpr double kPi = std::numbers::pi;

double area(const WallMesh& m) {
  double a = 0.0;
  for (const auto& t : m.triangles) {
    const Vec3 &p = m.points[t[0]], &q = m.points[t[1]], &r = m.points[t[2]];
    const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                         u[0] * v[1] - u[1] * v[0]};
    a += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  }
  return a;
}

std::map<std::string, WallMesh> by_name(const std::vector<WallMesh>& v) {
  std::map<std::string, WallMesh> m;
  for (const auto& w : v) m[w.name] = w;
  return m;
}

// The n-gon's area over the circle's: its sides are chords.
double polygon_ratio(int n) { return n / (2.0 * kPi) * std::sin(2.0 * kPi / n); }

TEST(WallMesh, FlatSiloHasItsWallFloorLessTheGateAndTheCover) {
  SiloGeometry s{.radius_m = 0.3, .height_m = 1.0, .floor_z_m = 0.0};
  s.gates.push_back({.name = "centre", .size_x_m = 0.1, .size_y_m = 0.08, .open_time_s = 0.5});
  const auto m = by_name(silo_wall_meshes(s, 96));
  ASSERT_EQ(m.size(), 3u);
  // Lateral area of the 96-sided prism: perimeter x height.
  EXPECT_NEAR(area(m.at("wall")), 96 * 2 * 0.3 * std::sin(kPi / 96) * 1.0, 1e-9);
  EXPECT_NEAR(area(m.at("floor")), kPi * 0.09 * polygon_ratio(96) - 0.008, 1e-9);
  EXPECT_NEAR(area(m.at("gate_centre")), 0.008, 1e-12);
  EXPECT_EQ(m.at("gate_centre").hidden_from_s, 0.5);
  EXPECT_TRUE(std::isinf(m.at("wall").hidden_from_s));
}

TEST(WallMesh, HopperRunsFromTheOutletToTheWallsFootAndTheRoofToItsApex) {
  SiloGeometry s{.radius_m = 0.2, .height_m = 0.8, .floor_z_m = 0.1};
  s.hopper = Hopper{.half_angle_deg = 30.0, .outlet_radius_m = 0.04, .outlet_x_m = 0.05};
  s.gates.push_back({.name = "outlet", .shape = "circle", .center_x_m = 0.05, .radius_m = 0.04});
  s.roof_angle_deg = 20.0;
  const double depth = hopper_depth_m(s);
  ASSERT_GT(depth, 0.0);
  const auto m = by_name(silo_wall_meshes(s, 96));
  ASSERT_TRUE(m.count("hopper") && m.count("roof") && m.count("wall"));
  double zmin = 1e9, zmax = -1e9;
  for (const auto& p : m.at("wall").points) {
    zmin = std::min(zmin, p[2]);
    zmax = std::max(zmax, p[2]);
  }
  EXPECT_NEAR(zmin, 0.1 + depth, 1e-12);  // the cylinder starts at the transition
  EXPECT_NEAR(zmax, 0.9, 1e-12);
  // The hopper's bottom ring is the outlet circle, its top ring the wall's foot.
  const auto& h = m.at("hopper").points;
  for (std::size_t k = 0; k < h.size(); ++k) {
    const bool bottom = k % 2 == 0;
    const double cx = bottom ? 0.05 : 0.0, r = bottom ? 0.04 : 0.2;
    EXPECT_NEAR(std::hypot(h[k][0] - cx, h[k][1]), r, 1e-12);
    EXPECT_NEAR(h[k][2], bottom ? 0.1 : 0.1 + depth, 1e-12);
  }
  // The roof: a cone from the eaves to the apex at height + R tan(angle); its lateral area
  // pi R slant, the 96-gon's a little less.
  const double rise = 0.2 * std::tan(20.0 * kPi / 180.0);
  double apex = 0.0;
  for (const auto& p : m.at("roof").points) apex = std::max(apex, p[2]);
  EXPECT_NEAR(apex, 0.9 + rise, 1e-12);
  EXPECT_NEAR(area(m.at("roof")), kPi * 0.2 * std::hypot(0.2, rise), 0.002 * area(m.at("roof")));
  // Under a hopper the floor is the outlet's plane: nothing is left once the outlet is cut, and
  // the outlet's cover is the outlet.
  EXPECT_LT(m.count("floor") ? area(m.at("floor")) : 0.0, 1e-6);
  EXPECT_NEAR(area(m.at("gate_outlet")), kPi * 0.0016, 0.01 * kPi * 0.0016);
}

}  // namespace
}  // namespace silosense::io
