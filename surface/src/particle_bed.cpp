#include "silosense/surface/particle_bed.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "column_grid.h"
#include "ray_geometry.h"
#include "silosense/io/errors.h"
#include "silosense/io/silo_shape.h"

namespace silosense::surface {

using detail::Sphere;

struct ParticleBed::Impl {
  double silo_radius = 0.0;
  io::SiloGeometry silo;  // for the bottom surface under a hopper (io/silo_shape.h)
  double time_s = 0.0;
  std::vector<Sphere> spheres;
  detail::ColumnGrid grid;
  BedStats stats;
};

namespace {

constexpr std::size_t kMaxExamples = 3;

bool finite3(const io::Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

// Columns about two radii wide: a vertical ray then meets a handful of spheres per column.
detail::ColumnGrid make_grid(const std::vector<Sphere>& spheres, double silo_radius) {
  double r_max = 0.0;
  for (const Sphere& s : spheres) r_max = std::max(r_max, s.r);
  const double cell = std::max(2.0 * r_max, silo_radius / 1024.0);
  return detail::ColumnGrid(spheres, silo_radius + 2.0 * r_max + cell, cell);
}

// A fast particle that touches nothing is in flight (pluviation, a grain bouncing off the heap):
// it is above the bed, not part of it.
bool in_flight(const std::vector<Sphere>& spheres, const detail::ColumnGrid& grid, std::size_t k,
               double tolerance) {
  const Sphere& a = spheres[k];
  if (a.z - a.r < tolerance * a.r) return false;  // resting on the floor
  bool touching = false;
  const int i0 = grid.cell_of(a.x - a.r), i1 = grid.cell_of(a.x + a.r);
  const int j0 = grid.cell_of(a.y - a.r), j1 = grid.cell_of(a.y + a.r);
  for (int j = j0; j <= j1 && !touching; ++j) {
    for (int i = i0; i <= i1 && !touching; ++i) {
      grid.visit(i, j, [&](std::uint32_t m) {
        if (m == k) return true;
        const Sphere& b = spheres[m];
        const double reach = a.r + b.r + tolerance * std::min(a.r, b.r);
        const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
        touching = dx * dx + dy * dy + dz * dz < reach * reach;
        return !touching;
      });
    }
  }
  return !touching;
}

}  // namespace

ParticleBed::ParticleBed(const io::Frame& frame, const io::SiloGeometry& silo,
                         const BedOptions& options)
    : impl_(std::make_unique<Impl>()) {
  io::Problems problems;
  const std::string where = fmt::format("frame at t = {:g} s", frame.time_s);
  if (!(silo.radius_m > 0.0) || !std::isfinite(silo.radius_m) || !std::isfinite(silo.floor_z_m)) {
    problems.add(
        fmt::format("silo: radius_m = {:g}, floor_z_m = {:g}; the silo needs a positive "
                    "finite radius and a finite floor height (check /silo in the run file)",
                    silo.radius_m, silo.floor_z_m));
  }
  // A frame without particles (an emptied silo) is a flat surface on the floor: volume 0.
  if (frame.radius.size() != frame.position.size()) {
    problems.add(fmt::format("{}: {} positions but {} radii; every particle needs one radius",
                             where, frame.position.size(), frame.radius.size()));
  }
  problems.throw_if_any();

  Impl& m = *impl_;
  m.silo_radius = silo.radius_m;
  m.silo = silo;
  m.time_s = frame.time_s;
  BedStats& st = m.stats;
  st.frame_particles = frame.position.size();
  std::size_t bad_position = 0, bad_radius = 0;
  std::vector<std::string> examples;
  std::vector<std::size_t> source;
  for (std::size_t k = 0; k < frame.position.size(); ++k) {
    const io::Vec3& p = frame.position[k];
    const double r = frame.radius[k];
    if (!finite3(p)) {
      if (++bad_position <= kMaxExamples)
        problems.add(
            fmt::format("{}: particle {} has a non-finite position; the run diverged "
                        "(check the time step)",
                        where, k));
      continue;
    }
    if (!(r > 0.0) || !std::isfinite(r)) {
      if (++bad_radius <= kMaxExamples)
        problems.add(
            fmt::format("{}: particle {} has radius {:g}; radii must be positive and "
                        "finite",
                        where, k, r));
      continue;
    }
    const double z = p[2] - silo.floor_z_m;
    if (z < 0.0) {
      ++st.below_floor;
      continue;
    }
    const double rho = std::hypot(p[0], p[1]);
    if (rho > silo.radius_m + options.wall_tolerance * r) {
      if (++st.outside_wall <= kMaxExamples && options.reject_outside)
        examples.push_back(fmt::format("particle {} at radius {:g} m", k, rho));
      continue;
    }
    m.spheres.push_back({p[0], p[1], z, r});
    source.push_back(k);
  }
  if (bad_position > kMaxExamples || bad_radius > kMaxExamples) {
    problems.add(fmt::format("{}: {} non-finite positions and {} invalid radii in all", where,
                             bad_position, bad_radius));
  }
  if (options.reject_outside && st.outside_wall > 0) {
    problems.add(
        fmt::format("{}: {} particles lie outside the wall of radius {:g} m ({}...); "
                    "check the silo radius and its units and that the silo axis is at "
                    "x = y = 0",
                    where, st.outside_wall, silo.radius_m, fmt::join(examples, ", ")));
  }
  problems.throw_if_any();

  m.grid = make_grid(m.spheres, m.silo_radius);
  if (options.exclude_in_flight && frame.velocity.size() == frame.position.size()) {
    std::vector<Sphere> kept;
    kept.reserve(m.spheres.size());
    const double v2 = options.in_flight_speed_m_s * options.in_flight_speed_m_s;
    for (std::size_t k = 0; k < m.spheres.size(); ++k) {
      const io::Vec3& v = frame.velocity[source[k]];
      const bool fast = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > v2;
      if (fast && in_flight(m.spheres, m.grid, k, options.contact_tolerance)) {
        ++st.in_flight;
      } else {
        kept.push_back(m.spheres[k]);
      }
    }
    if (st.in_flight > 0) {
      m.spheres = std::move(kept);
      m.grid = make_grid(m.spheres, m.silo_radius);
    }
  }

  st.used = m.spheres.size();
  st.min_radius_m = m.spheres.empty() ? 0.0 : m.spheres.front().r;
  double sum_r = 0.0;
  for (const Sphere& s : m.spheres) {
    st.min_radius_m = std::min(st.min_radius_m, s.r);
    st.max_radius_m = std::max(st.max_radius_m, s.r);
    sum_r += s.r;
    st.solid_volume_m3 += 4.0 / 3.0 * std::numbers::pi * s.r * s.r * s.r;
  }
  st.mean_radius_m = st.used > 0 ? sum_r / static_cast<double>(st.used) : 0.0;
}

ParticleBed::~ParticleBed() = default;
ParticleBed::ParticleBed(ParticleBed&&) noexcept = default;
ParticleBed& ParticleBed::operator=(ParticleBed&&) noexcept = default;

double ParticleBed::silo_radius_m() const { return impl_->silo_radius; }
double ParticleBed::time_s() const { return impl_->time_s; }
const BedStats& ParticleBed::stats() const { return impl_->stats; }
std::size_t ParticleBed::size() const { return impl_->spheres.size(); }
std::array<double, 3> ParticleBed::centre(std::size_t k) const {
  const Sphere& s = impl_->spheres[k];
  return {s.x, s.y, s.z};
}
double ParticleBed::radius(std::size_t k) const { return impl_->spheres[k].r; }

std::vector<std::array<double, 3>> ParticleBed::visible_tops() const {
  std::vector<std::array<double, 3>> tops;
  for (const Sphere& s : impl_->spheres) {
    if (std::hypot(s.x, s.y) <= impl_->silo_radius && height_at(s.x, s.y) <= s.top())
      tops.push_back({s.x, s.y, s.top()});
  }
  return tops;
}

double ParticleBed::bottom_at(double x_m, double y_m) const {
  return io::bottom_height_at(impl_->silo, x_m, y_m);
}

double ParticleBed::height_at(double x_m, double y_m) const {
  const Impl& m = *impl_;
  const double bottom = m.silo.hopper ? bottom_at(x_m, y_m) : 0.0;
  if (m.spheres.empty() || !m.grid.inside(x_m, y_m)) return bottom;
  double best = bottom;
  m.grid.visit(m.grid.cell_of(x_m), m.grid.cell_of(y_m), [&](std::uint32_t k) {
    const Sphere& s = m.spheres[k];
    if (s.top() <= best) return false;  // sorted by top: nothing below can win
    const double dx = x_m - s.x, dy = y_m - s.y;
    const double d2 = dx * dx + dy * dy;
    if (d2 < s.r * s.r) best = std::max(best, s.z + std::sqrt(s.r * s.r - d2));
    return true;
  });
  return best;
}

std::optional<std::array<double, 3>> ParticleBed::highest_in_disc(double x_m, double y_m,
                                                                  double r_m) const {
  const Impl& m = *impl_;
  const detail::DiscPair region{x_m, y_m, r_m, m.silo_radius};
  const auto any = region.any_point();
  if (!any) return std::nullopt;
  std::array<double, 3> best{(*any)[0], (*any)[1], 0.0};
  if (m.silo.hopper) best[2] = bottom_at(best[0], best[1]);
  if (m.spheres.empty()) return best;
  const int i0 = m.grid.cell_of(x_m - r_m), i1 = m.grid.cell_of(x_m + r_m);
  const int j0 = m.grid.cell_of(y_m - r_m), j1 = m.grid.cell_of(y_m + r_m);
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      m.grid.visit(i, j, [&](std::uint32_t k) {
        const Sphere& s = m.spheres[k];
        if (s.top() <= best[2]) return false;
        const auto q = region.nearest(s.x, s.y);
        const double dx = q[0] - s.x, dy = q[1] - s.y;
        const double d2 = dx * dx + dy * dy;
        if (d2 < s.r * s.r) {
          const double h = s.z + std::sqrt(s.r * s.r - d2);
          if (h > best[2]) best = {q[0], q[1], h};
        }
        return true;
      });
    }
  }
  return best;
}

