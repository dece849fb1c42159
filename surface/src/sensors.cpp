#include "silosense/surface/sensors.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "silosense/surface/height_grid.h"
#include "silosense/surface/particle_bed.h"

namespace silosense::surface {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// (0, 1], never 0 so that the logarithm below is finite.
double unit(std::uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 1.0) * (1.0 / 9007199254740992.0);
}

Reading finish(const NoiseSpec& noise, std::uint64_t draw, double level, double x, double y,
               double h) {
  Reading r;
  r.valid = std::isfinite(level);
  r.true_level_m = r.valid ? level : kNaN;
  r.level_m =
      r.valid ? level + noise.bias_m + noise.sigma_m * standard_normal(noise.seed, draw) : kNaN;
  r.echo_x_m = x;
  r.echo_y_m = y;
  r.echo_height_m = h;
  return r;
}

void check(const SensorSpec& spec) {
  io::Problems problems;
  spec.validate("sensor", problems);
  problems.throw_if_any();
}

bool inside_wall(double x, double y, double radius) { return std::hypot(x, y) <= radius; }

}  // namespace

SensorType parse_sensor_type(std::string_view name) {
  if (name == "laser") return SensorType::kLaser;
  if (name == "plumb-bob" || name == "plumb_bob") return SensorType::kPlumbBob;
  if (name == "radar" || name == "ultrasonic") return SensorType::kRadar;
  throw io::InputError(fmt::format(
      "sensor type '{}' is unknown; valid types: laser, plumb-bob, radar (alias ultrasonic)",
      name));
}

std::string_view to_string(SensorType type) {
  switch (type) {
    case SensorType::kLaser:
      return "laser";
    case SensorType::kPlumbBob:
      return "plumb-bob";
    case SensorType::kRadar:
      return "radar";
  }
  return "unknown";
}

double standard_normal(std::uint64_t seed, std::uint64_t draw) {
  const std::uint64_t a = splitmix64(seed ^ splitmix64(draw));
  const std::uint64_t b = splitmix64(a);
  return std::sqrt(-2.0 * std::log(unit(a))) * std::cos(2.0 * std::numbers::pi * unit(b));
}

void NoiseSpec::validate(const std::string& where, io::Problems& problems) const {
  if (!(sigma_m >= 0.0) || !std::isfinite(sigma_m))
    problems.add(
        fmt::format("{}: noise sigma_m = {:g}; it must be finite and >= 0", where, sigma_m));
  if (!std::isfinite(bias_m))
    problems.add(fmt::format("{}: noise bias_m = {:g}; it must be finite", where, bias_m));
}

SensorSpec SensorSpec::at_polar(SensorType type, double r_m, double theta_rad) {
  SensorSpec s;
  s.type = type;
  s.x_m = r_m * std::cos(theta_rad);
  s.y_m = r_m * std::sin(theta_rad);
  return s;
}

void SensorSpec::validate(const std::string& where, io::Problems& problems) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m))
    problems.add(fmt::format("{}: position ({:g}, {:g}) must be finite", where, x_m, y_m));
  if (type == SensorType::kPlumbBob &&
      (!(footprint_radius_m > 0.0) || !std::isfinite(footprint_radius_m)))
    problems.add(fmt::format("{}: plumb-bob footprint_radius_m = {:g}; it must be positive", where,
                             footprint_radius_m));
  if (type == SensorType::kRadar) {
    if (!(mount_height_m > 0.0) || !std::isfinite(mount_height_m))
      problems.add(
          fmt::format("{}: radar mount_height_m = {:g}; give the height of the antenna "
                      "above the floor (> 0)",
                      where, mount_height_m));
    if (!(beam_half_angle_rad >= 0.0) || !(beam_half_angle_rad < 0.5 * std::numbers::pi))
      problems.add(fmt::format("{}: radar beam_half_angle_rad = {:g}; it must lie in [0, pi/2)",
                               where, beam_half_angle_rad));
  }
  noise.validate(where, problems);
}

void ScannerSpec::validate(const std::string& where, io::Problems& problems) const {
  if (!(mount_height_m > 0.0) || !std::isfinite(mount_height_m))
    problems.add(fmt::format("{}: scanner mount_height_m = {:g}; it must be positive", where,
                             mount_height_m));
  if (!(max_polar_angle_rad >= 0.0) || !(max_polar_angle_rad < 0.5 * std::numbers::pi))
    problems.add(fmt::format("{}: scanner max_polar_angle_rad = {:g}; it must lie in [0, pi/2)",
                             where, max_polar_angle_rad));
  if (azimuth_count < 1 || polar_count < 0)
    problems.add(fmt::format("{}: scanner azimuth_count = {}, polar_count = {}; need >= 1 and >= 0",
                             where, azimuth_count, polar_count));
  noise.validate(where, problems);
}

