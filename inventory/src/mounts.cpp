#include "silosense/inventory/mounts.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace silosense::inventory {

namespace {
// Tolerance between the silo file's diameter and the layout's [m].
constexpr double kDiameterToleranceM = 1e-3;
}  // namespace

std::vector<Mount> resolve_mounts(const optimize::Layout& layout, const std::string& frame,
                                  const SiloFile& silo) {
  io::Problems p;
  const std::string at_silo = silo.diameter_where.empty() ? silo.path : silo.diameter_where;
  if (frame != "gate" && frame != "absolute")
    p.add(fmt::format("layout '{}': frame '{}'; expected gate or absolute", layout.name, frame));
  p.append(layout.check(fmt::format("layout '{}'", layout.name)));
  const double layout_d = 2.0 * layout.silo_radius_m;
  if (!(std::abs(layout_d - silo.diameter_m) <= kDiameterToleranceM)) {
    p.add(fmt::format(
        "{}: 'silo.diameter_m': {} m, but layout '{}' was found for a silo of diameter {} m; "
        "give the layout of this silo (or this silo's diameter)",
        at_silo, silo.diameter_m, layout.name, layout_d));
  }
  std::vector<std::string> names;
  for (std::size_t i = 0; i < layout.size(); ++i) names.push_back(optimize::sensor_name(i));
  const double turn = frame == "gate" ? silo.gate_theta_deg * std::numbers::pi / 180.0 : 0.0;
  const double radius = silo.radius_m();
  for (const SensorMount& s : silo.sensors) {
    const std::string where = s.where.empty() ? silo.path : s.where;
    if (std::find(names.begin(), names.end(), s.name) == names.end()) {
      p.add(fmt::format("{}: [sensors.{}]: layout '{}' has no sensor {}; its sensors are {}", where,
                        s.name, layout.name, s.name, fmt::join(names, ", ")));
    }
    if (s.x_m.has_value() != s.y_m.has_value()) {
      p.add(fmt::format("{}: [sensors.{}]: x_m and y_m go together; give both or neither", where,
                        s.name));
    } else if (s.x_m && !(std::hypot(*s.x_m, *s.y_m) <= radius)) {
      p.add(fmt::format(
          "{}: [sensors.{}]: x_m = {}, y_m = {} is {:.4g} m from the axis, outside the wall "
          "(radius {} m); give the position in the silo frame, metres from the axis",
          where, s.name, *s.x_m, *s.y_m, std::hypot(*s.x_m, *s.y_m), radius));
    }
  }
  p.throw_if_any();

  std::vector<Mount> out;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const optimize::SensorPosition& pos = layout.sensors[i];
    Mount m;
    m.name = names[i];
    m.x_m = pos.r_m * std::cos(pos.theta_rad + turn);
    m.y_m = pos.r_m * std::sin(pos.theta_rad + turn);
    m.mount_height_m = silo.mount_height_of(m.name);
    m.noise_m = silo.default_noise_m;
    if (const SensorMount* s = silo.sensor(m.name)) {
      if (s->x_m) {
        m.x_m = *s->x_m;
        m.y_m = *s->y_m;
      }
      m.noise_m = s->noise_m;
    }
    m.mount_height_m = silo.mount_height_of(m.name, m.x_m, m.y_m);
    out.push_back(m);
  }
  return out;
}

}  // namespace silosense::inventory
