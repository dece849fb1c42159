#include "silosense/optimize/reading.h"

namespace silosense::optimize {

std::vector<Reading> read_layout(const Layout& layout, const io::HeightField& field,
                                 const HeightSampler& sampler) {
  std::vector<Reading> out;
  out.reserve(layout.size());
  for (const SensorPosition& s : layout.sensors) {
    const double x = s.x_m(), y = s.y_m();
    out.push_back({x, y, sampler(field, x, y)});
  }
  return out;
}

}  // namespace silosense::optimize
