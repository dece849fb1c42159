#pragma once
// Exact geometry of the sensor queries on spheres: footprint regions clipped to the wall, the
// nearest point of a sphere inside a cone, and a ray traced through the column grid.
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "column_grid.h"
#include "silosense/surface/particle_bed.h"

namespace silosense::surface::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The intersection of a disc (centre cx, cy, radius r) with the wall disc (centre 0, radius R).
struct DiscPair {
  double cx, cy, r, wall;

  bool in_disc(double x, double y) const {
    return std::hypot(x - cx, y - cy) <= r * (1.0 + 1e-12) + 1e-15;
  }
  bool in_wall(double x, double y) const { return std::hypot(x, y) <= wall * (1.0 + 1e-12); }
  bool empty() const { return std::hypot(cx, cy) > r + wall; }

  // The point of the region nearest to (x, y): the region is convex, so this is the projection
  // onto one disc when it lands in the other, else the nearer corner of the two circles.
  std::array<double, 2> nearest(double x, double y) const {
    if (in_disc(x, y) && in_wall(x, y)) return {x, y};
    const auto onto = [](double px, double py, double ox, double oy, double rad) {
      const double dx = px - ox, dy = py - oy, d = std::hypot(dx, dy);
      return d > 0.0 ? std::array<double, 2>{ox + rad * dx / d, oy + rad * dy / d}
                     : std::array<double, 2>{ox, oy};
    };
    const auto a = in_disc(x, y) ? std::array<double, 2>{x, y} : onto(x, y, cx, cy, r);
    if (in_wall(a[0], a[1])) return a;
    const auto b = in_wall(x, y) ? std::array<double, 2>{x, y} : onto(x, y, 0.0, 0.0, wall);
    if (in_disc(b[0], b[1])) return b;
    const double d = std::hypot(cx, cy);
    const double along = (wall * wall - r * r + d * d) / (2.0 * d);
    const double h = std::sqrt(std::max(0.0, wall * wall - along * along));
    const double ux = cx / d, uy = cy / d;
    const std::array<double, 2> p{along * ux - h * uy, along * uy + h * ux};
    const std::array<double, 2> q{along * ux + h * uy, along * uy - h * ux};
    return std::hypot(p[0] - x, p[1] - y) <= std::hypot(q[0] - x, q[1] - y) ? p : q;
  }
  std::optional<std::array<double, 2>> any_point() const {
    if (empty()) return std::nullopt;
    return nearest(cx, cy);
  }
};

struct ConeHit {
  std::array<double, 3> point;
  double distance_m;
};

// Nearest point of sphere s inside the downward cone (apex a, half-angle alpha). When the centre
// direction is inside the cone it is the sphere point towards the apex; otherwise the distance
// along a cone generator falls as its projection on the centre grows, so the nearest point lies on
// the generator in the plane of the axis and the centre.
inline std::optional<ConeHit> nearest_in_cone(const std::array<double, 3>& a, double alpha,
                                              const Sphere& s) {
  const double vx = s.x - a[0], vy = s.y - a[1], vz = s.z - a[2];
  const double d = std::sqrt(vx * vx + vy * vy + vz * vz);
  if (d <= s.r) return ConeHit{{a[0], a[1], a[2]}, 0.0};
  const double theta = std::acos(std::clamp(-vz / d, -1.0, 1.0));
  if (theta <= alpha) {
    const double f = (d - s.r) / d;
    return ConeHit{{a[0] + f * vx, a[1] + f * vy, a[2] + f * vz}, d - s.r};
  }
  const double delta = theta - alpha;
  if (delta >= std::acos(0.0)) return std::nullopt;
  const double disc = s.r * s.r - d * d * std::sin(delta) * std::sin(delta);
  if (disc < 0.0) return std::nullopt;
  const double t = d * std::cos(delta) - std::sqrt(disc);
  const double hxy = std::hypot(vx, vy);
  const double ux = std::sin(alpha) * vx / hxy, uy = std::sin(alpha) * vy / hxy;
  const double uz = -std::cos(alpha);
  return ConeHit{{a[0] + t * ux, a[1] + t * uy, a[2] + t * uz}, t};
}

