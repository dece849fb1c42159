#include "silosense/io/snapshot.h"

#include <numbers>

namespace silosense::io {

double Gate::area_m2() const {
  return shape == "circle" ? std::numbers::pi * radius_m * radius_m : size_x_m * size_y_m;
}

std::optional<double> MaterialRecord::get(const std::string& key) const {
  for (const auto& [k, v] : properties)
    if (k == key) return v;
  return std::nullopt;
}

}  // namespace silosense::io
