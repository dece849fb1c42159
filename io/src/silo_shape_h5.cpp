// The hopper and roof attributes of a /silo group: written only when the silo has them, so a
// flat silo's file is what it was, and read back with the same checks as the scenario.
#include <fmt/format.h>

#include <cmath>

#include "silosense/io/errors.h"
#include "silosense/io/h5_util.h"

namespace silosense::io::h5 {
namespace {
constexpr const char* kHopperKeys[] = {"hopper_half_angle_deg", "hopper_outlet_radius_m",
                                       "hopper_outlet_x_m", "hopper_outlet_y_m"};
}  // namespace

void write_silo_shape(hid_t g, const SiloGeometry& silo) {
  if (silo.hopper) {
    write_attr(g, kHopperKeys[0], silo.hopper->half_angle_deg);
    write_attr(g, kHopperKeys[1], silo.hopper->outlet_radius_m);
    write_attr(g, kHopperKeys[2], silo.hopper->outlet_x_m);
    write_attr(g, kHopperKeys[3], silo.hopper->outlet_y_m);
  }
  if (silo.roof_angle_deg != 0.0) write_attr(g, "roof_angle_deg", silo.roof_angle_deg);
}

void read_silo_shape(hid_t g, const std::string& where, SiloGeometry& silo) {
  std::optional<double> v[4];
  int present = 0;
  for (int k = 0; k < 4; ++k) {
    v[k] = read_attr_double(g, kHopperKeys[k], where);
    present += v[k] ? 1 : 0;
  }
  auto damaged = [&](const std::string& what) {
    return InputError(fmt::format(
        "{}: {}; the file is damaged or was not written by silosense: restore it or write it "
        "again",
        where, what));
  };
  if (present > 0 && present < 4) {
    for (int k = 0; k < 4; ++k)
      if (!v[k])
        throw damaged(fmt::format("attribute '{}' is missing beside the other hopper attributes",
                                  kHopperKeys[k]));
  }
  if (present == 4) {
    Hopper h{*v[0], *v[1], *v[2], *v[3]};
    if (!(h.half_angle_deg > 0.0 && h.half_angle_deg < 90.0))
      throw damaged(fmt::format("attribute 'hopper_half_angle_deg' is {}, outside (0, 90)",
                                h.half_angle_deg));
    if (!(h.outlet_radius_m > 0.0 && h.outlet_radius_m < silo.radius_m))
      throw damaged(fmt::format("attribute 'hopper_outlet_radius_m' is {}, outside (0, {:g})",
                                h.outlet_radius_m, silo.radius_m));
    const double reach = std::hypot(h.outlet_x_m, h.outlet_y_m) + h.outlet_radius_m;
    if (!(reach <= silo.radius_m * (1.0 + 1e-12)))
      throw damaged(fmt::format(
          "the hopper outlet reaches {:g} m from the axis, outside the wall of radius {:g} m",
          reach, silo.radius_m));
    silo.hopper = h;
  }
  if (const auto roof = read_attr_double(g, "roof_angle_deg", where)) {
    if (!(*roof >= 0.0 && *roof < 80.0))
      throw damaged(fmt::format("attribute 'roof_angle_deg' is {}, outside [0, 80)", *roof));
    silo.roof_angle_deg = *roof;
  }
}

}  // namespace silosense::io::h5
