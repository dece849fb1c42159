#include "disk_geometry.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace silosense::optimize::detail {
namespace {

// Signed area of triangle (origin, a, b) inside the disk of radius r.
double triangle_disk_area(Vec2 a, Vec2 b, double r) {
  const Vec2 d = b - a;
  const double qa = dot(d, d);
  if (qa <= 0.0) return 0.0;
  // |a + t d|^2 = r^2, roots within (0, 1) split the edge.
  const double qb = 2.0 * dot(a, d);
  const double qc = dot(a, a) - r * r;
  double cuts[4] = {0.0, 0.0, 0.0, 1.0};
  int n = 1;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc > 0.0) {
    const double s = std::sqrt(disc);
    for (double t : {(-qb - s) / (2.0 * qa), (-qb + s) / (2.0 * qa)}) {
      if (t > 0.0 && t < 1.0) cuts[n++] = t;
    }
  }
  cuts[n++] = 1.0;
  double area = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    const Vec2 p = a + cuts[i] * d;
    const Vec2 q = a + cuts[i + 1] * d;
    const Vec2 mid = 0.5 * (p + q);
    if (dot(mid, mid) <= r * r) {
      area += 0.5 * cross(p, q);
    } else {
      area += 0.5 * r * r * std::atan2(cross(p, q), dot(p, q));
    }
  }
  return area;
}

}  // namespace

double polygon_disk_area(const std::vector<Vec2>& polygon, double radius) {
  double area = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    area += triangle_disk_area(polygon[i], polygon[(i + 1) % polygon.size()], radius);
  }
  return area;
}

std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& polygon, Vec2 normal, double offset) {
  std::vector<Vec2> out;
  out.reserve(polygon.size() + 1);
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2 p = polygon[i];
    const Vec2 q = polygon[(i + 1) % polygon.size()];
    const double dp = dot(p, normal) - offset;
    const double dq = dot(q, normal) - offset;
    if (dp <= 0.0) out.push_back(p);
    if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) {
      out.push_back(p + (dp / (dp - dq)) * (q - p));
    }
  }
  return out;
}

std::vector<double> voronoi_areas_in_disk(const std::vector<Vec2>& sites, double radius) {
  const std::size_t n = sites.size();
  const double tiny = 1e-9 * radius;
  const double box = 2.0 * radius;
  std::vector<double> areas(n, 0.0);
  std::vector<bool> done(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (done[i]) continue;
    std::vector<std::size_t> twins{i};
    std::vector<Vec2> cell{{-box, -box}, {box, -box}, {box, box}, {-box, box}};
    for (std::size_t j = 0; j < n && !cell.empty(); ++j) {
      if (j == i) continue;
      const Vec2 d = sites[j] - sites[i];
      if (std::sqrt(dot(d, d)) < tiny) {
        twins.push_back(j);
        continue;
      }
      // Points closer to site i than to site j: dot(p, d) <= dot(midpoint, d).
      cell = clip_half_plane(cell, d, dot(0.5 * (sites[i] + sites[j]), d));
    }
    const double area = cell.size() >= 3 ? polygon_disk_area(cell, radius) : 0.0;
    for (std::size_t t : twins) {
      areas[t] = area / static_cast<double>(twins.size());
      done[t] = true;
    }
  }
  return areas;
}

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// The kernel with an in-circle test that says "outside" for a point within `tolerance` of the
// circle. Rings placed with cos/sin (sensor rings, the TIN's wall ring) are cocircular up to
// rounding; with this test CGAL never flips an edge for such a tie, so a tie keeps the edges of
// the points inserted first, in index order, whatever the rounding says.
struct RoundingTolerantKernel : Kernel {
  struct Side_of_oriented_circle_2 {
    double tolerance;
    CGAL::Oriented_side operator()(const Point_2& a, const Point_2& b, const Point_2& c,
                                   const Point_2& p) const {
      // Positive when p is inside the circle through a, b, c (counter-clockwise).
      const double adx = a.x() - p.x(), ady = a.y() - p.y();
      const double bdx = b.x() - p.x(), bdy = b.y() - p.y();
      const double cdx = c.x() - p.x(), cdy = c.y() - p.y();
      const double det = (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) -
                         (bdx * bdx + bdy * bdy) * (adx * cdy - cdx * ady) +
                         (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
      return det > tolerance ? CGAL::ON_POSITIVE_SIDE : CGAL::ON_NEGATIVE_SIDE;
    }
  };
  double tolerance = 0.0;
  Side_of_oriented_circle_2 side_of_oriented_circle_2_object() const { return {tolerance}; }
};

}  // namespace

std::vector<Triangle> delaunay(const std::vector<Vec2>& points) {
  using Vertex = CGAL::Triangulation_vertex_base_with_info_2<int, RoundingTolerantKernel>;
  using Tds = CGAL::Triangulation_data_structure_2<Vertex>;
  using Delaunay = CGAL::Delaunay_triangulation_2<RoundingTolerantKernel, Tds>;
  double lo_x = points[0].x, hi_x = lo_x, lo_y = points[0].y, hi_y = lo_y;
  std::vector<std::pair<Kernel::Point_2, int>> sites;
  sites.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec2& p = points[i];
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
    sites.emplace_back(Kernel::Point_2(p.x, p.y), static_cast<int>(i));
  }
  const double span = std::max(hi_x - lo_x, hi_y - lo_y);
  RoundingTolerantKernel kernel;
  kernel.tolerance = 1e-12 * span * span * span * span;  // the determinant scales as length^4
  Delaunay dt(kernel);
  for (const auto& [point, index] : sites) {  // in index order: that order breaks the ties
    const std::size_t before = dt.number_of_vertices();
    const auto v = dt.insert(point);
    if (dt.number_of_vertices() > before) v->info() = index;  // a coincident point keeps the first
  }
  std::vector<Triangle> out;
  out.reserve(static_cast<std::size_t>(dt.number_of_faces()));
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    Triangle t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    // Lowest index first (a rotation keeps the counter-clockwise order), then sorted: the result
    // and the order callers sum over do not depend on CGAL's internal face order.
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    out.push_back(t);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace silosense::optimize::detail
