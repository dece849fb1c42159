#pragma once
// The surface of one snapshot as a plain value: a regular grid of bed-top heights over the silo
// floor. Written by `silosense volume` into a surface file (docs/formats.md), read by optimize/.
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace silosense::io {

struct HeightField {
  // Grid node (i, j) sits at x = origin_x_m + i * spacing_m, y = origin_y_m + j * spacing_m.
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double spacing_m = 0.0;
  std::size_t nx = 0;
  std::size_t ny = 0;
  // Height of the bed top above the floor [m], row-major with x fastest: h[j * nx + i].
  // NaN outside the wall circle.
  std::vector<double> height_m;

  double silo_radius_m = 0.0;
  double time_s = 0.0;
  double reference_volume_m3 = 0.0;  // TIN volume inside the wall (the truth estimates face)
  std::string scenario_name;
  std::string frame_name;
  std::string stage;  // the run frame's stage (io::kStageFill, ...); empty when not known

  double at(std::size_t i, std::size_t j) const { return height_m[j * nx + i]; }
  double x(std::size_t i) const { return origin_x_m + static_cast<double>(i) * spacing_m; }
  double y(std::size_t j) const { return origin_y_m + static_cast<double>(j) * spacing_m; }
  static constexpr double kOutside = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace silosense::io
