#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "silo_fill.h"
#include "silosense/io/errors.h"

namespace silosense::scenario {

// Pluviation: grains rained from a slab at the top of the silo (or from a spout), a batch each
// time the previous batch has fallen out of the slab, until the count is reached.
dem::Engine fill_pluviation(const SiloScenario& s, const std::vector<dem::WallSpec>& walls,
                            SiloRunSummary& summary, Rng& rng, Reporter& rep,
                            std::vector<io::Frame>* frames) {
  const FillSpec& f = s.silo.fill;
  const auto& g = s.silo.geometry;
  double scale = 1.0;
  const auto radii = draw_radii(f, g, scale, rng);
  const double rmax = f.radius_max_m;
  const double slab_top = g.floor_z_m + g.height_m - rmax;
  const double slab_bottom = slab_top - 6.0 * rmax;
  const double spout = f.spout_radius_m > 0.0 ? f.spout_radius_m : g.radius_m;
  const double spout_x = f.spout_r_m * std::cos(f.spout_theta_deg * std::numbers::pi / 180.0);
  const double spout_y = f.spout_r_m * std::sin(f.spout_theta_deg * std::numbers::pi / 180.0);
  const double rho = find_material(s.system, f.material).density;
  dem::SystemSpec spec = phase_spec(s, walls);
  // The engine starts empty, so its "auto" time step comes from a probe holding the lightest
  // and the largest grain this fill will create.
  if (!spec.run.time_step_s) {
    dem::SystemSpec probe = spec;
    const auto [lo, hi] = std::minmax_element(radii.begin(), radii.end());
    probe.particles = to_particles({{dem::Vec3(0, 0, 0.5 * g.height_m), *lo},
                                    {dem::Vec3(0, 0, 0.5 * g.height_m + 4 * rmax), *hi}},
                                   f.material, 0);
    spec.run.time_step_s = dem::Engine(probe).time_step_s();
  }
  // Built with the first batch: an engine needs grains to size its cells and skin.
  std::optional<dem::Engine> e;
  const double fall_speed = 1.0;  // initial downward speed of a batch [m/s]
  double batch_interval = (slab_top - slab_bottom) / fall_speed;
  if (f.rain_rate_kg_s > 0.0) {
    const double slab_mass =
        0.25 * rho * std::numbers::pi * spout * spout * (slab_top - slab_bottom);
    batch_interval = std::max(batch_interval, slab_mass / f.rain_rate_kg_s);
  }
  // Radii still to place, in drawing order; a grain that finds no room waits for the next batch.
  std::vector<double> pending(radii.rbegin(), radii.rend());
  std::int64_t created = 0;
  int idle_batches = 0;
  const double slab_volume = std::numbers::pi * spout * spout * (slab_top - slab_bottom);
  // Fill frames come at batch ends, so the batches (and the result) are those of a run
  // without them.
  const bool framing = frames != nullptr && f.frame_interval_s > 0.0;
  double next_frame_s = f.frame_interval_s;
  auto take_frame = [&] {
    io::Frame fr = e->frame();
    fr.time_s = e->time_s();
    fr.stage = io::kStageFill;
    frames->push_back(std::move(fr));
  };
  while (!pending.empty()) {
    std::vector<PlacedSphere> in_slab;
    if (e) {
      for (const auto& sp : spheres_of(*e))
        if (sp.position.z() > slab_bottom - 2 * rmax) in_slab.push_back(sp);
    }
    // Aim at a quarter of the slab filled per batch: dense enough, and placement stays cheap.
    std::vector<double> batch;
    double vol = 0.0;
    while (!pending.empty() && vol < 0.25 * slab_volume) {
      batch.push_back(pending.back());
      pending.pop_back();
      vol += 4.0 / 3.0 * std::numbers::pi * std::pow(batch.back(), 3);
    }
    auto placed = place_random_in_cylinder_at(spout, spout_x, spout_y, g.radius_m, slab_bottom,
                                              slab_top, batch, in_slab, rng, 50);
    // Unplaced radii go back (place_random_in_cylinder keeps the order of those it placed).
    std::vector<double> left;
    std::size_t k = 0;
    for (double r : batch) {
      if (k < placed.size() && placed[k].radius == r)
        ++k;
      else
        left.push_back(r);
    }
    pending.insert(pending.end(), left.rbegin(), left.rend());
    auto particles = to_particles(placed, f.material, created);
    created += static_cast<std::int64_t>(placed.size());
    for (auto& p : particles) p.velocity = dem::Vec3(0.0, 0.0, -fall_speed);
    if (particles.empty()) {
      if (++idle_batches > 1000 || !e)
        throw io::InputError(fmt::format(
            "{}: pluviation cannot place grains of radius up to {:.3g} m in the spout of radius "
            "{:.3g} m; widen fill.spout_radius",
            s.name, rmax, spout));
    } else {
      idle_batches = 0;
      if (!e) {
        spec.particles = particles;
        e.emplace(spec);
      } else {
        e->add_particles(particles);
      }
    }
    advance_counted(*e, batch_interval, rep);
    if (framing && e->time_s() >= next_frame_s) {
      take_frame();
      while (next_frame_s <= e->time_s()) next_frame_s += f.frame_interval_s;
    }
    rep.maybe(*e, SiloPhase::kFill, static_cast<double>(created), static_cast<double>(radii.size()),
              0.0);
  }
  if (!e)
    throw io::InputError(
        fmt::format("{}: pluviation placed no grain; check fill.spout_radius "
                    "and the radii against the silo",
                    s.name));
  if (framing && (frames->empty() || frames->back().time_s != e->time_s())) take_frame();
  summary.particles_generated = e->particle_count();
  summary.fill_time_s = e->time_s();
  return std::move(*e);
}

}  // namespace silosense::scenario
