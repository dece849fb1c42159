#pragma once
// The Beverloo law for the mass flow rate out of a flat-bottom silo, and the rate a run actually
// showed, so the report can set the DEM discharge beside the engineering estimate.
//
//   W = C rho_b sqrt(g) (D_h - k d)^(5/2)
//
// (Beverloo, Leniger & van de Velde, Chem. Eng. Sci. 15, 1961). C ~ 0.58 and k ~ 1.5 are the
// usual constants for coarse free-flowing grains; rho_b is the bulk density of the settled bed,
// d the mean grain diameter and D_h = 4 A / P the gate's hydraulic diameter (for a circle its
// diameter). The rate does not depend on the fill height, which is why the curve is a line.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "silosense/io/snapshot.h"

namespace silosense::report {

inline constexpr double kGravity_m_s2 = 9.81;

struct BeverlooConstants {
  double c = 0.58;
  double k = 1.5;
};

// Hydraulic diameter 4 A / P of a gate [m].
double hydraulic_diameter_m(const io::Gate& gate);

struct BeverlooEstimate {
  BeverlooConstants constants;
  double bulk_density_kg_m3 = 0.0;
  double grain_diameter_m = 0.0;
  double hydraulic_diameter_m = 0.0;  // sum over gates of W, D_h of the first gate for display
  double rate_kg_s = 0.0;             // 0 when D_h <= k d: the law predicts an arch, no flow
  double open_time_s = 0.0;           // earliest gate opening
  bool arching = false;
  double hopper_factor = 1.0;  // Rose & Tanaka's F for a hopper outlet; 1 for a flat floor
};

// W summed over every gate. Throws nothing; non-positive inputs give a zero rate.
BeverlooEstimate beverloo_estimate(const std::vector<io::Gate>& gates, double bulk_density_kg_m3,
                                   double grain_diameter_m,
                                   const BeverlooConstants& constants = {});

// Beverloo's law for a conical hopper's outlet: the flat-bottom rate times Rose & Tanaka's
// factor (Rose & Tanaka, The Engineer 202, 1956; in the form reviewed by Nedderman, Tuzun,
// Savage & Houlsby, Chem. Eng. Sci. 37, 1982, eq. 18):
//
//   W = C rho_b sqrt(g) (D - k d)^(5/2) F,   F = (tan theta tan beta)^(-0.35) for theta < 90 -
//   beta,
//                                           F = 1 otherwise,
//
// theta the hopper's half-angle from the vertical, beta the angle to the horizontal of the
// stagnant zone's boundary in a flat-bottomed bin (90 - beta is the half-angle of the "hopper"
// a flat bin forms of its own dead grain, so a hopper wider than it changes nothing).
// kStagnantZoneAngleDeg is the value assumed when none is measured: coarse free-flowing grains
// form stagnant zones at 55-65 deg to the horizontal (Nedderman, Statics and Kinematics of
// Granular Materials, 1992, section 10.4).
inline constexpr double kStagnantZoneAngleDeg = 60.0;
double rose_tanaka_factor(double half_angle_deg,
                          double stagnant_zone_angle_deg = kStagnantZoneAngleDeg);
// The silo's expected rate: the flat-bottom form over its gates, or with a hopper the hopper
// form through its outlet (its one gate); the factor is in `hopper_factor` (1 for a flat floor).
BeverlooEstimate beverloo_estimate(const io::SiloGeometry& silo, double bulk_density_kg_m3,
                                   double grain_diameter_m, const BeverlooConstants& constants = {},
                                   double stagnant_zone_angle_deg = kStagnantZoneAngleDeg);

// Mass inside predicted by the estimate: m0 until the gate opens, then falling at W, never below 0.
double beverloo_mass_kg(const BeverlooEstimate& est, double mass_at_open_kg, double time_s);

// The measured rate: least-squares slope of mass vs time over the middle of the discharge (the
// samples after the gate opens whose discharged mass lies between 20 % and 80 % of the total
// discharged), where the flow is steady and the start-up and the last grains do not count.
struct MeasuredRate {
  double rate_kg_s = 0.0;
  double from_s = 0.0;
  double to_s = 0.0;
  std::size_t samples = 0;
};
std::optional<MeasuredRate> measured_rate(std::span<const io::HistorySample> history,
                                          double open_time_s);

// Mass inside at `time_s`, linearly interpolated in the history (clamped at its ends).
double mass_at(std::span<const io::HistorySample> history, double time_s);

}  // namespace silosense::report
