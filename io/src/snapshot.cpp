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

std::optional<std::size_t> WallContacts::find(const std::string& name) const {
  for (std::size_t k = 0; k < walls.size(); ++k)
    if (walls[k].name == name) return k;
  return std::nullopt;
}

}  // namespace silosense::io
