#include "silosense/dem/wall.h"

#include <fmt/format.h>

#include <cmath>

#include "floor_proximity.h"

namespace silosense::dem {
namespace {

// Closest point to x on segment [a, b].
Vec3 closest_on_segment(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}

}  // namespace

PreparedWall::PreparedWall(const WallSpec& spec, std::size_t index, io::Problems& problems) {
  const std::string where =
      fmt::format("wall[{}]{}", index, spec.name.empty() ? "" : " (" + spec.name + ")");
  if (const auto* plane = std::get_if<PlaneWall>(&spec.geometry)) {
    kind_ = Kind::kPlane;
    point_ = plane->point;
    const double len = plane->normal.norm();
    if (!(len > 0.0) || !std::isfinite(len)) {
      problems.add(where + ".normal must be a non-zero vector");
    } else {
      normal_ = plane->normal / len;
    }
  } else if (const auto* poly = std::get_if<PolygonWall>(&spec.geometry)) {
    kind_ = Kind::kPolygon;
    vertices_ = poly->vertices;
    const std::size_t n = vertices_.size();
    if (n < 3) {
      problems.add(fmt::format("{}.vertices has {} points; a polygon needs at least 3", where, n));
      return;
    }
    // Newell's normal: robust for any planar polygon.
    Vec3 nrm = Vec3::Zero();
    Vec3 centroid = Vec3::Zero();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec3& a = vertices_[k];
      const Vec3& b = vertices_[(k + 1) % n];
      nrm += a.cross(b);
      centroid += a;
    }
    centroid /= static_cast<double>(n);
    if (!(nrm.norm() > 0.0)) {
      problems.add(where + ".vertices are collinear; the polygon has no area");
      return;
    }
    normal_ = nrm.normalized();
    point_ = centroid;
    double size = 0.0;
    for (const Vec3& v : vertices_) size = std::max(size, (v - centroid).norm());
    for (std::size_t k = 0; k < n; ++k) {
      if (std::abs((vertices_[k] - centroid).dot(normal_)) > 1e-9 * size) {
        problems.add(fmt::format(
            "{}.vertices[{}] is off the polygon's plane; polygons must be planar", where, k));
      }
      const Vec3 edge = vertices_[(k + 1) % n] - vertices_[k];
      const Vec3 out = edge.cross(normal_).normalized();
      edge_normals_.push_back(out);
      if ((vertices_[(k + 2) % n] - vertices_[k]).dot(out) > 1e-12 * size) {
        problems.add(
            fmt::format("{}.vertices: the polygon is not convex at vertex {}", where, (k + 1) % n));
      }
    }
  } else if (const auto* floor = std::get_if<FloorWall>(&spec.geometry)) {
    kind_ = Kind::kFloor;
    floor_ = *floor;
    hole_open_.assign(floor_.holes.size(), 0);
    normal_ = Vec3::UnitZ();
    point_ = Vec3(0.0, 0.0, floor_.z);
    for (std::size_t k = 0; k < floor_.holes.size(); ++k) {
      FloorHole& h = floor_.holes[k];
      if (h.name.empty()) h.name = fmt::format("hole{}", k);
      for (std::size_t j = 0; j < k; ++j)
        if (floor_.holes[j].name == h.name)
          problems.add(
              fmt::format("{}.holes[{}]: name \"{}\" is taken by holes[{}]; names must be "
                          "unique in a floor",
                          where, k, h.name, j));
      if (h.circle ? !(h.radius > 0.0) : h.polygon.size() < 3)
        problems.add(
            fmt::format("{}.holes[{}] needs a positive radius or at least 3 points", where, k));
    }
  } else if (const auto* cone = std::get_if<ConeWall>(&spec.geometry)) {
    kind_ = Kind::kCone;
    cone_ = *cone;
    if (!(cone_.bottom_radius > 0.0) || !(cone_.top_radius > 0.0))
      problems.add(where + ": the cone's bottom_radius and top_radius must be > 0");
    if (!(cone_.z_top > cone_.z_bottom)) problems.add(where + ".z_top must be > z_bottom");
    // Nested sections: every horizontal circle holds the next lower one's centre side, so a
    // point inside lies inside exactly one family member (the distance below is then unique).
    const double shift = std::hypot(cone_.top_x - cone_.bottom_x, cone_.top_y - cone_.bottom_y);
    if (shift > std::abs(cone_.top_radius - cone_.bottom_radius) + 1e-12)
      problems.add(fmt::format(
          "{}: the cone's axis shifts {:.4g} m between its ends, more than the difference of its "
          "radii ({:.4g} m); the wall would overhang. Move the bottom circle inside the top one",
          where, shift, std::abs(cone_.top_radius - cone_.bottom_radius)));
  } else {
    kind_ = Kind::kCylinder;
    cylinder_ = std::get<CylinderWall>(spec.geometry);
    if (!(cylinder_.radius > 0.0)) problems.add(where + ".radius must be > 0");
    if (!(cylinder_.z_max > cylinder_.z_min)) problems.add(where + ".z_max must be > z_min");
  }
}

