#pragma once
// Walls: static rigid surfaces, each with its own material and an optional removal time (a gate
// is a wall removed when discharge starts).
//  - PlaneWall: a half-space boundary; particles live on the side its normal points to.
//  - PolygonWall: a finite, planar, convex polygon (floor pieces, gates), touched from both sides.
//  - CylinderWall: a vertical cylinder shell touched from the inside, for z in [z_min, z_max].
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "silosense/dem/types.h"
#include "silosense/io/errors.h"

namespace silosense::dem {

struct PlaneWall {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
};

struct PolygonWall {
  std::vector<Vec3> vertices;  // in order around the polygon
};

struct CylinderWall {
  double center_x = 0.0;
  double center_y = 0.0;
  double radius = 0.0;
  double z_min = 0.0;
  double z_max = 0.0;
};

using WallGeometry = std::variant<PlaneWall, PolygonWall, CylinderWall>;

struct WallSpec {
  std::string name;
  WallGeometry geometry;
  std::string material;
  std::optional<double> remove_at_s;
};

// The nearest point of a wall seen from a particle centre.
struct WallProximity {
  bool near = false;  // false: the centre is outside the wall's reach (cylinder height range)
  double distance = 0.0;          // centre to wall surface [m]; overlap = radius - distance
  Vec3 normal = Vec3::UnitZ();    // unit, from the wall towards the centre
};

// A wall prepared for fast queries (normalised plane normal, polygon edge normals).
class PreparedWall {
 public:
  // Checks the geometry (unit normal, planar convex polygon, positive radius) into `problems`.
  PreparedWall(const WallSpec& spec, std::size_t index, io::Problems& problems);

  // `slack` widens the cylinder's height range (neighbour lists look ahead by it).
  WallProximity proximity(const Vec3& x, double slack = 0.0) const;
  // Corners of the wall's extent, for the default domain; none for an infinite plane.
  std::vector<Vec3> extent_points() const;

 private:
  enum class Kind { kPlane, kPolygon, kCylinder };
  Kind kind_ = Kind::kPlane;
  Vec3 point_ = Vec3::Zero();
  Vec3 normal_ = Vec3::UnitZ();
  std::vector<Vec3> vertices_;
  std::vector<Vec3> edge_normals_;  // in the polygon plane, pointing outwards
  CylinderWall cylinder_;
};

}  // namespace silosense::dem