// First ray parameter t >= 0 where o + t u enters sphere s (u a unit vector); nullopt on a miss.
inline std::optional<double> ray_sphere(const std::array<double, 3>& o,
                                        const std::array<double, 3>& u, const Sphere& s) {
  const double wx = o[0] - s.x, wy = o[1] - s.y, wz = o[2] - s.z;
  const double b = wx * u[0] + wy * u[1] + wz * u[2];
  const double c = wx * wx + wy * wy + wz * wz - s.r * s.r;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t >= 0.0) return t;
  return c <= 0.0 ? std::optional<double>(0.0) : std::nullopt;  // origin inside the sphere
}

// Walks the columns the ray crosses in order (Amanatides & Woo, Eurographics 1987). A sphere is
// listed in every column it overlaps, so the nearest hit inside the current column is final.
inline std::optional<RayHit> cast_ray(const std::array<double, 3>& o,
                                      const std::array<double, 3>& u, double wall,
                                      const std::vector<Sphere>& spheres, const ColumnGrid& grid) {
  if (!(u[2] < 0.0)) return std::nullopt;
  const double t_floor = -o[2] / u[2];
  // Parameter interval inside the wall cylinder.
  const double a = u[0] * u[0] + u[1] * u[1];
  double t_in = 0.0, t_out = t_floor;
  if (a > 1e-24) {
    const double b = o[0] * u[0] + o[1] * u[1];
    const double c = o[0] * o[0] + o[1] * o[1] - wall * wall;
    const double disc = b * b - a * c;
    if (disc < 0.0) return std::nullopt;
    t_in = std::max(0.0, (-b - std::sqrt(disc)) / a);
    t_out = (-b + std::sqrt(disc)) / a;
  } else if (std::hypot(o[0], o[1]) > wall) {
    return std::nullopt;
  }
  const double t_end = std::min(t_out, t_floor);
  if (t_in > t_end) return std::nullopt;

  double best = t_end;
  bool hit_sphere = false;
  if (grid.n() > 0) {
    const double px = o[0] + t_in * u[0], py = o[1] + t_in * u[1];
    int i = grid.cell_of(px), j = grid.cell_of(py);
    const int si = u[0] > 0.0 ? 1 : -1, sj = u[1] > 0.0 ? 1 : -1;
    const auto next_edge = [&](int c, int step, double comp, double pos) {
      if (std::abs(comp) < 1e-300) return kInf;
      const double edge = grid.x0() + grid.cell() * (c + (step > 0 ? 1 : 0));
      return t_in + (edge - pos) / comp;
    };
    double tx = next_edge(i, si, u[0], px), ty = next_edge(j, sj, u[1], py);
    const double dtx = std::abs(u[0]) > 1e-300 ? grid.cell() / std::abs(u[0]) : kInf;
    const double dty = std::abs(u[1]) > 1e-300 ? grid.cell() / std::abs(u[1]) : kInf;
    for (;;) {
      grid.visit(i, j, [&](std::uint32_t k) {
        const auto t = ray_sphere(o, u, spheres[k]);
        if (t && *t < best) {
          best = *t;
          hit_sphere = true;
        }
        return true;
      });
      const double t_leave = std::min(tx, ty);
      if (best <= t_leave || t_leave >= t_end) break;
      if (tx < ty) {
        i += si;
        tx += dtx;
      } else {
        j += sj;
        ty += dty;
      }
      if (i < 0 || j < 0 || i >= grid.n() || j >= grid.n()) break;
    }
  }
  if (!hit_sphere && t_out < t_floor) return std::nullopt;  // left through the wall
  return RayHit{{o[0] + best * u[0], o[1] + best * u[1], o[2] + best * u[2]}, best, !hit_sphere};
}

}  // namespace silosense::surface::detail