WallProximity PreparedWall::proximity(const Vec3& x, double slack) const {
  WallProximity out;
  switch (kind_) {
    case Kind::kPlane:
      out.near = true;
      out.distance = (x - point_).dot(normal_);
      out.normal = normal_;
      return out;
    case Kind::kPolygon: {
      const double height = (x - point_).dot(normal_);
      const Vec3 q = x - height * normal_;
      bool inside = true;
      for (std::size_t k = 0; k < vertices_.size(); ++k) {
        if ((q - vertices_[k]).dot(edge_normals_[k]) > 0.0) inside = false;
      }
      Vec3 c = q;
      if (!inside) {
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < vertices_.size(); ++k) {
          const Vec3 p = closest_on_segment(q, vertices_[k], vertices_[(k + 1) % vertices_.size()]);
          const double d2 = (q - p).squaredNorm();
          if (d2 < best) {
            best = d2;
            c = p;
          }
        }
      }
      const Vec3 d = x - c;
      out.near = true;
      out.distance = d.norm();
      out.normal = out.distance > 0.0 ? Vec3(d / out.distance) : normal_;
      return out;
    }
    case Kind::kFloor:
      return floor_proximity(floor_, hole_open_, x);
    case Kind::kCone:
      return cone_proximity(x, slack);
    case Kind::kCylinder: {
      if (x.z() < cylinder_.z_min - slack || x.z() > cylinder_.z_max + slack) return out;
      const Vec3 radial(x.x() - cylinder_.center_x, x.y() - cylinder_.center_y, 0.0);
      const double rho = radial.norm();
      out.near = true;
      out.distance = cylinder_.radius - rho;
      out.normal = rho > 0.0 ? Vec3(-radial / rho) : Vec3::UnitX();
      return out;
    }
  }
  return out;
}

std::vector<Vec3> PreparedWall::extent_points() const {
  switch (kind_) {
    case Kind::kPlane:
    case Kind::kFloor:
      return {};
    case Kind::kPolygon:
      return vertices_;
    case Kind::kCone: {
      const auto& c = cone_;
      const double r = std::max(c.top_radius, c.bottom_radius);
      const double x0 = std::min(c.top_x, c.bottom_x), x1 = std::max(c.top_x, c.bottom_x);
      const double y0 = std::min(c.top_y, c.bottom_y), y1 = std::max(c.top_y, c.bottom_y);
      return {Vec3(x0 - r, y0 - r, c.z_bottom), Vec3(x1 + r, y1 + r, c.z_top)};
    }
    case Kind::kCylinder: {
      const auto& c = cylinder_;
      return {Vec3(c.center_x - c.radius, c.center_y - c.radius, c.z_min),
              Vec3(c.center_x + c.radius, c.center_y + c.radius, c.z_max)};
    }
  }
  return {};
}

// The section at height z is the circle |(x, y) - c(z)| = r(z), c and r linear in z. With
// F = |(x, y) - c(z)| - r(z), the distance to the surface is -F / |grad F|: exact for a right
// cone (F's level sets are parallel cones), and for an oblique one accurate to second order in
// the distance times the change of wall slope around the axis, far below an overlap for grains
// small against the hopper. When the foot of that perpendicular lies beyond an end, the end's
// rim circle is the nearest point (in a right cone's meridian plane: the closest point of the
// slant segment, clamped to its ends): the outlet's edge below, and above the top of a shallow
// cone the corner where it meets the cylinder.
WallProximity PreparedWall::cone_proximity(const Vec3& x, double slack) const {
  WallProximity out;
  const ConeWall& c = cone_;
  const double height = c.z_top - c.z_bottom;
  const double reach = std::max(c.top_radius, c.bottom_radius);
  if (x.z() > c.z_top + reach + slack || x.z() < c.z_bottom - reach - slack) return out;
  auto rim = [&](double cx, double cy, double r, double z) {
    const Vec3 radial(x.x() - cx, x.y() - cy, 0.0);
    const double rho = radial.norm();
    const Vec3 u = rho > 0.0 ? Vec3(radial / rho) : Vec3::UnitX();
    const Vec3 d = x - Vec3(cx + r * u.x(), cy + r * u.y(), z);
    WallProximity q;
    q.near = true;
    q.distance = d.norm();
    q.normal = q.distance > 0.0 ? Vec3(d / q.distance) : Vec3(-u);
    return q;
  };
  const double s = (x.z() - c.z_bottom) / height;  // 0 at the bottom, 1 at the top
  const double dcx = (c.top_x - c.bottom_x) / height, dcy = (c.top_y - c.bottom_y) / height;
  const double dr = (c.top_radius - c.bottom_radius) / height;
  const double cx = c.bottom_x + s * (c.top_x - c.bottom_x);
  const double cy = c.bottom_y + s * (c.top_y - c.bottom_y);
  const double r = c.bottom_radius + s * (c.top_radius - c.bottom_radius);
  const Vec3 radial(x.x() - cx, x.y() - cy, 0.0);
  const double rho = radial.norm();
  const Vec3 u = rho > 0.0 ? Vec3(radial / rho) : Vec3::UnitX();
  const Vec3 grad(u.x(), u.y(), -(dcx * u.x() + dcy * u.y()) - dr);
  const double len = grad.norm();
  out.near = true;
  out.distance = (r - rho) / len;
  out.normal = -grad / len;
  const double foot_z = x.z() - out.distance * out.normal.z();
  if (foot_z < c.z_bottom) return rim(c.bottom_x, c.bottom_y, c.bottom_radius, c.z_bottom);
  if (foot_z > c.z_top) return rim(c.top_x, c.top_y, c.top_radius, c.z_top);
  return out;
}

std::optional<std::size_t> PreparedWall::hole_index(std::string_view name) const {
  for (std::size_t k = 0; k < floor_.holes.size(); ++k)
    if (floor_.holes[k].name == name) return k;
  return std::nullopt;
}

std::vector<std::string> PreparedWall::hole_names() const {
  std::vector<std::string> names;
  for (const FloorHole& h : floor_.holes) names.push_back(h.name);
  return names;
}

void PreparedWall::set_hole_open(std::size_t hole, bool open) {
  if (hole < hole_open_.size()) hole_open_[hole] = open ? 1 : 0;
}

}  // namespace silosense::dem
