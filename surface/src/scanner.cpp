// The 3D scanner: a fan of rays from one mount, each giving one point of the bed.
#include <cmath>
#include <numbers>

#include "silosense/surface/height_grid.h"
#include "silosense/surface/particle_bed.h"
#include "silosense/surface/sensors.h"

namespace silosense::surface {
namespace {

// Noise of ray k in draw d; rays of one draw never share a deviate with another draw.
constexpr std::uint64_t kRayStride = std::uint64_t{1} << 32;

std::vector<std::array<double, 3>> fan(const ScannerSpec& spec) {
  std::vector<std::array<double, 3>> dirs{{0.0, 0.0, -1.0}};
  for (int p = 0; p < spec.polar_count; ++p) {
    const double theta = spec.max_polar_angle_rad * (p + 1) / spec.polar_count;
    for (int a = 0; a < spec.azimuth_count; ++a) {
      const double phi = 2.0 * std::numbers::pi * a / spec.azimuth_count;
      dirs.push_back(
          {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta)});
    }
  }
  return dirs;
}

void check(const ScannerSpec& spec) {
  io::Problems problems;
  spec.validate("scanner", problems);
  problems.throw_if_any();
}

ScanPoint noisy_point(const ScannerSpec& spec, const std::array<double, 3>& u, double range,
                      std::uint64_t draw, std::size_t k) {
  const double noisy = range + spec.noise.bias_m +
                       spec.noise.sigma_m * standard_normal(spec.noise.seed, draw * kRayStride + k);
  return {spec.x_m + noisy * u[0], spec.y_m + noisy * u[1], spec.mount_height_m + noisy * u[2],
          noisy};
}

// Marches at half a spacing along the ray over the interpolated field, then bisects the crossing.
std::optional<double> march(const io::HeightField& f, const std::array<double, 3>& o,
                            const std::array<double, 3>& u) {
  const double step = 0.5 * f.spacing_m;
  const auto below = [&](double t) {
    const double h = interpolate(f, o[0] + t * u[0], o[1] + t * u[1]);
    return std::isnan(h) ? std::optional<bool>() : std::optional<bool>(o[2] + t * u[2] <= h);
  };
  const double t_floor = -o[2] / u[2];
  double t_prev = 0.0;
  for (double t = step; t <= t_floor + step; t += step) {
    const double tc = std::min(t, t_floor);
    const auto b = below(tc);
    if (!b) {
      if (std::hypot(o[0] + tc * u[0], o[1] + tc * u[1]) > f.silo_radius_m && tc > 0.0 &&
          std::hypot(o[0], o[1]) <= f.silo_radius_m)
        return std::nullopt;  // left through the wall
      t_prev = tc;
      continue;
    }
    if (*b) {
      double lo = t_prev, hi = tc;
      for (int it = 0; it < 40; ++it) {
        const double mid = 0.5 * (lo + hi);
        const auto bm = below(mid);
        if (bm && *bm)
          hi = mid;
        else
          lo = mid;
      }
      return hi;
    }
    t_prev = tc;
  }
  return std::nullopt;
}

}  // namespace

std::vector<ScanPoint> scan(const ScannerSpec& spec, const io::HeightField& field,
                            std::uint64_t draw) {
  check(spec);
  std::vector<ScanPoint> out;
  const auto dirs = fan(spec);
  const std::array<double, 3> o{spec.x_m, spec.y_m, spec.mount_height_m};
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    if (const auto t = march(field, o, dirs[k]))
      out.push_back(noisy_point(spec, dirs[k], *t, draw, k));
  }
  return out;
}

std::vector<ScanPoint> scan(const ScannerSpec& spec, const ParticleBed& bed, std::uint64_t draw) {
  check(spec);
  std::vector<ScanPoint> out;
  const auto dirs = fan(spec);
  const std::array<double, 3> o{spec.x_m, spec.y_m, spec.mount_height_m};
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    if (const auto hit = bed.cast(o, dirs[k]))
      out.push_back(noisy_point(spec, dirs[k], hit->distance_m, draw, k));
  }
  return out;
}

}  // namespace silosense::surface
