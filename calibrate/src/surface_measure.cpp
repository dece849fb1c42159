#include "surface_measure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace silosense::calibrate {

double surface_level(const io::Frame& f, double x, double y, double footprint, double floor_z) {
  double top = floor_z;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double r = f.radius[i];
    const double d = std::hypot(f.position[i][0] - x, f.position[i][1] - y);
    if (d >= r + footprint) continue;
    const double e = std::max(0.0, d - footprint);
    top = std::max(top, f.position[i][2] + std::sqrt(r * r - e * e));
  }
  return top - floor_z;
}

double repose_angle_deg(const io::Frame& f, double R, double floor_z) {
  double rmax = 0.0;
  for (double r : f.radius) rmax = std::max(rmax, r);
  if (f.size() == 0 || !(rmax > 0.0)) return 0.0;
  const double r_lo = 0.1 * R, r_hi = 0.9 * R, width = 2.0 * rmax;
  const int rings = std::max(1, static_cast<int>((r_hi - r_lo) / width));
  const int sectors = 16;
  std::vector<double> top(static_cast<std::size_t>(rings * sectors), -1e300);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double x = f.position[i][0], y = f.position[i][1], z = f.position[i][2];
    const double rho = std::hypot(x, y);
    if (rho < r_lo || rho >= r_hi || z < floor_z) continue;
    const int ring = std::min(rings - 1, static_cast<int>((rho - r_lo) / (r_hi - r_lo) * rings));
    const double a = std::atan2(y, x) + std::numbers::pi;
    const int sector = std::min(sectors - 1, static_cast<int>(a / (2 * std::numbers::pi) * sectors));
    auto& t = top[static_cast<std::size_t>(ring * sectors + sector)];
    t = std::max(t, z + f.radius[i]);
  }
  std::vector<double> xs, ys;
  std::vector<char> ring_used(static_cast<std::size_t>(rings), 0);
  for (int ring = 0; ring < rings; ++ring)
    for (int s = 0; s < sectors; ++s) {
      const double t = top[static_cast<std::size_t>(ring * sectors + s)];
      if (t < -1e299) continue;
      xs.push_back(r_lo + (ring + 0.5) * (r_hi - r_lo) / rings);
      ys.push_back(t);
      ring_used[static_cast<std::size_t>(ring)] = 1;
    }
  if (std::count(ring_used.begin(), ring_used.end(), 1) < 3) return 0.0;
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) mx += xs[k], my += ys[k];
  mx /= static_cast<double>(xs.size());
  my /= static_cast<double>(xs.size());
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    sxy += (xs[k] - mx) * (ys[k] - my);
    sxx += (xs[k] - mx) * (xs[k] - mx);
  }
  return sxx > 0 ? std::atan(std::abs(sxy / sxx)) * 180.0 / std::numbers::pi : 0.0;
}

}  // namespace silosense::calibrate
