#pragma once
// Angle of repose of a heap, measured from its free surface: the height field of the bed (first
// hit of a vertical ray, ParticleBed) on a square grid of a quarter of the mean grain diameter is
// binned by distance from the heap's axis, and a least-squares line is fitted to the grid heights
// of the flank. For a free-standing heap the flank is the radial band where the binned height lies
// between band_low and band_high of the peak height, and the angle is atan(-slope); bench/repose
// does the same in Python (docs/validation.md "Angle of repose"). A bed that fills the silo up to
// its wall (a cone-up fill, the crater of a centre discharge) has neither toe nor free flank: with
// `in_silo` the flank is a fixed band of the silo radius about the silo's axis.
#include <array>
#include <cstddef>

#include "silosense/io/snapshot.h"

namespace silosense::surface {

struct HeapAngleOptions {
  double band_low = 0.2;   // fraction of the peak height where the flank ends (outside)
  double band_high = 0.8;  // and where it starts (inside)
  // A bed inside the wall: fit the grid heights between radius_low and radius_high (fractions of
  // the silo radius) about the silo's axis, and report atan(|slope|), cone-up or crater alike.
  // band_low and band_high are then unused.
  bool in_silo = false;
  double radius_low = 0.1;
  double radius_high = 0.9;
};

struct HeapAngle {
  double angle_deg = 0.0;
  double angle_se_deg = 0.0;  // standard error of the fit, x4 (grid points under one grain)
  double peak_m = 0.0;        // mean height within one mean diameter of the axis
  double flank_in_m = 0.0;    // fitted radial band
  double flank_out_m = 0.0;
  double toe_m = 0.0;  // first radius where the binned height falls below 5 % of the peak
                       // (a free heap; 0 with in_silo)
  double mean_diameter_m = 0.0;
  // Heap axis: mean x, y of the grains above the floor (a free heap), the silo's axis (in_silo).
  std::array<double, 2> axis{};
  std::size_t points = 0;  // grid points in the fit
};

// Throws io::InputError when the frame has no grain above the floor, or when there is no flank
// to fit (a free heap: a flat bed, fewer than 3 bins between the band edges; in_silo: fewer than
// 3 bins between radius_low and radius_high that hold grains).
HeapAngle measure_heap_angle(const io::Frame& frame, const io::SiloGeometry& silo,
                             const HeapAngleOptions& options = {});

}  // namespace silosense::surface
