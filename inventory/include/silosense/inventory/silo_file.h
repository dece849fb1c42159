#pragma once
// The plant's silo file (SILO.toml, docs/inventory.md, "Silo file"): the silo's geometry, where
// its sensors hang and how high (from the layout unless overridden), the stored material and how
// its volume becomes mass. Read strictly (io::TableReader): unknown keys, wrong types and ranges
// are reported together with file:line and the fix.
//
//   [silo]
//   diameter_m = 0.6            # must match the layout's silo
//   height_m = 0.5              # eaves height: capacity = pi R^2 H
//   mount_height_m = 0.6        # default sensor mount height above the floor
//   roof_angle_deg = 0          # conical roof: a sensor at radius r without its own or a
//                               # default mount height hangs at height_m + (R - r) tan(angle)
//   gate_theta_deg = 0          # direction of the discharge gate in this silo's frame
//   [material]
//   name = "corn"               # bulk_solid(name) from density.h
//   density = "constant"        # or "janssen"
//   bulk_density_kg_m3 = 720    # overrides the library's (as do wall_friction and
//                               # lateral_pressure_ratio)
//   density_uncertainty_percent = 0
//   [sensors]                   # optional
//   noise_m = 0.003             # 1-sigma noise of every sensor without its own
//   [sensors.S1]                # optional, per sensor of the layout
//   x_m = 0.1  y_m = 0.0        # overrides the layout's position (both or neither)
//   mount_height_m = 0.62
//   noise_m = 0.003             # the device's 1-sigma noise
//   [cleaning]                  # optional: CleaningRules fields by name
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "silosense/inventory/cleaning.h"
#include "silosense/inventory/density.h"

namespace silosense::inventory {

struct SensorMount {
  std::string name;                // as in the layout
  std::optional<double> x_m, y_m;  // override of the layout's position, silo frame
  std::optional<double> mount_height_m;
  double noise_m = 0.0;  // its own noise_m, else [sensors] noise_m
  std::string where;     // "SILO.toml:14": its table, for messages that name it
};

struct SiloFile {
  std::string path;
  double diameter_m = 0.0;
  double height_m = 0.0;
  std::optional<double> mount_height_m;  // default of every sensor; else height_m
  double gate_theta_deg = 0.0;
  double roof_angle_deg = 0.0;  // conical roof rising to the axis; 0: flat lid at height_m
  BulkSolid solid;
  DensityModel density = DensityModel::kConstant;
  double density_uncertainty = 0.0;  // fraction (1 sigma of the bulk density)
  double default_noise_m = 0.0;      // [sensors] noise_m: every sensor without its own
  std::vector<SensorMount> sensors;
  CleaningRules cleaning;
  std::string diameter_where;  // "SILO.toml:2": [silo] diameter_m, for cross-checks

  double radius_m() const { return 0.5 * diameter_m; }
  // The sensor's mount height: its own, else the silo's default, else the eaves height.
  double mount_height_of(const std::string& sensor) const;
  // The same for a sensor at (x, y): without its own or a default height it hangs from the
  // roof, height_m + (R - r) tan(roof_angle_deg) (io::mount_height_at).
  double mount_height_of(const std::string& sensor, double x_m, double y_m) const;
  const SensorMount* sensor(const std::string& name) const;
};

// Larger files are refused before parsing (the TOML parser recurses on nesting).
inline constexpr std::size_t kMaxSiloFileBytes = 1 << 20;

// Throws io::InputError listing every problem with file:line and the fix.
SiloFile read_silo_file(const std::string& path);
SiloFile parse_silo_file(const std::string& text, const std::string& where);

}  // namespace silosense::inventory
