#pragma once
// The spheres of one frame that form the bed, in a 2D bucket grid of columns, with exact ray
// queries on them. Built once per frame; every query is const and thread-safe.
//
// Which particles count (docs/surface.md):
//  - centre below the floor: falling out through a gate, ignored;
//  - centre farther than radius + wall tolerance outside the wall: input error (wrong geometry or
//    units), or ignored with `reject_outside = false`;
//  - in flight: speed above in_flight_speed_m_s and no contact with any other sphere or the
//    floor (gap above contact_tolerance * radius): ignored when exclude_in_flight.
// Gaps where a vertical ray hits no sphere read the bottom: the floor, height 0, or under a
// hopper the cone's surface (io::bottom_height_at), so that a height field is never below the
// silo's inside and its volume minus io::bottom_solid_volume_m3 is the bed's.
#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "silosense/io/snapshot.h"

namespace silosense::surface {

struct BedOptions {
  bool exclude_in_flight = true;
  double in_flight_speed_m_s = 0.5;
  double contact_tolerance = 0.05;  // fraction of the smaller radius
  bool reject_outside = true;
  double wall_tolerance = 0.05;  // fraction of the particle radius beyond the wall
};

struct BedStats {
  std::size_t frame_particles = 0;
  std::size_t used = 0;
  std::size_t below_floor = 0;
  std::size_t outside_wall = 0;
  std::size_t in_flight = 0;
  double min_radius_m = 0.0;
  double max_radius_m = 0.0;
  double mean_radius_m = 0.0;
  double solid_volume_m3 = 0.0;  // sum of the used particles' volumes
};

struct RayHit {
  std::array<double, 3> point{};  // x, y, height above the floor
  double distance_m = 0.0;
  bool on_floor = false;
};

class ParticleBed {
 public:
  // Throws io::InputError for an empty frame, non-finite positions or radii, non-positive radii,
  // particles outside the silo (see above) and a silo without a positive radius.
  ParticleBed(const io::Frame& frame, const io::SiloGeometry& silo, const BedOptions& options = {});
  ~ParticleBed();
  ParticleBed(ParticleBed&&) noexcept;
  ParticleBed& operator=(ParticleBed&&) noexcept;

  double silo_radius_m() const;
  double time_s() const;
  const BedStats& stats() const;

  // Height above the floor of the silo's bottom surface at (x, y): 0, or a hopper's cone.
  double bottom_at(double x_m, double y_m) const;
  // Height above the floor of the first hit of a vertical ray down through (x, y); the bottom
  // (bottom_at) on a gap.
  double height_at(double x_m, double y_m) const;
  // Highest bed point over the disc of radius r around (x, y), clipped to the wall circle.
  // Returns the point (x, y, height); nullopt when the disc misses the silo.
  std::optional<std::array<double, 3>> highest_in_disc(double x_m, double y_m, double r_m) const;
  // Nearest bed point (spheres or floor, inside the wall) to `apex` (height above floor) within
  // the downward cone of the given half-angle.
  std::optional<RayHit> nearest_in_cone(const std::array<double, 3>& apex,
                                        double half_angle_rad) const;
  // First hit of a ray from `origin` along the unit `direction` (heights above the floor);
  // nullopt when it leaves the wall circle first or points upwards.
  std::optional<RayHit> cast(const std::array<double, 3>& origin,
                             const std::array<double, 3>& direction) const;

  // The top points (x, y, height) of the spheres whose top no other sphere covers: the maxima of
  // the envelope, which a grid samples only by chance.
  std::vector<std::array<double, 3>> visible_tops() const;

  // Sphere access for the volume and porosity code: centres use heights above the floor.
  std::size_t size() const;
  std::array<double, 3> centre(std::size_t k) const;
  double radius(std::size_t k) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace silosense::surface
