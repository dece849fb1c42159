#pragma once
// Plain value types of the snapshot file (docs/formats.md): what the DEM stage hands to every
// later stage. Only dem/ knows the engine's particle arrays; everybody else sees these.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace silosense::io {

using Vec3 = std::array<double, 3>;

inline constexpr const char* kSnapshotFormat = "silosense-snapshots";
// Version 2: strings are fixed-length (version 1 wrote variable-length ones, still read).
// Version 3: a frame may hold its wall contacts (/frames/NNNNNN/wall_contacts); versions 1 and 2,
// which have none, are still read.
inline constexpr int kSnapshotVersion = 3;

// An opening in the silo floor. Coordinates are in the silo frame: axis at x = y = 0, floor at
// z = floor_z_m.
struct Gate {
  std::string name;
  std::string shape = "rectangle";  // "rectangle" or "circle"
  double center_x_m = 0.0;
  double center_y_m = 0.0;
  double size_x_m = 0.0;  // rectangle: full width along x
  double size_y_m = 0.0;  // rectangle: full width along y
  double radius_m = 0.0;  // circle
  double open_time_s = 0.0;
  double area_m2() const;
};

// A conical hopper under the cylinder: an outlet circle at the floor (z = floor_z_m) widening
// to the cylinder's wall circle at the transition, hopper_depth_m() above it. An eccentric
// outlet makes an oblique cone: every horizontal section is a circle, its centre moving
// linearly from the outlet's centre to the axis. The half-angle sets the depth as for a right
// cone, depth = (R - r_outlet) / tan(half-angle); an eccentric hopper's wall is then steeper on
// the outlet's side and shallower opposite.
struct Hopper {
  double half_angle_deg = 0.0;  // from the vertical, in (0, 90)
  double outlet_radius_m = 0.0;
  double outlet_x_m = 0.0;  // outlet centre, silo frame
  double outlet_y_m = 0.0;
};

// The silo's inside: floor_z_m is the lowest point (a flat floor, or a hopper's outlet), and
// heights of the bed, the lid and sensor mounts are measured from it. A flat floor has no
// hopper; a flat lid has roof_angle_deg = 0 (silo_shape.h: depth, volumes, mount heights).
struct SiloGeometry {
  double radius_m = 0.0;
  double height_m = 0.0;  // lid (a conical roof's eaves) above floor_z_m
  double floor_z_m = 0.0;
  std::vector<Gate> gates;
  std::optional<Hopper> hopper;
  double roof_angle_deg = 0.0;  // a conical roof rising to the axis; 0: flat lid
};

// Material properties as named numbers, so that the file format does not change whenever a
// contact model gains a parameter.
struct MaterialRecord {
  std::string name;
  std::vector<std::pair<std::string, double>> properties;
  std::optional<double> get(const std::string& key) const;
};

// One sample of the run's time series (/history).
struct HistorySample {
  double time_s = 0.0;
  std::int64_t step = 0;
  double mass_inside_kg = 0.0;
  std::int64_t particles_inside = 0;
  double kinetic_energy_j = 0.0;
  double mechanical_ratio = 0.0;
  double max_overlap_ratio = 0.0;
  std::int64_t contacts = 0;
};

// The stage of the silo run a frame belongs to: the frame attribute "stage" (optional; absent
// in files written before it existed, and in imported runs: then empty, read as discharge or
// unknown).
inline constexpr const char* kStageFill = "fill";
inline constexpr const char* kStageSettle = "settle";
inline constexpr const char* kStageDischarge = "discharge";

struct FrameMeta {
  std::string name;  // "000042"
  double time_s = 0.0;
  std::int64_t step = 0;
  double discharged_mass_kg = 0.0;
  std::size_t particle_count = 0;
  bool has_wall_contacts = false;  // the frame holds /wall_contacts
  std::string stage;               // kStageFill, kStageSettle, kStageDischarge, or empty (unknown)
};

// The grains' contacts with the walls at one frame (docs/formats.md, "Wall contacts"), one row
// per touching grain-wall pair, in the engine's store order. Forces are those the grain exerts on
// the wall [N]. `split` gives them in the wall's frame at the contact point: (normal, shear_v,
// shear_t), normal along the unit normal m pointing into the wall (> 0 presses on it); for a wall
// that is not horizontal (a cylinder) shear_t along t = z x m (for the silo wall the tangential
// direction, counter-clockwise seen from above) and shear_v along m x t (upwards); for a
// horizontal wall (the floor) shear_v along x and shear_t along y.
struct WallContacts {
  struct Wall {
    std::string name;      // the wall's name ("wall": the silo's cylinder, "floor")
    std::string kind;      // "plane", "polygon", "cylinder", "floor" or "cone" (a hopper)
    std::string material;  // the wall's material (its friction with the grains' gives mu_w)
  };
  std::vector<Wall> walls;         // every wall of the engine, active or not
  std::vector<std::int64_t> wall;  // per contact: index into walls
  std::vector<std::int64_t> particle_id;
  std::vector<Vec3> point;  // contact point (x, y, z) [m], on the wall's surface
  std::vector<Vec3> force;  // force on the wall (x, y, z) [N]
  std::vector<Vec3> split;  // (normal, shear_v, shear_t) [N], as above
  std::size_t size() const { return wall.size(); }
  // The index of the wall called `name`, or nullopt.
  std::optional<std::size_t> find(const std::string& name) const;
};

struct Frame {
  double time_s = 0.0;
  std::int64_t step = 0;
  double discharged_mass_kg = 0.0;
  std::string stage;  // as FrameMeta::stage; written only when not empty
  std::vector<std::int64_t> id;
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<Vec3> velocity;
  std::vector<Vec3> angular_velocity;
  // Recorded by the DEM engine from format version 3 on; absent in older files and imports.
  std::optional<WallContacts> wall_contacts;
  std::size_t size() const { return id.size(); }
};

// What a run file says about itself (root attributes, /silo, /material).
struct RunInfo {
  int format_version = kSnapshotVersion;  // as read from the file
  std::string scenario_name;
  std::string scenario_text;
  std::string tool_version;
  std::optional<SiloGeometry> silo;
  std::vector<MaterialRecord> materials;
};

}  // namespace silosense::io
