#include "silosense/io/silo_shape.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace silosense::io {
namespace {
constexpr double kPi = std::numbers::pi;
double deg(double a) { return a * kPi / 180.0; }
}  // namespace

double hopper_depth_m(const SiloGeometry& silo) {
  if (!silo.hopper) return 0.0;
  return (silo.radius_m - silo.hopper->outlet_radius_m) /
         std::tan(deg(silo.hopper->half_angle_deg));
}

double bottom_height_at(const SiloGeometry& silo, double x, double y) {
  if (!silo.hopper) return 0.0;
  const Hopper& h = *silo.hopper;
  const double R = silo.radius_m, H = hopper_depth_m(silo);
  // The section at height fraction u above the outlet (u = 1 at the transition) is the circle
  // of centre (1 - u) c and radius r_o + u k, k = R - r_o: (x, y) lies on the one with
  // |q + u c| = r_o + u k, q = (x, y) - c, a quadratic with one positive root (a < 0 < c0).
  const double cx = h.outlet_x_m, cy = h.outlet_y_m, ro = h.outlet_radius_m, k = R - ro;
  const double qx = x - cx, qy = y - cy;
  if (qx * qx + qy * qy <= ro * ro) return 0.0;  // over the outlet
  const double a = cx * cx + cy * cy - k * k;    // < 0: the outlet lies inside the wall circle
  const double b = 2.0 * (qx * cx + qy * cy) - 2.0 * ro * k;
  const double c0 = qx * qx + qy * qy - ro * ro;  // > 0
  double u = 1.0;
  if (std::abs(a) > 1e-300) {
    const double disc = std::max(0.0, b * b - 4.0 * a * c0);
    u = (-b - std::sqrt(disc)) / (2.0 * a);  // the positive root (a < 0 < c)
  } else if (b < 0.0) {
    u = -c0 / b;
  }
  return H * std::clamp(u, 0.0, 1.0);
}

double volume_below_m3(const SiloGeometry& silo, double h_m) {
  const double R = silo.radius_m;
  if (!(h_m > 0.0)) return 0.0;
  const double H = hopper_depth_m(silo);
  if (!silo.hopper) return kPi * R * R * h_m;
  const double ro = silo.hopper->outlet_radius_m;
  const double part = std::min(h_m, H);
  const double rh = ro + (R - ro) * part / H;
  const double frustum = kPi * part / 3.0 * (ro * ro + ro * rh + rh * rh);
  return frustum + kPi * R * R * std::max(0.0, h_m - H);
}

double bottom_solid_volume_m3(const SiloGeometry& silo) {
  if (!silo.hopper) return 0.0;
  const double H = hopper_depth_m(silo);
  return kPi * silo.radius_m * silo.radius_m * H - volume_below_m3(silo, H);
}

double mount_height_at(const SiloGeometry& silo, double x_m, double y_m) {
  const double r = std::min(std::hypot(x_m, y_m), silo.radius_m);
  if (silo.roof_angle_deg == 0.0) return silo.height_m;
  return silo.height_m + (silo.radius_m - r) * std::tan(deg(silo.roof_angle_deg));
}

}  // namespace silosense::io
