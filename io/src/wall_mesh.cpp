#include "silosense/io/wall_mesh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "silosense/io/silo_shape.h"

namespace silosense::io {

namespace {

using Point2 = std::array<double, 2>;
using Polygon = std::vector<Point2>;  // convex, counter-clockwise

// Signed distance-like value: > 0 when p lies left of the directed line a -> b.
double side(const Point2& a, const Point2& b, const Point2& p) {
  return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
}

// The part of a convex polygon on one side of the line a -> b (left when keep_left), by one
// Sutherland-Hodgman step; convex in, convex out.
Polygon clip(const Polygon& poly, const Point2& a, const Point2& b, bool keep_left) {
  Polygon out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& p = poly[i];
    const Point2& q = poly[(i + 1) % n];
    const double sp = keep_left ? side(a, b, p) : -side(a, b, p);
    const double sq = keep_left ? side(a, b, q) : -side(a, b, q);
    if (sp >= 0) out.push_back(p);
    if ((sp > 0 && sq < 0) || (sp < 0 && sq > 0)) {
      const double t = sp / (sp - sq);
      out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
    }
  }
  return out;
}

double area(const Polygon& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2& p = poly[i];
    const Point2& q = poly[(i + 1) % poly.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a;
}

// `poly` less the convex `hole`, as disjoint convex pieces: the part outside the hole's first
// edge, then of what is left the part outside its second edge, and so on; what remains at the
// end lies inside the hole and is dropped.
std::vector<Polygon> subtract(const Polygon& poly, const Polygon& hole, double min_area) {
  std::vector<Polygon> pieces;
  Polygon rest = poly;
  for (std::size_t k = 0; k < hole.size() && rest.size() >= 3; ++k) {
    const Point2& a = hole[k];
    const Point2& b = hole[(k + 1) % hole.size()];
    Polygon outside = clip(rest, a, b, false);
    if (outside.size() >= 3 && area(outside) > min_area) pieces.push_back(std::move(outside));
    rest = clip(rest, a, b, true);
  }
  return pieces;
}

Polygon intersect(Polygon poly, const Polygon& convex) {
  for (std::size_t k = 0; k < convex.size() && poly.size() >= 3; ++k)
    poly = clip(poly, convex[k], convex[(k + 1) % convex.size()], true);
  return poly;
}

Polygon circle(double cx, double cy, double r, int segments) {
  Polygon p;
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    p.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return p;
}

Polygon gate_polygon(const Gate& g, int segments) {
  if (g.shape == "circle") return circle(g.center_x_m, g.center_y_m, g.radius_m, segments);
  const double hx = 0.5 * g.size_x_m, hy = 0.5 * g.size_y_m;
  return {{g.center_x_m - hx, g.center_y_m - hy},
          {g.center_x_m + hx, g.center_y_m - hy},
          {g.center_x_m + hx, g.center_y_m + hy},
          {g.center_x_m - hx, g.center_y_m + hy}};
}

// Appends convex polygons at height z as triangle fans, facing up.
void add_fans(WallMesh& m, const std::vector<Polygon>& polys, double z) {
  for (const auto& poly : polys) {
    const auto first = static_cast<std::int64_t>(m.points.size());
    for (const auto& p : poly) m.points.push_back({p[0], p[1], z});
    for (std::size_t k = 1; k + 1 < poly.size(); ++k)
      m.triangles.push_back(
          {first, first + static_cast<std::int64_t>(k), first + static_cast<std::int64_t>(k + 1)});
  }
}

}  // namespace

WallMesh frustum_mesh(const std::string& name, double center_x, double center_y, double z0,
                      double r0, double z1, double r1, int segments) {
  WallMesh m;
  m.name = name;
  const Polygon bottom = circle(center_x, center_y, r0, segments);
  const Polygon top = circle(center_x, center_y, r1, segments);
  for (int k = 0; k < segments; ++k) {
    m.points.push_back({bottom[k][0], bottom[k][1], z0});
    m.points.push_back({top[k][0], top[k][1], z1});
  }
  for (std::int64_t k = 0; k < segments; ++k) {
    const std::int64_t b0 = 2 * k, t0 = 2 * k + 1;
    const std::int64_t b1 = 2 * ((k + 1) % segments), t1 = b1 + 1;
    m.triangles.push_back({b0, b1, t1});
    m.triangles.push_back({b0, t1, t0});
  }
  return m;
}

std::vector<WallMesh> silo_wall_meshes(const SiloGeometry& silo, int segments) {
  segments = std::max(segments, 8);
  const double R = silo.radius_m, z = silo.floor_z_m;
  std::vector<WallMesh> out;
  const double depth = hopper_depth_m(silo);
  out.push_back(frustum_mesh("wall", 0.0, 0.0, z + depth, R, z + silo.height_m, R, segments));
  if (silo.hopper) {
    // From the outlet circle up to the wall's foot; an eccentric outlet makes it oblique.
    const Hopper& h = *silo.hopper;
    WallMesh m = frustum_mesh("hopper", 0.0, 0.0, z, h.outlet_radius_m, z + depth, R, segments);
    for (std::size_t k = 0; k < m.points.size(); k += 2) {
      m.points[k][0] += h.outlet_x_m;
      m.points[k][1] += h.outlet_y_m;
    }
    out.push_back(std::move(m));
  }
  if (silo.roof_angle_deg > 0.0) {
    const double eaves = z + silo.height_m;
    const double apex = eaves + R * std::tan(silo.roof_angle_deg * std::numbers::pi / 180.0);
    out.push_back(frustum_mesh("roof", 0.0, 0.0, eaves, R, apex, 0.0, segments));
  }

  // The floor: the disk, then each gate's opening cut from every piece so far. Slivers far
  // below a grid cell of the smallest gate are dropped.
  // Under a hopper the floor is the outlet's plane only: its disk is the outlet.
  // (with the circle of the outlet gate's polygon, so that cutting it leaves no sliver).
  const Polygon disk = silo.hopper
                           ? circle(silo.hopper->outlet_x_m, silo.hopper->outlet_y_m,
                                    silo.hopper->outlet_radius_m, std::max(segments / 2, 16))
                           : circle(0.0, 0.0, R, segments);
  const double min_area = 1e-12 * R * R;
  std::vector<Polygon> floor{disk};
  std::vector<Polygon> covers;
  for (const auto& gate : silo.gates) {
    const Polygon hole = gate_polygon(gate, std::max(segments / 2, 16));
    std::vector<Polygon> next;
    for (const auto& piece : floor)
      for (auto& p : subtract(piece, hole, min_area)) next.push_back(std::move(p));
    floor = std::move(next);
    covers.push_back(intersect(hole, disk));
  }
  WallMesh f;
  f.name = "floor";
  add_fans(f, floor, z);
  out.push_back(std::move(f));
  for (std::size_t i = 0; i < silo.gates.size(); ++i) {
    WallMesh c;
    c.name = "gate_" + silo.gates[i].name;
    c.hidden_from_s = silo.gates[i].open_time_s;
    if (covers[i].size() >= 3) add_fans(c, {covers[i]}, z);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace silosense::io
