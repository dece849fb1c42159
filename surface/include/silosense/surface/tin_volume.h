#pragma once
// The reference volume: a Delaunay TIN (CGAL, 2D triangulation of the points projected on the
// floor) over the height-field nodes plus points on the wall circle, integrated exactly over the
// wall disc. Each triangle contributes area x mean vertex height; each circular segment between
// two neighbouring wall points (outside the TIN's hull) contributes the exact integral of the
// adjacent triangle's plane over the segment (area and centroid of a circular segment).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "silosense/io/height_field.h"
#include "silosense/surface/height_grid.h"

namespace silosense::surface {

struct TinMesh {
  std::vector<Eigen::Vector3d> vertices;                // x, y, height above the floor
  std::vector<std::array<std::uint32_t, 3>> triangles;  // counter-clockwise seen from above
};

struct DiskIntegral {
  double volume_m3 = 0.0;  // integral of the height over the wall disc
  double area_m2 = 0.0;    // area covered: pi R^2 up to rounding when every hull edge is a chord
  std::size_t triangles = 0;
  std::size_t wall_segments = 0;
};

// Wall points for a grid of this spacing: one per spacing along the circle, at least 64.
std::size_t wall_point_count(double silo_radius_m, double spacing_m);

// The TIN's points: every valid node of `field` inside the inscribed polygon of the wall points,
// plus the wall points at heights from `wall_height` (exact ray casts for a frame, the analytic
// surface in tests).
// `extra` points (e.g. the visible grain tops, the maxima a grid misses) join the nodes.
std::vector<Eigen::Vector3d> tin_points(const io::HeightField& field,
                                        const HeightFunction& wall_height,
                                        const std::vector<Eigen::Vector3d>& extra = {});
// As above with the wall heights taken from the nearest valid node (a height field alone does
// not know the bed at the wall).
std::vector<Eigen::Vector3d> tin_points(const io::HeightField& field);

// Delaunay triangulation in the floor plane; points with the same (x, y) keep the first.
TinMesh triangulate(const std::vector<Eigen::Vector3d>& points);

// Exact integral over the disc of radius silo_radius_m. Precondition: every point lies in the
// closed disc and the hull vertices lie on the circle (tin_points guarantees both).
DiskIntegral integrate_over_disk(const TinMesh& mesh, double silo_radius_m);

// tin_points + triangulate + integrate_over_disk.
DiskIntegral tin_volume(const io::HeightField& field, const HeightFunction& wall_height);
DiskIntegral tin_volume(const io::HeightField& field);

}  // namespace silosense::surface
