#pragma once
// Level-sensor models (docs/surface.md). Every sensor reads either a height field (what the
// optimizer sees: fast, sampled at the grid nodes) or a ParticleBed (one DEM frame: exact rays on
// the spheres). Coordinates are in the silo frame: axis at x = y = 0; heights and levels are
// metres above the floor.
//
// Noise is counter-based: a reading's noise depends only on (noise.seed, draw), never on how many
// readings were taken before, so readings are reproducible and can be taken in any order or in
// parallel. Give each sensor its own seed and use e.g. the frame index as `draw`.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "silosense/io/errors.h"
#include "silosense/io/height_field.h"
#include "silosense/io/snapshot.h"

namespace silosense::surface {

class ParticleBed;

enum class SensorType {
  kLaser,     // thin vertical ray: the bed height straight below the mount
  kPlumbBob,  // flat disc of footprint_radius_m lowered onto the bed: highest point in the disc
  kRadar,     // radar/ultrasonic cone of beam_half_angle_rad from mount_height_m: nearest echo
};

// "laser", "plumb-bob", "radar" (also "ultrasonic"). Unknown names throw io::InputError listing
// the valid ones.
SensorType parse_sensor_type(std::string_view name);
std::string_view to_string(SensorType type);

// Gaussian noise and a constant bias, both in metres of level (for the radar: of echo distance,
// which is the same up to the sign of the bias).
struct NoiseSpec {
  double sigma_m = 0.0;
  double bias_m = 0.0;
  std::uint64_t seed = 0;
  // Appends a line per invalid field (sigma negative or non-finite, bias non-finite).
  void validate(const std::string& where, io::Problems& problems) const;
};

// The standard normal deviate of (seed, draw): splitmix64 + Box-Muller, identical on every
// platform (std::normal_distribution is not).
double standard_normal(std::uint64_t seed, std::uint64_t draw);

struct SensorSpec {
  SensorType type = SensorType::kLaser;
  double x_m = 0.0;
  double y_m = 0.0;
  // Plumb-bob: radius of the disc footprint. The part of the disc outside the wall is ignored.
  double footprint_radius_m = 0.05;
  // Radar: the mount height above the floor and the half-angle of the beam cone. The level is
  // mount_height_m minus the distance to the nearest surface point inside the cone (as a real
  // radar converts its first echo). The part of the cone outside the wall is ignored.
  double mount_height_m = 0.0;
  double beam_half_angle_rad = 0.0;
  NoiseSpec noise;

  // A sensor at radius r and azimuth theta (radians, from +x towards +y).
  static SensorSpec at_polar(SensorType type, double r_m, double theta_rad);
  // Appends a line per invalid field, naming `where` (e.g. "sensor 3").
  void validate(const std::string& where, io::Problems& problems) const;
};

struct Reading {
  double level_m = 0.0;        // what the sensor reports: true_level_m + bias + noise
  double true_level_m = 0.0;   // the noiseless reading of the model
  double echo_x_m = 0.0;       // where the reading came from (laser: the mount x, y; plumb-bob:
  double echo_y_m = 0.0;       // the highest point; radar: the nearest echo)
  double echo_height_m = 0.0;  // height of that point above the floor
  // False when the sensor sees no bed at all (mount outside the wall, empty footprint): level
  // and true level are then NaN.
  bool valid = false;
};

// Readings of one sensor. Throw io::InputError when the spec is invalid.
Reading read_sensor(const SensorSpec& spec, const io::HeightField& field, std::uint64_t draw = 0);
Reading read_sensor(const SensorSpec& spec, const ParticleBed& bed, std::uint64_t draw = 0);

// Several sensors at once; sensor k uses draw `draw` with its own seed.
std::vector<Reading> read_sensors(const std::vector<SensorSpec>& specs,
                                  const io::HeightField& field, std::uint64_t draw = 0);
std::vector<Reading> read_sensors(const std::vector<SensorSpec>& specs, const ParticleBed& bed,
                                  std::uint64_t draw = 0);

// A 3D scanner: a fan of rays from one mount. Ray (a, p) leaves the mount at azimuth
// 2 pi a / azimuth_count and polar angle (from straight down) max_polar_angle_rad * (p + 1) /
// polar_count, plus one ray straight down. Range noise is applied along each ray.
struct ScannerSpec {
  double x_m = 0.0;
  double y_m = 0.0;
  double mount_height_m = 0.0;
  double max_polar_angle_rad = 1.0;
  int azimuth_count = 36;
  int polar_count = 10;
  NoiseSpec noise;
  void validate(const std::string& where, io::Problems& problems) const;
};

struct ScanPoint {
  double x_m = 0.0;
  double y_m = 0.0;
  double height_m = 0.0;  // above the floor
  double range_m = 0.0;   // from the mount, noise included
};

// Hits inside the wall only; rays that leave the wall circle before hitting are dropped.
std::vector<ScanPoint> scan(const ScannerSpec& spec, const io::HeightField& field,
                            std::uint64_t draw = 0);
std::vector<ScanPoint> scan(const ScannerSpec& spec, const ParticleBed& bed,
                            std::uint64_t draw = 0);

}  // namespace silosense::surface
