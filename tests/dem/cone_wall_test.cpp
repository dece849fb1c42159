// ConeWall: distances and normals against the analytic geometry of a right cone (exact) and of
// an oblique cone (the true distance found by brute-force search over the surface).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silosense/dem/wall.h"

namespace silosense::dem {
namespace {

PreparedWall prepare(const ConeWall& cone) {
  io::Problems problems;
  PreparedWall w(WallSpec{"hopper", cone, "m", std::nullopt}, 0, problems);
  EXPECT_TRUE(problems.empty());
  return w;
}

// A right hopper: outlet radius 0.05 at z = 0, radius 0.25 at z = 0.2 (half-angle 45 deg).
TEST(ConeWall, RightConeDistanceIsThePerpendicularToTheSlantLine) {
  const PreparedWall w = prepare(ConeWall{0, 0, 0.05, 0.0, 0, 0, 0.25, 0.2});
  const double a = std::numbers::pi / 4.0;
  // On the axis at z = 0.1 the section radius is 0.15; distance (0.15 - 0) cos 45.
  const WallProximity q = w.proximity(Vec3(0.0, 0.0, 0.1));
  ASSERT_TRUE(q.near);
  EXPECT_NEAR(q.distance, 0.15 * std::cos(a), 1e-14);
  const Vec3 p(0.1, 0.0, 0.1);
  const WallProximity r = w.proximity(p);
  EXPECT_NEAR(r.distance, 0.05 * std::cos(a), 1e-14);
  // The normal points inwards and up, at the half-angle from the horizontal.
  EXPECT_NEAR(r.normal.x(), -std::cos(a), 1e-14);
  EXPECT_NEAR(r.normal.z(), std::sin(a), 1e-14);
  // The foot p - distance * normal lies on the cone: its radius equals the section radius.
  const Vec3 foot = p - r.distance * r.normal;
  EXPECT_NEAR(std::hypot(foot.x(), foot.y()), 0.05 + foot.z(), 1e-14);
}

// Beyond its ends the nearest point is a rim: above the top of a shallow cone the corner where
// the cylinder meets it (a grain falling past the corner touches it before its centre crosses
// the top), below the bottom the outlet's edge. Far beyond, the wall is not near.
TEST(ConeWall, BeyondTheEndsTheRimsAreNearest) {
  const PreparedWall w = prepare(ConeWall{0, 0, 0.05, 0.0, 0, 0, 0.25, 0.2});
  const WallProximity top = w.proximity(Vec3(0.24, 0.0, 0.215));
  ASSERT_TRUE(top.near);
  EXPECT_NEAR(top.distance, std::hypot(0.01, 0.015), 1e-14);
  EXPECT_FALSE(w.proximity(Vec3(0.0, 0.0, 0.5)).near);
  // A shallow cone (60 deg): a grain 9 mm inside the wall circle, its centre 0.3 mm above the
  // top, is 4.5 mm from the slant surface, whose foot lies below the top.
  const PreparedWall shallow =
      prepare(ConeWall{0, 0, 0.045, 0.0, 0, 0, 0.1, 0.055 / std::sqrt(3.0)});
  const double zt = 0.055 / std::sqrt(3.0);
  const WallProximity q0 = shallow.proximity(Vec3(0.091, 0.0, zt + 0.0003));
  ASSERT_TRUE(q0.near);
  EXPECT_LT(q0.distance, 0.0085);
  // Below the outlet: distance to the rim circle (r = 0.05 at z = 0).
  const WallProximity q = w.proximity(Vec3(0.04, 0.0, -0.01));
  ASSERT_TRUE(q.near);
  EXPECT_NEAR(q.distance, std::hypot(0.01, 0.01), 1e-14);
  EXPECT_NEAR(q.normal.x(), -std::sqrt(0.5), 1e-14);
  EXPECT_NEAR(q.normal.z(), -std::sqrt(0.5), 1e-14);
}

// Oblique: outlet radius 0.04 centred at x = 0.1 at z = 0, top radius 0.25 on the axis at
// z = 0.3. The true distance is the minimum over surface points; -F/|grad F| must match it to
// within 1 % of the distance for points within a grain radius (5 mm) of the wall.
TEST(ConeWall, ObliqueConeDistanceMatchesBruteForceNearTheWall) {
  const ConeWall c{0.1, 0.0, 0.04, 0.0, 0.0, 0.0, 0.25, 0.3};
  const PreparedWall w = prepare(c);
  auto surface = [&](double s, double phi) {
    const double r = c.bottom_radius + s * (c.top_radius - c.bottom_radius);
    return Vec3(c.bottom_x + s * (c.top_x - c.bottom_x) + r * std::cos(phi),
                c.bottom_y + s * (c.top_y - c.bottom_y) + r * std::sin(phi), s * 0.3);
  };
  for (double phi0 : {0.0, 1.0, 2.0, 3.0, 4.5}) {
    for (double s0 : {0.2, 0.5, 0.8}) {
      // A point 5 mm inside the wall along the inward normal of the proximity.
      const Vec3 on = surface(s0, phi0);
      const WallProximity at = w.proximity(on);
      EXPECT_NEAR(at.distance, 0.0, 1e-12);
      const Vec3 p = on + 0.005 * at.normal;
      const WallProximity q = w.proximity(p);
      double best = 1e9;
      for (int i = 0; i <= 600; ++i)
        for (int j = 0; j < 600; ++j) {
          const double s = s0 - 0.05 + 0.1 * i / 600.0;
          const double phi = phi0 - 0.1 + 0.2 * j / 600.0;
          best = std::min(best, (surface(s, phi) - p).norm());
        }
      EXPECT_NEAR(q.distance, best, 0.01 * best) << "phi " << phi0 << " s " << s0;
    }
  }
}

TEST(ConeWall, OverhangingAxisIsRejected) {
  io::Problems problems;
  PreparedWall w(WallSpec{"hopper", ConeWall{0.3, 0, 0.05, 0.0, 0, 0, 0.25, 0.2}, "m", {}}, 0,
                 problems);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.lines().front().find("overhang"), std::string::npos);
}

}  // namespace
}  // namespace silosense::dem
