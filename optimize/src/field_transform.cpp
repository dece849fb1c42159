#include "silosense/optimize/field_transform.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace silosense::optimize {
namespace {

// Bilinear value at (x, y) from the finite corners only; NaN when none is finite.
double bilinear_inside(const io::HeightField& f, double x, double y) {
  const double gx = (x - f.origin_x_m) / f.spacing_m;
  const double gy = (y - f.origin_y_m) / f.spacing_m;
  const double fx = std::floor(gx), fy = std::floor(gy);
  const double tx = gx - fx, ty = gy - fy;
  double sum = 0.0, weight = 0.0;
  for (int dj = 0; dj <= 1; ++dj) {
    for (int di = 0; di <= 1; ++di) {
      const long i = static_cast<long>(fx) + di, j = static_cast<long>(fy) + dj;
      if (i < 0 || j < 0 || i >= static_cast<long>(f.nx) || j >= static_cast<long>(f.ny)) continue;
      const double h = f.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
      if (!std::isfinite(h)) continue;
      const double w = (di != 0 ? tx : 1.0 - tx) * (dj != 0 ? ty : 1.0 - ty);
      sum += w * h, weight += w;
    }
  }
  return weight > 1e-12 ? sum / weight : io::HeightField::kOutside;
}

}  // namespace

io::HeightField rotated_about_axis(const io::HeightField& field, double angle_rad) {
  io::HeightField out = field;
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  for (std::size_t j = 0; j < field.ny; ++j) {
    for (std::size_t i = 0; i < field.nx; ++i) {
      double& h = out.height_m[j * field.nx + i];
      if (!std::isfinite(field.at(i, j))) continue;  // outside the wall stays outside
      // The rotated surface at p is the original at R(-alpha) p.
      const double x = field.x(i), y = field.y(j);
      const double v = bilinear_inside(field, c * x + s * y, -s * x + c * y);
      h = std::isfinite(v) ? v : field.at(i, j);
    }
  }
  out.frame_name =
      fmt::format("{}@{:.0f}deg", field.frame_name, angle_rad * 180.0 / std::numbers::pi);
  return out;
}

std::vector<io::HeightField> at_gate_angles(std::span<const io::HeightField> fields,
                                            std::span<const double> angles_rad) {
  std::vector<io::HeightField> out;
  out.reserve(fields.size() * angles_rad.size());
  for (const io::HeightField& f : fields) {
    for (double a : angles_rad) out.push_back(a == 0.0 ? f : rotated_about_axis(f, a));
  }
  return out;
}

std::vector<double> even_angles(int n) {
  std::vector<double> out;
  for (int i = 0; i < n; ++i) out.push_back(2.0 * std::numbers::pi * i / n);
  return out;
}

}  // namespace silosense::optimize
