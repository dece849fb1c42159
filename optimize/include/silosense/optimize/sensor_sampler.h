#pragma once
// The bridge from surface/'s sensor models to the HeightSampler the objective calls. The search
// moves sensors continuously, so the model's counter-based noise is keyed on the snapshot (draw =
// hash of scenario/frame name) and on the mount position (seed = model seed mixed with the
// position rounded to 0.1 mm): the same sensor over the same snapshot always reads the same.
#include <cstdint>
#include <string>

#include "silosense/optimize/reading.h"
#include "silosense/surface/sensors.h"

namespace silosense::optimize {

// `model` gives type, footprint, beam and noise; its x_m, y_m are ignored. A reading the model
// reports invalid (no bed seen) is NaN, which the objective treats as an infinite error.
// With a conical roof (roof_angle_deg > 0, the silo's radius_m), model.mount_height_m is the
// lid's height at the wall and a sensor at radius r hangs at mount + (R - r) tan(angle)
// (io::mount_height_at); a radar's beam starts there.
HeightSampler make_sensor_sampler(const surface::SensorSpec& model, double roof_angle_deg = 0.0,
                                  double radius_m = 0.0);

// FNV-1a 64-bit: a stable hash on every platform (std::hash is not specified).
std::uint64_t stable_hash(const std::string& text);

}  // namespace silosense::optimize
