#pragma once
// What a layout's sensors report for one snapshot. The sensor physics (ray, footprint, beam cone,
// noise, bias) lives in surface/; optimize/ sees it only through a HeightSampler, so an estimator
// never knows which sensor produced its numbers.
#include <functional>
#include <vector>

#include "silosense/io/height_field.h"
#include "silosense/optimize/layout.h"

namespace silosense::optimize {

struct Reading {
  double x_m = 0.0;
  double y_m = 0.0;
  double height_m = 0.0;  // bed top above the floor as the sensor reports it
};

// Height that one sensor hung at (x, y) reports over `field`. Must be deterministic for a given
// (field, x, y): the search compares candidates and a reading that changes between calls would
// make it chase noise. Seeded sensor noise belongs inside the sampler, keyed on its arguments.
// The objective calls it from several threads at once (OpenMP over snapshots): it must be
// thread-safe, i.e. pure.
using HeightSampler = std::function<double(const io::HeightField& field, double x_m, double y_m)>;

std::vector<Reading> read_layout(const Layout& layout, const io::HeightField& field,
                                 const HeightSampler& sampler);

}  // namespace silosense::optimize
