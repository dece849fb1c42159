#include "silosense/dem/material.h"

#include <fmt/format.h>

namespace silosense::dem {

io::MaterialRecord Material::record() const {
  return {name,
          {{"density", density},
           {"kn", kn},
           {"ks", ks},
           {"friction", friction},
           {"damping_normal", damping_normal},
           {"damping_shear", damping_shear},
           {"young_modulus", young_modulus},
           {"poisson_ratio", poisson_ratio},
           {"restitution", restitution},
           {"rolling_friction", rolling_friction},
           {"rolling_damping", rolling_damping},
           {"bond_normal_strength", bond_normal_strength},
           {"bond_shear_strength", bond_shear_strength}}};
}

void check_range(io::Problems& problems, const Material& m, const char* key, double value,
                 double min, double max, bool min_open, bool max_open) {
  const bool ok =
      (min_open ? value > min : value >= min) && (max_open ? value < max : value <= max);
  if (ok) return;
  problems.add(fmt::format("material.{}.{} = {} is out of range: must be in {}{}, {}{}", m.name,
                           key, value, min_open ? "(" : "[", min, max, max_open ? ")" : "]"));
}

}  // namespace silosense::dem
