#pragma once
// Small synthetic run files for the report tests: spheres stacked on a square lattice in columns
// up to a prescribed bed-top profile, a few frames of a discharge (the bed sinks, a funnel or a
// side crater deepens), the silo geometry with its gate, and a history whose mass matches the
// frames. Small enough (about 6000 grains a frame) that a report builds in seconds.
#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "silosense/io/snapshot_file.h"

namespace silosense::report::test {

inline constexpr double kRadius = 0.3;      // silo radius [m]
inline constexpr double kGrain = 0.015;     // grain radius [m]
inline constexpr double kDensity = 1000.0;  // grain density [kg/m^3]
inline constexpr double kOpenTime = 0.5;    // gate opens [s]

// Bed-top height [m] at (x, y) of frame f.
using Profile = std::function<double(double x, double y, int f)>;

inline io::Frame lattice_frame(const Profile& top, int f, double time_s) {
  io::Frame frame;
  frame.time_s = time_s;
  frame.step = f * 1000;
  // Overlapping grains, every other layer shifted by half a pitch, so that no vertical ray
  // passes between them to the floor (a simple cubic stack has such holes).
  const double pitch = 1.6 * kGrain;
  std::int64_t id = 0;
  int layer = 0;
  for (double z = kGrain; z < 1.0; z += pitch, ++layer) {
    const double shift = (layer % 2) * 0.5 * pitch;
    for (double x = -kRadius + kGrain + shift; x <= kRadius - kGrain; x += pitch) {
      for (double y = -kRadius + kGrain + shift; y <= kRadius - kGrain; y += pitch) {
        if (std::hypot(x, y) > kRadius - kGrain || z + kGrain > top(x, y, f)) continue;
        frame.id.push_back(id++);
        frame.position.push_back({x, y, z});
        frame.radius.push_back(kGrain);
        frame.velocity.push_back({0.0, 0.0, f > 0 ? -0.01 : 0.0});
        frame.angular_velocity.push_back({0.0, 0.0, 0.0});
      }
    }
  }
  return frame;
}

inline double grain_mass() {
  return kDensity * 4.0 / 3.0 * std::numbers::pi * kGrain * kGrain * kGrain;
}

// Writes `path` with `frames` frames one second apart and a history every 0.1 s.
// With `settle_clock`, the history starts with a settle phase on its own clock (0.1-0.9 s), and the
// discharge clock restarts at 0, as the DEM driver writes it.
inline void write_run(const std::string& path, const std::string& name, const io::Gate& gate,
                      const Profile& top, int frames = 4, bool settle_clock = false) {
  io::RunInfo info;
  info.scenario_name = name;
  info.scenario_text = "synthetic lattice bed for the report tests";
  io::SiloGeometry silo;
  silo.radius_m = kRadius;
  silo.height_m = 0.5;
  silo.gates.push_back(gate);
  info.silo = silo;
  info.materials.push_back({"grain", {{"density", kDensity}}});
  std::vector<io::Frame> all;
  for (int f = 0; f < frames; ++f) all.push_back(lattice_frame(top, f, static_cast<double>(f)));
  io::SnapshotWriter w(path, info);
  for (int i = 1; settle_clock && i <= 9; ++i) {
    io::HistorySample h;
    h.time_s = 0.1 * i;
    h.mass_inside_kg = grain_mass() * static_cast<double>(all[0].size());
    w.append_history(h);
  }
  for (int f = 0; f < frames; ++f) {
    const double m0 = grain_mass() * static_cast<double>(all[static_cast<std::size_t>(f)].size());
    const double m1 =
        f + 1 < frames
            ? grain_mass() * static_cast<double>(all[static_cast<std::size_t>(f + 1)].size())
            : m0;
    for (int s = 0; s < 10 && (s == 0 || f + 1 < frames); ++s) {
      const double t = f + 0.1 * s;
      io::HistorySample h;
      h.time_s = t;
      h.step = static_cast<std::int64_t>(t * 1000);
      h.mass_inside_kg = m0 + (m1 - m0) * 0.1 * s;
      h.particles_inside = static_cast<std::int64_t>(h.mass_inside_kg / grain_mass());
      w.append_history(h);
    }
    all[static_cast<std::size_t>(f)].discharged_mass_kg =
        grain_mass() * static_cast<double>(all[0].size() - all[static_cast<std::size_t>(f)].size());
    w.write_frame(all[static_cast<std::size_t>(f)]);
  }
}

// Centre discharge: a filling heap first, then a funnel deepening over the axis.
inline void write_center_run(const std::string& path) {
  io::Gate g;
  g.name = "centre";
  g.size_x_m = 0.08;
  g.size_y_m = 0.08;
  g.open_time_s = kOpenTime;
  write_run(
      path, "synthetic_center", g,
      [](double x, double y, int f) {
        const double r = std::hypot(x, y) / kRadius;
        if (f == 0) return 0.33 - 0.06 * r;
        return 0.30 - 0.05 * f + 0.04 * f * (r - 2.0 / 3.0);
      },
      4, true);
}

// Side discharge: a crater deepening over the gate at x = 0.2 m.
inline void write_side_run(const std::string& path) {
  io::Gate g;
  g.name = "side";
  g.shape = "circle";
  g.center_x_m = 0.2;
  g.radius_m = 0.04;
  g.open_time_s = kOpenTime;
  write_run(path, "synthetic_side", g, [](double x, double y, int f) {
    const double d2 = (x - 0.2) * (x - 0.2) + y * y;
    return 0.32 - 0.03 * f - 0.06 * f * std::exp(-d2 / 0.02);
  });
}

}  // namespace silosense::report::test
