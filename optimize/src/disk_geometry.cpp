#include "disk_geometry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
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

double circumcircle_excess(Vec2 a, Vec2 b, Vec2 c, Vec2 p) {
  // In-circle determinant, positive when p is strictly inside the circle through a, b, c (ccw).
  const double adx = a.x - p.x, ady = a.y - p.y;
  const double bdx = b.x - p.x, bdy = b.y - p.y;
  const double cdx = c.x - p.x, cdy = c.y - p.y;
  return (adx * adx + ady * ady) * (bdx * cdy - cdx * bdy) -
         (bdx * bdx + bdy * bdy) * (adx * cdy - cdx * ady) +
         (cdx * cdx + cdy * cdy) * (adx * bdy - bdx * ady);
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

std::vector<Triangle> delaunay(const std::vector<Vec2>& points) {
  const int n = static_cast<int>(points.size());
  double lo_x = points[0].x, hi_x = lo_x, lo_y = points[0].y, hi_y = lo_y;
  for (const Vec2& p : points) {
    lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x);
    lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  }
  const double span = std::max(hi_x - lo_x, hi_y - lo_y);
  const Vec2 mid{0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y)};
  // A super-triangle far enough out that its vertices never make a hull edge disappear.
  std::vector<Vec2> pts = points;
  const double big = 1e3 * span;
  pts.push_back(mid + Vec2{-big, -big});
  pts.push_back(mid + Vec2{big, -big});
  pts.push_back(mid + Vec2{0.0, big});
  std::vector<Triangle> tris{{n, n + 1, n + 2}};
  const double tol = 1e-12 * span * span * span * span;
  for (int p = 0; p < n; ++p) {
    std::map<std::pair<int, int>, int> boundary;  // directed edge -> count
    std::vector<Triangle> kept;
    kept.reserve(tris.size() + 2);
    for (const Triangle& t : tris) {
      if (circumcircle_excess(pts[t[0]], pts[t[1]], pts[t[2]], pts[p]) > tol) {
        for (int e = 0; e < 3; ++e) boundary[{t[e], t[(e + 1) % 3]}] += 1;
      } else {
        kept.push_back(t);
      }
    }
    for (const auto& [edge, count] : boundary) {
      // An edge shared by two removed triangles appears in both directions: interior, drop it.
      if (boundary.count({edge.second, edge.first}) != 0) continue;
      kept.push_back({edge.first, edge.second, p});
    }
    tris = std::move(kept);
  }
  std::vector<Triangle> out;
  for (const Triangle& t : tris) {
    if (t[0] < n && t[1] < n && t[2] < n) out.push_back(t);
  }
  return out;
}

}  // namespace silosense::optimize::detail
