#pragma once
// Plane geometry on the silo floor, the disk of radius R about the origin: exact areas of convex
// polygons clipped to the disk, Voronoi cells of the sensors inside it, and the Delaunay
// triangulation (CGAL) for the TIN estimator. Sizes are tens of points, so clarity beats speed.
#include <array>
#include <vector>

namespace silosense::optimize::detail {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }

// Area of (convex or not, counter-clockwise) polygon intersected with the disk |p| <= R. Exact:
// each edge contributes the signed area of triangle (origin, a, b) inside the disk, split where
// the edge crosses the circle into straight pieces and circular sectors.
double polygon_disk_area(const std::vector<Vec2>& polygon, double radius);

// Keeps the part of a convex polygon where dot(p, normal) <= offset (Sutherland-Hodgman).
std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& polygon, Vec2 normal, double offset);

// Area of each site's Voronoi cell inside the disk. Coincident sites (closer than 1e-9 R) share
// their common cell equally. The areas sum to pi R^2.
std::vector<double> voronoi_areas_in_disk(const std::vector<Vec2>& sites, double radius);

using Triangle = std::array<int, 3>;  // counter-clockwise vertex indices
// Delaunay triangulation of the points, which must span a 2D region: CGAL's
// Delaunay_triangulation_2 (exact orientation tests, so the convex hull is always covered).
// Points cocircular up to rounding (1e-12 of the span^4 in the in-circle determinant: the TIN's
// wall ring, sensor rings) keep the edges of the points inserted first, in index order, as the
// earlier Bowyer-Watson did. Triangles are counter-clockwise, lowest index first, in sorted
// order. Coincident points share one vertex, with the first one's index.
std::vector<Triangle> delaunay(const std::vector<Vec2>& points);

}  // namespace silosense::optimize::detail
