#include "silosense/surface/frame_volume.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "silosense/io/errors.h"
#include "silosense/io/silo_shape.h"

namespace silosense::surface {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Lowest surface node over the disc of radius r around (x, y); NaN when the disc holds none.
double lowest_surface(const io::HeightField& f, double x, double y, double r) {
  double low = kNaN;
  for (std::size_t j = 0; j < f.ny; ++j) {
    if (std::abs(f.y(j) - y) > r) continue;
    for (std::size_t i = 0; i < f.nx; ++i) {
      const double h = f.at(i, j);
      if (std::isnan(h) || std::hypot(f.x(i) - x, f.y(j) - y) > r) continue;
      if (std::isnan(low) || h < low) low = h;
    }
  }
  return low;
}

// Calls fn(x, y, top) for every candidate sphere axis on the 2 rho lattice that fits inside the
// wall, with top the lowest surface node within rho + margin of it.
template <class Fn>
void for_each_axis(const io::HeightField& f, double rho, double margin, Fn fn) {
  const double wall = f.silo_radius_m;
  const int n = static_cast<int>(std::floor(wall / (2.0 * rho)));
  for (int j = -n; j <= n; ++j) {
    for (int i = -n; i <= n; ++i) {
      const double x = 2.0 * rho * i, y = 2.0 * rho * j;
      if (std::hypot(x, y) + rho + margin > wall) continue;
      fn(x, y, lowest_surface(f, x, y, rho + margin));
    }
  }
}

// The highest point of the silo's bottom within `reach` of (x, y), sampled at the centre and
// 16 points of the circle (a hopper's cone rises monotonically away from its outlet); 0 for a
// flat floor.
double bottom_under(const ParticleBed& bed, double x, double y, double reach) {
  double top = bed.bottom_at(x, y);
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * kPi * k / 16.0;
    top = std::max(top, bed.bottom_at(x + reach * std::cos(a), y + reach * std::sin(a)));
  }
  return top;
}

std::vector<std::array<double, 3>> place_spheres(const io::HeightField& f, const ParticleBed& bed,
                                                 double rho, double margin) {
  std::vector<std::array<double, 3>> centres;
  for_each_axis(f, rho, margin, [&](double x, double y, double top) {
    const double z0 = bottom_under(bed, x, y, rho + margin) + margin + rho;
    for (double z = z0; z + rho + margin <= top; z += 2.0 * rho) centres.push_back({x, y, z});
  });
  return centres;
}

// The most bed place_spheres finds under one sphere axis: the highest of the lowest surface
// nodes within rho + margin of the candidate axes; NaN when no axis fits inside the wall.
double deepest_spot(const io::HeightField& f, double rho, double margin) {
  double best = kNaN;
  for_each_axis(f, rho, margin, [&](double, double, double top) {
    if (!std::isnan(top) && !(top <= best)) best = top;
  });
  return best;
}

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t x = (state += 0x9e3779b97f4a7c15ULL);
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double uniform(std::uint64_t& state) {
  return static_cast<double>(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

double envelope_volume(const ParticleBed& bed, double spacing_m, int sub, std::uint64_t seed) {
  const double wall = bed.silo_radius_m();
  const double h = spacing_m / sub;
  const int n = static_cast<int>(std::ceil(wall / h));
  std::uint64_t state = seed;
  double sum = 0.0;
  for (int j = -n; j < n; ++j) {
    for (int i = -n; i < n; ++i) {
      const double x = (i + uniform(state)) * h, y = (j + uniform(state)) * h;
      if (x * x + y * y <= wall * wall) sum += bed.height_at(x, y);
    }
  }
  return sum * h * h;
}

double sphere_overlap_volume(double a, double b, double d) {
  if (d >= a + b) return 0.0;
  if (d <= std::abs(a - b)) {
    const double r = std::min(a, b);
    return 4.0 / 3.0 * kPi * r * r * r;
  }
  const double s = a + b - d;
  return kPi * s * s * (d * d + 2.0 * d * (a + b) - 3.0 * (a - b) * (a - b)) / (12.0 * d);
}

PorosityMeasurement measure_porosity(const ParticleBed& bed, const io::HeightField& field,
                                     const PorosityOptions& options) {
  PorosityMeasurement out;
  out.porosity = kNaN;
  const double r_mean = bed.stats().mean_radius_m;
  if (bed.size() == 0 || !(r_mean > 0.0)) {
    out.why_not_measured = "no grains in the bed";
    return out;
  }
  const double margin = options.wall_margin_radii * r_mean;
  std::vector<std::array<double, 3>> centres;
  double rho = options.sphere_radius_m;
  double smallest = rho > 0.0 ? rho : 3.0 * r_mean;  // the smallest sphere tried
  if (rho > 0.0) {
    centres = place_spheres(field, bed, rho, margin);
  } else {
    for (rho = std::min(0.25 * field.silo_radius_m, 10.0 * r_mean); rho >= 3.0 * r_mean;
         rho *= 0.75) {
      smallest = rho;
      centres = place_spheres(field, bed, rho, margin);
      if (!centres.empty()) break;
    }
  }
  if (centres.empty()) {
    // place_spheres: a sphere needs rho + margin to the wall, and 2 (rho + margin) of bed under
    // the lowest surface node within rho + margin of its axis.
    const double need = 2.0 * (smallest + margin);
    const double best = deepest_spot(field, smallest, margin);
    out.why_not_measured = fmt::format(
        "no measurement sphere fits in the bed: the smallest (radius {:.3g} m = {:.2g} mean grain "
        "radii, kept {:.3g} m = {:g} radii from the wall, the floor and the surface) needs a silo "
        "radius of {:.3g} m and {:.3g} m of bed under the lowest surface point within {:.3g} m of "
        "its axis; {} (the surface is {:.3g} m high on average). Porosity and the particle-based "
        "volume need a bed deeper in grain radii; the TIN and envelope volumes do not",
        smallest, smallest / r_mean, margin, options.wall_margin_radii, smallest + margin, need,
        smallest + margin,
        std::isnan(best) ? fmt::format("this silo's radius is {:.3g} m", field.silo_radius_m)
                         : fmt::format("this bed offers at most {:.3g} m", best),
        height_stats(field).mean_m);
    return out;
  }
  // Spread the kept spheres evenly over the candidates (bottom to top, centre to wall).
  const std::size_t keep = std::min(centres.size(), std::max<std::size_t>(1, options.max_spheres));
  double solid_sum = 0.0, volume_sum = 0.0;
  for (std::size_t s = 0; s < keep; ++s) {
    const auto& c = centres[s * centres.size() / keep];
    double solid = 0.0;
    for (std::size_t k = 0; k < bed.size(); ++k) {
      const auto p = bed.centre(k);
      const double d = std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) +
                                 (p[2] - c[2]) * (p[2] - c[2]));
      if (d < rho + bed.radius(k)) solid += sphere_overlap_volume(rho, bed.radius(k), d);
    }
    const double volume = 4.0 / 3.0 * kPi * rho * rho * rho;
    out.spheres.push_back({c, rho, 1.0 - solid / volume});
    solid_sum += solid;
    volume_sum += volume;
  }
  out.porosity = 1.0 - solid_sum / volume_sum;
  return out;
}