Reading read_sensor(const SensorSpec& spec, const io::HeightField& f, std::uint64_t draw) {
  check(spec);
  const double x = spec.x_m, y = spec.y_m;
  const double r_wall = f.silo_radius_m;
  switch (spec.type) {
    case SensorType::kLaser: {
      const double h = inside_wall(x, y, r_wall) ? interpolate(f, x, y) : kNaN;
      return finish(spec.noise, draw, h, x, y, h);
    }
    case SensorType::kPlumbBob: {
      // The highest node in the disc (nodes outside the wall are NaN, so the clip is implicit),
      // or the interpolated centre when the disc is smaller than a grid cell.
      double best = inside_wall(x, y, r_wall) ? interpolate(f, x, y) : kNaN;
      double bx = x, by = y;
      const double rr = spec.footprint_radius_m;
      const auto i0 = static_cast<long>(std::ceil((x - rr - f.origin_x_m) / f.spacing_m));
      const auto i1 = static_cast<long>(std::floor((x + rr - f.origin_x_m) / f.spacing_m));
      const auto j0 = static_cast<long>(std::ceil((y - rr - f.origin_y_m) / f.spacing_m));
      const auto j1 = static_cast<long>(std::floor((y + rr - f.origin_y_m) / f.spacing_m));
      for (long j = std::max(0L, j0); j <= std::min(j1, static_cast<long>(f.ny) - 1); ++j) {
        for (long i = std::max(0L, i0); i <= std::min(i1, static_cast<long>(f.nx) - 1); ++i) {
          const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
          const double h = f.at(ui, uj);
          if (std::isnan(h) || std::hypot(f.x(ui) - x, f.y(uj) - y) > rr) continue;
          if (std::isnan(best) || h > best) {
            best = h;
            bx = f.x(ui);
            by = f.y(uj);
          }
        }
      }
      return finish(spec.noise, draw, best, bx, by, best);
    }
    case SensorType::kRadar: {
      const double mount = spec.mount_height_m, tan_a = std::tan(spec.beam_half_angle_rad);
      double best = kNaN, bx = x, by = y, bh = kNaN;
      if (inside_wall(x, y, r_wall)) {  // the ray along the axis of the beam
        const double h = interpolate(f, x, y);
        if (h < mount) {
          best = mount - h;
          bh = h;
        }
      }
      const double reach = mount * tan_a;
      const auto i0 = static_cast<long>(std::ceil((x - reach - f.origin_x_m) / f.spacing_m));
      const auto i1 = static_cast<long>(std::floor((x + reach - f.origin_x_m) / f.spacing_m));
      const auto j0 = static_cast<long>(std::ceil((y - reach - f.origin_y_m) / f.spacing_m));
      const auto j1 = static_cast<long>(std::floor((y + reach - f.origin_y_m) / f.spacing_m));
      for (long j = std::max(0L, j0); j <= std::min(j1, static_cast<long>(f.ny) - 1); ++j) {
        for (long i = std::max(0L, i0); i <= std::min(i1, static_cast<long>(f.nx) - 1); ++i) {
          const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
          const double h = f.at(ui, uj);
          if (std::isnan(h) || h >= mount) continue;
          const double rho = std::hypot(f.x(ui) - x, f.y(uj) - y);
          if (rho > (mount - h) * tan_a) continue;
          const double d = std::hypot(rho, mount - h);
          if (std::isnan(best) || d < best) {
            best = d;
            bx = f.x(ui);
            by = f.y(uj);
            bh = h;
          }
        }
      }
      return finish(spec.noise, draw, mount - best, bx, by, bh);
    }
  }
  return finish(spec.noise, draw, kNaN, x, y, kNaN);
}

Reading read_sensor(const SensorSpec& spec, const ParticleBed& bed, std::uint64_t draw) {
  check(spec);
  const double x = spec.x_m, y = spec.y_m;
  switch (spec.type) {
    case SensorType::kLaser: {
      const double h = inside_wall(x, y, bed.silo_radius_m()) ? bed.height_at(x, y) : kNaN;
      return finish(spec.noise, draw, h, x, y, h);
    }
    case SensorType::kPlumbBob: {
      const auto p = bed.highest_in_disc(x, y, spec.footprint_radius_m);
      if (!p) return finish(spec.noise, draw, kNaN, x, y, kNaN);
      return finish(spec.noise, draw, (*p)[2], (*p)[0], (*p)[1], (*p)[2]);
    }
    case SensorType::kRadar: {
      const auto hit = bed.nearest_in_cone({x, y, spec.mount_height_m}, spec.beam_half_angle_rad);
      if (!hit) return finish(spec.noise, draw, kNaN, x, y, kNaN);
      return finish(spec.noise, draw, spec.mount_height_m - hit->distance_m, hit->point[0],
                    hit->point[1], hit->point[2]);
    }
  }
  return finish(spec.noise, draw, kNaN, x, y, kNaN);
}

std::vector<Reading> read_sensors(const std::vector<SensorSpec>& specs,
                                  const io::HeightField& field, std::uint64_t draw) {
  std::vector<Reading> out;
  out.reserve(specs.size());
  for (const SensorSpec& s : specs) out.push_back(read_sensor(s, field, draw));
  return out;
}

std::vector<Reading> read_sensors(const std::vector<SensorSpec>& specs, const ParticleBed& bed,
                                  std::uint64_t draw) {
  std::vector<Reading> out;
  out.reserve(specs.size());
  for (const SensorSpec& s : specs) out.push_back(read_sensor(s, bed, draw));
  return out;
}

}  // namespace silosense::surface
