#include "silosense/dem/hertz_mindlin.h"

#include <map>
#include <mutex>
#include <utility>

namespace silosense::dem {

double hertz_restitution(double damping_factor, bool normal_tension) {
  // Normal motion in Hertz units (x: overlap, unit approach speed): x'' = -x^1.5 - c x^0.25 x',
  // c = g sqrt(1.5); RK4 from x = 0, x' = 1 until the overlap (or, clamped, the force) vanishes.
  // The step is small against the elastic contact time (~3.22 in these units).
  const double c = damping_factor * std::sqrt(1.5);
  auto accel = [&](double x, double v) {
    const double xp = std::max(x, 0.0);
    double a = -xp * std::sqrt(xp) - c * std::sqrt(std::sqrt(xp)) * v;
    if (!normal_tension) a = std::min(a, 0.0);
    return a;
  };
  const double h = 2e-4;
  double x = 0.0;
  double v = 1.0;
  for (int k = 0; k < 1000000; ++k) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0) return std::max(-vn, 0.0);
    if (!normal_tension && v < 0.0 && accel(xn, vn) >= 0.0)
      return -vn;                          // force is zero: free flight
    if (v < 0.0 && vn >= 0.0) return 0.0;  // captured (tension with heavy damping)
    x = xn;
    v = vn;
  }
  return 0.0;
}

double restitution_damping_factor(double restitution, bool normal_tension) {
  if (restitution >= 1.0) return 0.0;
  static std::mutex mutex;
  static std::map<std::pair<double, bool>, double> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_pair(restitution, normal_tension);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  // e(g) falls monotonically from 1 at g = 0: bisect.
  double lo = 0.0;
  double hi = 1.0;
  while (hertz_restitution(hi, normal_tension) > restitution && hi < 1e3) hi *= 2.0;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hertz_restitution(mid, normal_tension) > restitution ? lo : hi) = mid;
  }
  const double g = 0.5 * (lo + hi);
  cache.emplace(key, g);
  return g;
}

}  // namespace silosense::dem
