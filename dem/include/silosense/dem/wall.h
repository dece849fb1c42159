#pragma once
// Walls: static rigid surfaces, each with its own material and an optional removal time (a gate
// is a wall removed when discharge starts).
//  - PlaneWall: a half-space boundary; particles live on the side its normal points to.
//  - PolygonWall: a finite, planar, convex polygon (floor pieces, gates), touched from both sides.
//  - CylinderWall: a vertical cylinder shell touched from the inside, for z in [z_min, z_max].
//  - ConeWall: a truncated cone (a hopper) touched from the inside, right or oblique: its
//    horizontal section at height z is a circle whose centre and radius vary linearly from the
//    bottom circle at z_bottom to the top circle at z_top.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "silosense/dem/types.h"
#include "silosense/io/errors.h"

namespace silosense::io {
struct Checkpoint;
}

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

// Each circle of a ConeWall is (centre x, centre y, radius); the top circle is the wider one in a
// hopper, but the contact does not need it. A right cone has equal centres. The bottom rim is an
// edge a grain can touch from below or beside; the top end is open (a cylinder wall meets it).
struct ConeWall {
  double bottom_x = 0.0;
  double bottom_y = 0.0;
  double bottom_radius = 0.0;
  double z_bottom = 0.0;
  double top_x = 0.0;
  double top_y = 0.0;
  double top_radius = 0.0;
  double z_top = 0.0;
};

// A silo floor: the plane z = z with holes (the gates), each closed until it is opened. One wall
// rather than pieces tiled around the gates: tiles share edges, and a grain on a seam would feel
// both. Touched from both sides (a thin plate).
struct FloorHole {
  std::string name;  // unique in its floor; empty: "hole<k>", k its place in the list from 0
  bool circle = false;
  std::vector<std::array<double, 2>> polygon;  // convex, counter-clockwise (x, y)
  double center_x = 0.0;                       // circle
  double center_y = 0.0;
  double radius = 0.0;
};

struct FloorWall {
  double z = 0.0;
  std::vector<FloorHole> holes;
};

using WallGeometry = std::variant<PlaneWall, PolygonWall, CylinderWall, FloorWall, ConeWall>;

struct WallSpec {
  std::string name;
  WallGeometry geometry;
  std::string material;
  std::optional<double> remove_at_s;
};

// The nearest point of a wall seen from a particle centre.
struct WallProximity {
  bool near = false;      // false: the centre is outside the wall's reach (cylinder height range)
  double distance = 0.0;  // centre to wall surface [m]; overlap = radius - distance
  Vec3 normal = Vec3::UnitZ();  // unit, from the wall towards the centre
};

// A wall prepared for fast queries (normalised plane normal, polygon edge normals).
class PreparedWall {
 public:
  // Checks the geometry (unit normal, planar convex polygon, positive radius) into `problems`.
  PreparedWall(const WallSpec& spec, std::size_t index, io::Problems& problems);

  // `slack` widens the cylinder's and cone's height range (neighbour lists look ahead by it).
  WallProximity proximity(const Vec3& x, double slack = 0.0) const;
  // Corners of the wall's extent, for the default domain; none for an infinite plane.
  std::vector<Vec3> extent_points() const;
  // Floor walls: open or close hole k. Opening only moves the wall away from particles, so
  // neighbour lists built before stay valid.
  void set_hole_open(std::size_t hole, bool open);
  std::size_t hole_count() const { return floor_.holes.size(); }
  // The hole called `name`, or nullopt.
  std::optional<std::size_t> hole_index(std::string_view name) const;
  // The holes' names, in list order.
  std::vector<std::string> hole_names() const;
  bool hole_open(std::size_t hole) const { return hole_open_[hole] != 0; }

  // Motion (engine_walls_motion.cpp): a plane or cylinder translates at `velocity`; a cylinder's
  // radius also changes at `radial_velocity` (m/s, > 0 widens). Triaxial platens and servos.
  void set_velocity(const Vec3& velocity);
  void set_radial_velocity(double radial_velocity);
  // Moves the wall by one step of dt. True when its surface has travelled more than `limit`
  // since the neighbour lists numbered `build` were built (they must then be rebuilt).
  bool advance(double dt, std::size_t build, double limit);
  // Velocity of the wall's surface at the point nearest x; zero for a wall at rest.
  Vec3 surface_velocity(const Vec3& x) const {
    return moving_ ? moving_surface_velocity(x) : Vec3::Zero();
  }
  bool is_cylinder() const { return kind_ == Kind::kCylinder; }
  bool is_plane() const { return kind_ == Kind::kPlane; }
  bool is_floor() const { return kind_ == Kind::kFloor; }
  bool is_cone() const { return kind_ == Kind::kCone; }
  // Current geometry: a plane's point, a cylinder's radius and axis (x, y).
  const Vec3& plane_point() const { return point_; }
  double cylinder_radius() const { return cylinder_.radius; }
  Vec3 cylinder_axis_point() const { return Vec3(cylinder_.center_x, cylinder_.center_y, 0.0); }
  // Everything motion changes, as checkpoint entries "PREFIX.NAME" (engine_checkpoint.cpp);
  // restore_motion throws io::InputError naming the entry when one is missing or does not fit.
  void save_motion(io::Checkpoint& out, const std::string& prefix) const;
  void restore_motion(const io::Checkpoint& in, const std::string& prefix);

 private:
  enum class Kind { kPlane, kPolygon, kCylinder, kFloor, kCone };
  Kind kind_ = Kind::kPlane;
  Vec3 point_ = Vec3::Zero();
  Vec3 normal_ = Vec3::UnitZ();
  std::vector<Vec3> vertices_;
  std::vector<Vec3> edge_normals_;  // in the polygon plane, pointing outwards
  CylinderWall cylinder_;
  ConeWall cone_;
  WallProximity cone_proximity(const Vec3& x, double slack) const;
  FloorWall floor_;
  std::vector<char> hole_open_;
  Vec3 moving_surface_velocity(const Vec3& x) const;
  bool moving_ = false;
  Vec3 velocity_ = Vec3::Zero();
  double radial_velocity_ = 0.0;
  double travel_ = 0.0;  // surface travel since the lists numbered travel_build_
  std::size_t travel_build_ = 0;
};

}  // namespace silosense::dem
