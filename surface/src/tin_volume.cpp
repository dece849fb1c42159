#include "silosense/surface/tin_volume.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Projection_traits_xy_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cmath>
#include <numbers>
#include <unordered_map>
#include <utility>

namespace silosense::surface {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Projection_traits_xy_3<Kernel>;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Traits>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Traits, Tds>;

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Area and centroid distance of the circular segment cut off by a chord of half-angle phi:
// A = R^2/2 (2phi - sin 2phi), d = 4 R sin^3 phi / (3 (2phi - sin 2phi)). The series avoids the
// cancellation in 2phi - sin 2phi for short chords.
std::pair<double, double> circular_segment(double radius, double phi) {
  const double t = 2.0 * phi;
  const double t3 = t * t * t;
  const double g =
      t < 1e-2 ? t3 / 6.0 - t3 * t * t / 120.0 + t3 * t3 * t / 5040.0 : t - std::sin(t);
  const double area = 0.5 * radius * radius * g;
  const double s = std::sin(phi);
  return {area, 4.0 * radius * s * s * s / (3.0 * g)};
}

// Nodes between the wall polygon and the circle would make hull edges that are not chords.
bool inside_wall_polygon(double x, double y, double radius, std::size_t wall_points) {
  const double step = kTwoPi / static_cast<double>(wall_points);
  double phi = std::atan2(y, x);
  if (phi < 0.0) phi += kTwoPi;
  const double mid = (std::floor(phi / step) + 0.5) * step;
  const double limit = radius * std::cos(0.5 * step) / std::cos(phi - mid);
  return std::hypot(x, y) < limit * (1.0 - 1e-9);
}

std::vector<Eigen::Vector3d> interior_nodes(const io::HeightField& f, std::size_t m) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(f.height_m.size() + m);
  for (std::size_t j = 0; j < f.ny; ++j) {
    for (std::size_t i = 0; i < f.nx; ++i) {
      const double h = f.at(i, j);
      if (!std::isnan(h) && inside_wall_polygon(f.x(i), f.y(j), f.silo_radius_m, m))
        pts.emplace_back(f.x(i), f.y(j), h);
    }
  }
  return pts;
}

}  // namespace

std::size_t wall_point_count(double silo_radius_m, double spacing_m) {
  const double n = std::ceil(kTwoPi * silo_radius_m / spacing_m);
  return std::max<std::size_t>(64, static_cast<std::size_t>(n));
}

std::vector<Eigen::Vector3d> tin_points(const io::HeightField& field,
                                        const HeightFunction& wall_height,
                                        const std::vector<Eigen::Vector3d>& extra) {
  const std::size_t m = wall_point_count(field.silo_radius_m, field.spacing_m);
  std::vector<Eigen::Vector3d> pts = interior_nodes(field, m);
  for (const Eigen::Vector3d& p : extra)
    if (inside_wall_polygon(p.x(), p.y(), field.silo_radius_m, m)) pts.push_back(p);
  for (std::size_t k = 0; k < m; ++k) {
    const double a = kTwoPi * static_cast<double>(k) / static_cast<double>(m);
    const double x = field.silo_radius_m * std::cos(a), y = field.silo_radius_m * std::sin(a);
    pts.emplace_back(x, y, wall_height(x, y));
  }
  return pts;
}

std::vector<Eigen::Vector3d> tin_points(const io::HeightField& field) {
  return tin_points(field, [&field](double x, double y) { return interpolate(field, x, y); });
}

TinMesh triangulate(const std::vector<Eigen::Vector3d>& points) {
  std::vector<std::pair<Kernel::Point_3, std::uint32_t>> input;
  input.reserve(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    input.emplace_back(Kernel::Point_3(p.x(), p.y(), p.z()), static_cast<std::uint32_t>(k));
  }
  Delaunay dt;
  dt.insert(input.begin(), input.end());
  TinMesh mesh;
  mesh.vertices = points;
  mesh.triangles.reserve(2 * points.size());
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    mesh.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  return mesh;
}

DiskIntegral integrate_over_disk(const TinMesh& mesh, double silo_radius_m) {
  DiskIntegral out;
  out.triangles = mesh.triangles.size();
  // Edges used by one triangle only form the hull; remember that triangle.
  std::unordered_map<std::uint64_t, std::pair<int, std::size_t>> edges;
  edges.reserve(3 * mesh.triangles.size());
  const auto key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const Eigen::Vector3d& b = mesh.vertices[tri[1]];
    const Eigen::Vector3d& c = mesh.vertices[tri[2]];
    const double area =
        0.5 * std::abs((b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y()));
    out.area_m2 += area;
    out.volume_m3 += area * (a.z() + b.z() + c.z()) / 3.0;
    for (int e = 0; e < 3; ++e) {
      auto& slot = edges[key(tri[e], tri[(e + 1) % 3])];
      ++slot.first;
      slot.second = t;
    }
  }
  const double on_circle = 1e-9 * silo_radius_m;
  for (const auto& [k, use] : edges) {
    if (use.first != 1) continue;
    const Eigen::Vector3d& p = mesh.vertices[static_cast<std::uint32_t>(k >> 32)];
    const Eigen::Vector3d& q = mesh.vertices[static_cast<std::uint32_t>(k & 0xffffffffu)];
    if (std::abs(std::hypot(p.x(), p.y()) - silo_radius_m) > on_circle ||
        std::abs(std::hypot(q.x(), q.y()) - silo_radius_m) > on_circle)
      continue;
    // Plane z = z0 + g . (x - x0, y - y0) of the triangle on this hull edge.
    const auto& tri = mesh.triangles[use.second];
    const Eigen::Vector3d& a = mesh.vertices[tri[0]];
    const Eigen::Vector3d u = mesh.vertices[tri[1]] - a, v = mesh.vertices[tri[2]] - a;
    const double det = u.x() * v.y() - v.x() * u.y();
    const double gx = (u.z() * v.y() - v.z() * u.y()) / det;
    const double gy = (u.x() * v.z() - v.x() * u.z()) / det;
    const double phi =
        0.5 * std::atan2(std::abs(p.x() * q.y() - p.y() * q.x()), p.x() * q.x() + p.y() * q.y());
    const auto [seg_area, seg_dist] = circular_segment(silo_radius_m, phi);
    const Eigen::Vector2d mid = Eigen::Vector2d(p.x() + q.x(), p.y() + q.y()).normalized();
    const double cx = seg_dist * mid.x(), cy = seg_dist * mid.y();
    out.area_m2 += seg_area;
    out.volume_m3 += seg_area * (a.z() + gx * (cx - a.x()) + gy * (cy - a.y()));
    ++out.wall_segments;
  }
  return out;
}

DiskIntegral tin_volume(const io::HeightField& field, const HeightFunction& wall_height) {
  return integrate_over_disk(triangulate(tin_points(field, wall_height)), field.silo_radius_m);
}

DiskIntegral tin_volume(const io::HeightField& field) {
  return integrate_over_disk(triangulate(tin_points(field)), field.silo_radius_m);
}

}  // namespace silosense::surface
