#pragma once
// Analytic surfaces on a regular grid, for tests of optimize/: the truth is the integral of the
// analytic function over the disk (fine polar midpoint quadrature), the readings come from a
// bilinear sampler of the grid (a stand-in for surface/'s laser sensor, tests only).
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "silosense/io/height_field.h"
#include "silosense/optimize/reading.h"

namespace silosense::optimize::testing {

using Surface = std::function<double(double x, double y)>;
inline constexpr double kRadius = 0.8;  // the thesis' 1.6 m model silo
inline constexpr double kHeight = 1.0;

inline double disk_integral(const Surface& h, double radius, int nr = 400, int nt = 720) {
  double sum = 0.0;
  const double dr = radius / nr, dt = 2.0 * std::numbers::pi / nt;
  for (int i = 0; i < nr; ++i) {
    const double r = (i + 0.5) * dr;
    for (int j = 0; j < nt; ++j) {
      const double t = (j + 0.5) * dt;
      sum += h(r * std::cos(t), r * std::sin(t)) * r * dr * dt;
    }
  }
  return sum;
}

// Grid with `cells` intervals across the diameter (node spacing 2R / cells), one ring of nodes
// beyond the wall kept finite so that bilinear reads near the wall see real values.
inline io::HeightField make_field(const Surface& h, const std::string& name, int cells = 200,
                                  double radius = kRadius, bool exact_volume = true) {
  io::HeightField f;
  f.silo_radius_m = radius;
  f.spacing_m = 2.0 * radius / cells;
  f.nx = f.ny = static_cast<std::size_t>(cells + 3);
  f.origin_x_m = f.origin_y_m = -radius - f.spacing_m;
  f.height_m.resize(f.nx * f.ny);
  for (std::size_t j = 0; j < f.ny; ++j) {
    for (std::size_t i = 0; i < f.nx; ++i) {
      const double x = f.x(i), y = f.y(j);
      const bool near = std::hypot(x, y) <= radius + 1.5 * f.spacing_m;
      f.height_m[j * f.nx + i] = near ? h(x, y) : io::HeightField::kOutside;
    }
  }
  f.reference_volume_m3 =
      exact_volume ? disk_integral(h, radius) : disk_integral(h, radius, 100, 180);
  f.scenario_name = "synthetic";
  f.frame_name = name;
  return f;
}

inline double bilinear(const io::HeightField& f, double x, double y) {
  const double gx = (x - f.origin_x_m) / f.spacing_m, gy = (y - f.origin_y_m) / f.spacing_m;
  const auto i = static_cast<std::size_t>(std::clamp(std::floor(gx), 0.0, double(f.nx - 2)));
  const auto j = static_cast<std::size_t>(std::clamp(std::floor(gy), 0.0, double(f.ny - 2)));
  const double tx = gx - double(i), ty = gy - double(j);
  return (1 - tx) * (1 - ty) * f.at(i, j) + tx * (1 - ty) * f.at(i + 1, j) +
         (1 - tx) * ty * f.at(i, j + 1) + tx * ty * f.at(i + 1, j + 1);
}

inline HeightSampler bilinear_sampler() { return &bilinear; }

inline Surface cone(double h0, double slope) {
  return [=](double x, double y) { return h0 + slope * std::hypot(x, y); };
}
inline Surface tilted_plane(double h0, double tilt, double azimuth) {
  return [=](double x, double y) {
    return h0 + tilt * (x * std::cos(azimuth) + y * std::sin(azimuth));
  };
}
// Side discharge: a funnel of slope s about a gate at r = gate_r on azimuth phi, floored at 0.
inline Surface side_crater(double h0, double slope, double phi, double gate_r = 0.75 * kRadius) {
  const double gx = gate_r * std::cos(phi), gy = gate_r * std::sin(phi);
  return [=](double x, double y) {
    return std::max(0.0, h0 + slope * (std::hypot(x - gx, y - gy) - 0.9 * kRadius));
  };
}

inline std::vector<io::HeightField> cone_set(int cells = 200) {
  std::vector<io::HeightField> out;
  int n = 0;
  for (double h0 : {0.45, 0.7}) {
    for (double s : {-0.45, -0.2, 0.2, 0.45}) {
      out.push_back(make_field(cone(h0, s), "cone" + std::to_string(n++), cells));
    }
  }
  return out;
}

}  // namespace silosense::optimize::testing
