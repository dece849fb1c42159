#include "silosense/report/beverloo.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace silosense::report {

double hydraulic_diameter_m(const io::Gate& gate) {
  if (gate.shape == "circle") return 2.0 * gate.radius_m;
  const double a = gate.size_x_m;
  const double b = gate.size_y_m;
  return a + b > 0.0 ? 2.0 * a * b / (a + b) : 0.0;  // 4 ab / 2(a + b)
}

BeverlooEstimate beverloo_estimate(const std::vector<io::Gate>& gates, double bulk_density_kg_m3,
                                   double grain_diameter_m, const BeverlooConstants& constants) {
  BeverlooEstimate est;
  est.constants = constants;
  est.bulk_density_kg_m3 = bulk_density_kg_m3;
  est.grain_diameter_m = grain_diameter_m;
  est.open_time_s = gates.empty() ? 0.0 : std::numeric_limits<double>::infinity();
  for (const io::Gate& g : gates) {
    const double dh = hydraulic_diameter_m(g);
    if (est.hydraulic_diameter_m == 0.0) est.hydraulic_diameter_m = dh;
    est.open_time_s = std::min(est.open_time_s, g.open_time_s);
    const double free = dh - constants.k * grain_diameter_m;
    if (!(free > 0.0) || !(bulk_density_kg_m3 > 0.0)) {
      est.arching = est.arching || !(free > 0.0);
      continue;
    }
    est.rate_kg_s +=
        constants.c * bulk_density_kg_m3 * std::sqrt(kGravity_m_s2) * std::pow(free, 2.5);
  }
  return est;
}

double rose_tanaka_factor(double half_angle_deg, double stagnant_zone_angle_deg) {
  if (!(half_angle_deg > 0.0) || half_angle_deg >= 90.0 - stagnant_zone_angle_deg) return 1.0;
  const double deg = std::numbers::pi / 180.0;
  return std::pow(std::tan(half_angle_deg * deg) * std::tan(stagnant_zone_angle_deg * deg), -0.35);
}

BeverlooEstimate beverloo_estimate(const io::SiloGeometry& silo, double bulk_density_kg_m3,
                                   double grain_diameter_m, const BeverlooConstants& constants,
                                   double stagnant_zone_angle_deg) {
  BeverlooEstimate est =
      beverloo_estimate(silo.gates, bulk_density_kg_m3, grain_diameter_m, constants);
  if (silo.hopper) {
    est.hopper_factor = rose_tanaka_factor(silo.hopper->half_angle_deg, stagnant_zone_angle_deg);
    est.rate_kg_s *= est.hopper_factor;
  }
  return est;
}

double beverloo_mass_kg(const BeverlooEstimate& est, double mass_at_open_kg, double time_s) {
  if (time_s <= est.open_time_s) return mass_at_open_kg;
  return std::max(0.0, mass_at_open_kg - est.rate_kg_s * (time_s - est.open_time_s));
}

double mass_at(std::span<const io::HistorySample> history, double time_s) {
  if (history.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (time_s <= history.front().time_s) return history.front().mass_inside_kg;
  for (std::size_t i = 1; i < history.size(); ++i) {
    const auto& a = history[i - 1];
    const auto& b = history[i];
    if (time_s <= b.time_s) {
      const double span = b.time_s - a.time_s;
      const double w = span > 0.0 ? (time_s - a.time_s) / span : 1.0;
      return a.mass_inside_kg + w * (b.mass_inside_kg - a.mass_inside_kg);
    }
  }
  return history.back().mass_inside_kg;
}

std::optional<MeasuredRate> measured_rate(std::span<const io::HistorySample> history,
                                          double open_time_s) {
  if (history.size() < 3) return std::nullopt;
  const double m0 = mass_at(history, open_time_s);
  const double m_end = history.back().mass_inside_kg;
  const double discharged = m0 - m_end;
  if (!(discharged > 0.0)) return std::nullopt;
  double st = 0, sm = 0, stt = 0, stm = 0;
  MeasuredRate r;
  r.from_s = std::numeric_limits<double>::infinity();
  for (const auto& s : history) {
    const double f = (m0 - s.mass_inside_kg) / discharged;
    if (s.time_s < open_time_s || f < 0.2 || f > 0.8) continue;
    st += s.time_s;
    sm += s.mass_inside_kg;
    stt += s.time_s * s.time_s;
    stm += s.time_s * s.mass_inside_kg;
    r.from_s = std::min(r.from_s, s.time_s);
    r.to_s = std::max(r.to_s, s.time_s);
    ++r.samples;
  }
  if (r.samples < 3) return std::nullopt;
  const double n = static_cast<double>(r.samples);
  const double den = n * stt - st * st;
  if (!(std::abs(den) > 0.0)) return std::nullopt;
  r.rate_kg_s = -(n * stm - st * sm) / den;
  return r;
}

}  // namespace silosense::report
