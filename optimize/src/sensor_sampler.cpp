#include "silosense/optimize/sensor_sampler.h"

#include <cmath>
#include <limits>

#include "silosense/io/silo_shape.h"

namespace silosense::optimize {

std::uint64_t stable_hash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

HeightSampler make_sensor_sampler(const surface::SensorSpec& model, double roof_angle_deg,
                                  double radius_m) {
  io::Problems problems;
  model.validate("sensor model", problems);
  problems.throw_if_any();
  io::SiloGeometry roof;
  roof.radius_m = radius_m;
  roof.height_m = model.mount_height_m;
  roof.roof_angle_deg = roof_angle_deg;
  return [model, roof](const io::HeightField& field, double x_m, double y_m) {
    surface::SensorSpec spec = model;
    spec.x_m = x_m;
    spec.y_m = y_m;
    if (roof.roof_angle_deg != 0.0) spec.mount_height_m = io::mount_height_at(roof, x_m, y_m);
    if (spec.noise.sigma_m > 0.0) {
      const auto qx = static_cast<std::int64_t>(std::llround(x_m * 1e4));
      const auto qy = static_cast<std::int64_t>(std::llround(y_m * 1e4));
      spec.noise.seed =
          model.noise.seed ^ stable_hash(std::to_string(qx) + "," + std::to_string(qy));
    }
    const std::uint64_t draw = stable_hash(field.scenario_name + "/" + field.frame_name);
    const surface::Reading r = surface::read_sensor(spec, field, draw);
    return r.valid ? r.level_m : std::numeric_limits<double>::quiet_NaN();
  };
}

}  // namespace silosense::optimize