std::optional<RayHit> ParticleBed::nearest_in_cone(const std::array<double, 3>& apex,
                                                   double half_angle_rad) const {
  const Impl& m = *impl_;
  const double reach = apex[2] * std::tan(half_angle_rad);
  const detail::DiscPair footprint{apex[0], apex[1], reach, m.silo_radius};
  const auto floor_point = footprint.nearest(apex[0], apex[1]);
  std::optional<RayHit> best;
  const double bottom = m.silo.hopper ? bottom_at(floor_point[0], floor_point[1]) : 0.0;
  if (footprint.any_point() && apex[2] > bottom) {
    const double dx = floor_point[0] - apex[0], dy = floor_point[1] - apex[1];
    const double dz = apex[2] - bottom;
    best = RayHit{
        {floor_point[0], floor_point[1], bottom}, std::sqrt(dx * dx + dy * dy + dz * dz), true};
  }
  if (m.spheres.empty()) return best;
  // Spheres reach at most r_max beyond the footprint of the cone at the floor.
  const double pad = m.stats.max_radius_m;
  const int i0 = m.grid.cell_of(apex[0] - reach - pad), i1 = m.grid.cell_of(apex[0] + reach + pad);
  const int j0 = m.grid.cell_of(apex[1] - reach - pad), j1 = m.grid.cell_of(apex[1] + reach + pad);
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      m.grid.visit(i, j, [&](std::uint32_t k) {
        const Sphere& s = m.spheres[k];
        const auto hit = detail::nearest_in_cone(apex, half_angle_rad, s);
        if (hit && (!best || hit->distance_m < best->distance_m) &&
            std::hypot(hit->point[0], hit->point[1]) <= m.silo_radius) {
          best = RayHit{hit->point, hit->distance_m, false};
        }
        return true;
      });
    }
  }
  return best;
}

std::optional<RayHit> ParticleBed::cast(const std::array<double, 3>& origin,
                                        const std::array<double, 3>& direction) const {
  const Impl& m = *impl_;
  return detail::cast_ray(origin, direction, m.silo_radius, m.spheres, m.grid);
}

}  // namespace silosense::surface