FrameSurface analyse_frame(const io::Frame& frame, const io::RunInfo& info,
                           const VolumeOptions& options) {
  if (!info.silo) {
    throw io::InputError(
        "run file: no silo geometry (/silo with radius_m, height_m, floor_z_m); the volume "
        "inside the wall needs it. Re-run `silosense simulate`, or add /silo when importing");
  }
  FrameSurface s = analyse_frame(frame, *info.silo, options);
  s.field.scenario_name = info.scenario_name;
  return s;
}

FrameSurface analyse_frame(const io::Frame& frame, const io::SiloGeometry& silo,
                           const VolumeOptions& options) {
  FrameSurface out;
  const ParticleBed bed(frame, silo, options.bed);
  FrameVolume& v = out.volume;
  v.time_s = frame.time_s;
  v.bed = bed.stats();

  auto t0 = std::chrono::steady_clock::now();
  out.field = make_height_field(bed, options.grid);
  v.height_field_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  std::vector<Eigen::Vector3d> tops;
  for (const auto& t : bed.visible_tops()) tops.emplace_back(t[0], t[1], t[2]);
  out.mesh = triangulate(tin_points(
      out.field, [&bed](double x, double y) { return bed.height_at(x, y); }, tops));
  // Under a hopper the field reads the cone where no grain lies: the solid under the bottom
  // surface comes off every volume integrated over the disc (0 for a flat floor).
  const double bottom_solid = io::bottom_solid_volume_m3(silo);
  v.tin_volume_m3 = integrate_over_disk(out.mesh, silo.radius_m).volume_m3 - bottom_solid;
  v.tin_s = seconds_since(t0);
  out.field.reference_volume_m3 = v.tin_volume_m3;
  v.envelope_volume_m3 = envelope_volume(bed, out.field.spacing_m) - bottom_solid;
  v.heights = height_stats(out.field);

  v.smoothing_scale_m =
      options.smoothing_scale_m > 0.0 ? options.smoothing_scale_m : 2.0 * v.bed.mean_radius_m;
  v.smoothed_volume_m3 =
      v.smoothing_scale_m > 0.0
          ? tin_volume(smooth(out.field, v.smoothing_scale_m)).volume_m3 - bottom_solid
          : v.tin_volume_m3;

  const PorosityMeasurement porosity = measure_porosity(bed, out.field, options.porosity);
  v.porosity = porosity.porosity;
  v.measurement_spheres = porosity.spheres.size();
  v.porosity_note = porosity.why_not_measured;
  v.solid_volume_m3 = v.bed.solid_volume_m3;
  v.particle_volume_m3 = v.solid_volume_m3 / (1.0 - v.porosity);
  if (bed.size() == 0) v.particle_volume_m3 = 0.0;
  if (silo.hopper)
    v.fill_fraction = v.tin_volume_m3 / io::volume_below_m3(silo, silo.height_m);
  else
    v.fill_fraction = silo.height_m > 0.0
                          ? v.tin_volume_m3 / (kPi * silo.radius_m * silo.radius_m * silo.height_m)
                          : kNaN;
  return out;
}

}  // namespace silosense::surface
