#include "floor_proximity.h"

#include <cmath>
#include <limits>

namespace silosense::dem {

namespace {
bool inside_polygon(const std::vector<std::array<double, 2>>& p, double x, double y) {
  // Convex, counter-clockwise: inside when left of every edge.
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& a = p[k];
    const auto& b = p[(k + 1) % p.size()];
    if ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) < 0.0) return false;
  }
  return true;
}

std::array<double, 2> closest_on_polygon_rim(const std::vector<std::array<double, 2>>& p, double x,
                                             double y) {
  std::array<double, 2> best{p[0][0], p[0][1]};
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& a = p[k];
    const auto& b = p[(k + 1) % p.size()];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double len2 = ex * ex + ey * ey;
    const double t =
        len2 > 0 ? std::clamp(((x - a[0]) * ex + (y - a[1]) * ey) / len2, 0.0, 1.0) : 0.0;
    const double cx = a[0] + t * ex, cy = a[1] + t * ey;
    const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = {cx, cy};
    }
  }
  return best;
}
}  // namespace

WallProximity floor_proximity(const FloorWall& floor, const std::vector<char>& open,
                              const Vec3& x) {
  WallProximity out;
  out.near = true;
  for (std::size_t k = 0; k < floor.holes.size(); ++k) {
    if (!open[k]) continue;
    const FloorHole& h = floor.holes[k];
    std::array<double, 2> c{};
    if (h.circle) {
      const double dx = x.x() - h.center_x, dy = x.y() - h.center_y;
      const double rho = std::hypot(dx, dy);
      if (rho >= h.radius) continue;
      c = rho > 0 ? std::array<double, 2>{h.center_x + dx / rho * h.radius,
                                          h.center_y + dy / rho * h.radius}
                  : std::array<double, 2>{h.center_x + h.radius, h.center_y};
    } else {
      if (!inside_polygon(h.polygon, x.x(), x.y())) continue;
      c = closest_on_polygon_rim(h.polygon, x.x(), x.y());
    }
    const Vec3 d = x - Vec3(c[0], c[1], floor.z);
    out.distance = d.norm();
    out.normal = out.distance > 0 ? Vec3(d / out.distance) : Vec3::UnitZ();
    return out;
  }
  // A thin plate, touched from both sides: a grain that fell through a hole and drifts under the
  // floor meets its underside instead of being shot back up through it.
  const double h = x.z() - floor.z;
  out.distance = std::abs(h);
  out.normal = h >= 0 ? Vec3::UnitZ() : Vec3(-Vec3::UnitZ());
  return out;
}

}  // namespace silosense::dem
