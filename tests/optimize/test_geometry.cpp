// Exact disk geometry: polygon areas clipped to the disk, Voronoi cells, Delaunay.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "disk_geometry.h"

namespace silosense::optimize::detail {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(PolygonDiskArea, SquareInsideDiskIsTheSquare) {
  const std::vector<Vec2> sq{{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}};
  EXPECT_NEAR(polygon_disk_area(sq, 1.0), 0.36, 1e-14);
}

TEST(PolygonDiskArea, BoxAroundDiskIsTheDisk) {
  const std::vector<Vec2> sq{{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
  EXPECT_NEAR(polygon_disk_area(sq, 0.8), kPi * 0.64, 1e-13);
}

TEST(PolygonDiskArea, HalfPlaneAndCircularSegment) {
  // x >= 0.5 of the unit disk: a segment of area acos(d) - d sqrt(1 - d^2).
  const std::vector<Vec2> box{{0.5, -2}, {2, -2}, {2, 2}, {0.5, 2}};
  const double d = 0.5;
  EXPECT_NEAR(polygon_disk_area(box, 1.0), std::acos(d) - d * std::sqrt(1 - d * d), 1e-13);
}

TEST(ClipHalfPlane, KeepsTheLowerHalf) {
  const std::vector<Vec2> sq{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const auto half = clip_half_plane(sq, {0.0, 1.0}, 0.0);
  EXPECT_NEAR(polygon_disk_area(half, 10.0), 2.0, 1e-14);
}

TEST(Voronoi, OppositePairSplitsTheDiskInHalves) {
  const auto a = voronoi_areas_in_disk({{0.5, 0.0}, {-0.5, 0.0}}, 0.8);
  EXPECT_NEAR(a[0], 0.5 * kPi * 0.64, 1e-13);
  EXPECT_NEAR(a[1], 0.5 * kPi * 0.64, 1e-13);
}

TEST(Voronoi, AreasSumToTheDiskAndTwinsShare) {
  const std::vector<Vec2> sites{{0.1, 0.2}, {-0.4, 0.3}, {0.5, -0.5}, {0.0, -0.1}, {0.1, 0.2}};
  const auto a = voronoi_areas_in_disk(sites, 0.8);
  double total = 0.0;
  for (double v : a) total += v;
  EXPECT_NEAR(total, kPi * 0.64, 1e-12);
  EXPECT_DOUBLE_EQ(a[0], a[4]);
}

TEST(Voronoi, SingleSiteOwnsTheDisk) {
  EXPECT_NEAR(voronoi_areas_in_disk({{0.7, 0.1}}, 0.8)[0], kPi * 0.64, 1e-13);
}

TEST(Delaunay, CoversTheHullOfARingWithInteriorPoints) {
  std::vector<Vec2> pts{{0.1, 0.1}, {-0.3, 0.2}, {0.4, -0.2}};
  const int ring = 72;
  for (int j = 0; j < ring; ++j) {
    const double t = 2 * kPi * (j + 0.5) / ring;
    pts.push_back({std::cos(t), std::sin(t)});
  }
  double area = 0.0;
  for (const Triangle& t : delaunay(pts)) {
    const double a = 0.5 * cross(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]);
    EXPECT_GT(a, 0.0);
    area += a;
  }
  EXPECT_NEAR(area, 0.5 * ring * std::sin(2 * kPi / ring), 1e-12);
}

TEST(Delaunay, RingOnlyIsTriangulated) {
  std::vector<Vec2> pts;
  for (int j = 0; j < 16; ++j)
    pts.push_back({std::cos(2 * kPi * j / 16), std::sin(2 * kPi * j / 16)});
  double area = 0.0;
  for (const Triangle& t : delaunay(pts))
    area += 0.5 * cross(pts[t[1]] - pts[t[0]], pts[t[2]] - pts[t[0]]);
  EXPECT_NEAR(area, 8.0 * std::sin(2 * kPi / 16), 1e-12);
}

}  // namespace
}  // namespace silosense::optimize::detail
