#include "silosense/surface/heap_angle.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "silosense/io/errors.h"
#include "silosense/surface/particle_bed.h"

namespace silosense::surface {

HeapAngle measure_heap_angle(const io::Frame& frame, const io::SiloGeometry& silo,
                             const HeapAngleOptions& options) {
  HeapAngle out;
  double n = 0.0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if (frame.position[i][2] < silo.floor_z_m) continue;
    out.axis[0] += frame.position[i][0];
    out.axis[1] += frame.position[i][1];
    out.mean_diameter_m += 2.0 * frame.radius[i];
    n += 1.0;
  }
  if (n == 0.0)
    throw io::InputError(
        fmt::format("frame at t = {:g} s: no grain above the floor, no heap to "
                    "measure",
                    frame.time_s));
  out.axis[0] /= n;
  out.axis[1] /= n;
  out.mean_diameter_m /= n;
  if (options.in_silo) {
    if (!(options.radius_low >= 0.0 && options.radius_low < options.radius_high &&
          options.radius_high <= 1.0))
      throw io::InputError(
          fmt::format("heap angle in a silo: radius_low = {:g} and radius_high = "
                      "{:g} must satisfy 0 <= radius_low < radius_high <= 1 "
                      "(fractions of the silo radius)",
                      options.radius_low, options.radius_high));
    out.axis = {0.0, 0.0};
  }
  const double d = out.mean_diameter_m;
  const ParticleBed bed(frame, silo);

  // Grid of d/4 over the wall disc, centred on the heap axis.
  const double h = 0.25 * d, R = silo.radius_m;
  const int nodes = static_cast<int>(std::ceil(2.0 * R / h));
  struct Point {
    double r, z;
  };
  std::vector<Point> pts;
  for (int ix = 0; ix < nodes; ++ix)
    for (int iy = 0; iy < nodes; ++iy) {
      const double x = out.axis[0] - R + (ix + 0.5) * h, y = out.axis[1] - R + (iy + 0.5) * h;
      if (std::hypot(x, y) > R) continue;
      pts.push_back({std::hypot(x - out.axis[0], y - out.axis[1]), bed.height_at(x, y)});
    }

  // Profile in bins of d/2; the flank walks outwards from the first bin below band_high to the
  // first below band_low.
  const double width = 0.5 * d;
  double rmax = 0.0;
  for (const auto& p : pts) rmax = std::max(rmax, p.r);
  const auto bins = static_cast<std::size_t>(rmax / width) + 1;
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  double peak = 0.0, peak_n = 0.0;
  for (const auto& p : pts) {
    const auto b = static_cast<std::size_t>(p.r / width);
    sum[b] += p.z;
    count[b] += 1.0;
    if (p.r <= d) {
      peak += p.z;
      peak_n += 1.0;
    }
  }
  out.peak_m = peak_n > 0.0 ? peak / peak_n : 0.0;
  auto mean = [&](std::size_t b) { return count[b] > 0 ? sum[b] / count[b] : 0.0; };
  if (options.in_silo) {
    // The band is fixed; it needs grains in at least 3 of its profile bins.
    out.flank_in_m = options.radius_low * R;
    out.flank_out_m = options.radius_high * R;
    int held = 0;
    for (std::size_t b = 0; b < bins; ++b) {
      const double centre = (static_cast<double>(b) + 0.5) * width;
      if (centre >= out.flank_in_m && centre < out.flank_out_m && mean(b) > 0.0) ++held;
    }
    if (held < 3)
      throw io::InputError(fmt::format(
          "frame at t = {:g} s: no bed surface to fit (grains in {} profile bins between {:g} R "
          "and {:g} R, fewer than 3; {} grains above the floor)",
          frame.time_s, held, options.radius_low, options.radius_high,
          static_cast<std::size_t>(n)));
  } else {
    std::size_t first = 0;
    while (first < bins && mean(first) >= options.band_high * out.peak_m) ++first;
    std::size_t last = first;
    while (last < bins && mean(last) >= options.band_low * out.peak_m) ++last;
    std::size_t toe = last;
    while (toe < bins && mean(toe) >= 0.05 * out.peak_m) ++toe;
    out.flank_in_m = static_cast<double>(first) * width;
    out.flank_out_m = static_cast<double>(last) * width;
    out.toe_m = static_cast<double>(toe) * width;
    if (!(out.peak_m > 0.0) || last < first + 3)
      throw io::InputError(fmt::format(
          "frame at t = {:g} s: no heap flank to fit (peak {:.3g} m, flank {:.3g}-{:.3g} m: fewer "
          "than 3 profile bins between {:g} and {:g} of the peak); the bed is flat or a single "
          "layer",
          frame.time_s, out.peak_m, out.flank_in_m, out.flank_out_m, options.band_low,
          options.band_high));
  }

  // In a silo, grid points that read the bare floor (a crater down to the floor, a gap through
  // the bed) are left out: the angle is the slope of the grains, not of the floor between them.
  const auto in_flank = [&](const Point& p) {
    return p.r >= out.flank_in_m && p.r < out.flank_out_m && (!options.in_silo || p.z > 0.0);
  };
  double sr = 0, sz = 0, srr = 0, srz = 0, k = 0;
  for (const auto& p : pts)
    if (in_flank(p)) {
      sr += p.r;
      sz += p.z;
      srr += p.r * p.r;
      srz += p.r * p.z;
      k += 1.0;
    }
  out.points = static_cast<std::size_t>(k);
  const double sxx = srr - sr * sr / k;
  const double slope = (srz - sr * sz / k) / sxx;
  const double intercept = (sz - slope * sr) / k;
  double ss = 0.0;
  for (const auto& p : pts)
    if (in_flank(p)) {
      const double e = p.z - (slope * p.r + intercept);
      ss += e * e;
    }
  out.angle_deg = std::atan(options.in_silo ? std::abs(slope) : -slope) * 180.0 / std::numbers::pi;
  const double se = 4.0 * std::sqrt(ss / (k - 2.0) / sxx);
  out.angle_se_deg = se / (1.0 + slope * slope) * 180.0 / std::numbers::pi;
  return out;
}

}  // namespace silosense::surface
