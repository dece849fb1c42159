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
inline constexpr int kSnapshotVersion = 2;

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

struct SiloGeometry {
  double radius_m = 0.0;
  double height_m = 0.0;
  double floor_z_m = 0.0;
  std::vector<Gate> gates;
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
  std::string stage;  // kStageFill, kStageSettle, kStageDischarge, or empty (unknown)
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
