#include "silosense/surface/height_grid.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "silosense/io/errors.h"
#include "silosense/surface/particle_bed.h"

namespace silosense::surface {
namespace {

constexpr std::size_t kMaxNodesPerSide = 4096;

io::HeightField empty_grid(double silo_radius_m, double spacing_m) {
  io::HeightField f;
  const auto half = static_cast<std::size_t>(std::ceil(silo_radius_m / spacing_m));
  f.nx = f.ny = 2 * half + 1;
  f.spacing_m = spacing_m;
  f.origin_x_m = f.origin_y_m = -static_cast<double>(half) * spacing_m;
  f.silo_radius_m = silo_radius_m;
  f.height_m.assign(f.nx * f.ny, io::HeightField::kOutside);
  return f;
}

bool inside(const io::HeightField& f, std::size_t i, std::size_t j) {
  const double x = f.x(i), y = f.y(j);
  return x * x + y * y <= f.silo_radius_m * f.silo_radius_m;
}

}  // namespace

double grid_spacing(const ParticleBed& bed, const GridOptions& options) {
  double h = options.spacing_m;
  if (!(h > 0.0)) h = options.spacing_fraction * bed.stats().min_radius_m;
  if (!(h > 0.0) && bed.size() == 0) h = bed.silo_radius_m() / 100.0;  // empty silo
  if (!(h > 0.0) || !std::isfinite(h)) {
    throw io::InputError(fmt::format(
        "grid spacing {:g} m: spacing_m (or spacing_fraction times the smallest radius) must be "
        "positive",
        h));
  }
  if (2.0 * bed.silo_radius_m() / h > static_cast<double>(kMaxNodesPerSide)) {
    throw io::InputError(fmt::format(
        "grid spacing {:g} m gives more than {} nodes across the silo of radius {:g} m; use a "
        "larger spacing",
        h, kMaxNodesPerSide, bed.silo_radius_m()));
  }
  return h;
}

io::HeightField sample_height_field(double silo_radius_m, double spacing_m,
                                    const HeightFunction& h) {
  io::HeightField f = empty_grid(silo_radius_m, spacing_m);
  for (std::size_t j = 0; j < f.ny; ++j)
    for (std::size_t i = 0; i < f.nx; ++i)
      if (inside(f, i, j)) f.height_m[j * f.nx + i] = h(f.x(i), f.y(j));
  return f;
}

io::HeightField make_height_field(const ParticleBed& bed, const GridOptions& options) {
  io::HeightField f =
      sample_height_field(bed.silo_radius_m(), grid_spacing(bed, options),
                          [&bed](double x, double y) { return bed.height_at(x, y); });
  f.time_s = bed.time_s();
  return f;
}

HeightStats height_stats(const io::HeightField& field) {
  HeightStats s;
  double sum = 0.0, sum2 = 0.0;
  s.min_m = std::numeric_limits<double>::infinity();
  s.max_m = -std::numeric_limits<double>::infinity();
  for (double h : field.height_m) {
    if (std::isnan(h)) continue;
    ++s.nodes;
    s.min_m = std::min(s.min_m, h);
    s.max_m = std::max(s.max_m, h);
    sum += h;
    sum2 += h * h;
  }
  if (s.nodes == 0) return HeightStats{};
  const auto n = static_cast<double>(s.nodes);
  s.mean_m = sum / n;
  s.std_m = std::sqrt(std::max(0.0, sum2 / n - s.mean_m * s.mean_m));
  return s;
}

double interpolate(const io::HeightField& f, double x_m, double y_m) {
  if (f.nx == 0 || f.ny == 0 || !(f.spacing_m > 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  const double u = (x_m - f.origin_x_m) / f.spacing_m, v = (y_m - f.origin_y_m) / f.spacing_m;
  const double fi = std::floor(u), fj = std::floor(v);
  const double wu = u - fi, wv = v - fj;
  double sum = 0.0, weight = 0.0;
  for (int dj = 0; dj <= 1; ++dj) {
    for (int di = 0; di <= 1; ++di) {
      const double i = fi + di, j = fj + dj;
      if (i < 0 || j < 0 || i >= static_cast<double>(f.nx) || j >= static_cast<double>(f.ny))
        continue;
      const double h = f.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
      if (std::isnan(h)) continue;
      const double w = (di ? wu : 1.0 - wu) * (dj ? wv : 1.0 - wv);
      sum += w * h;
      weight += w;
    }
  }
  if (weight > 1e-12) return sum / weight;
  // Near the wall all corners may be outside: take the nearest valid node.
  double best_d2 = 4.0 * 4.0, best = std::numeric_limits<double>::quiet_NaN();
  const auto ci = static_cast<long>(std::lround(u)), cj = static_cast<long>(std::lround(v));
  for (long j = cj - 2; j <= cj + 2; ++j) {
    for (long i = ci - 2; i <= ci + 2; ++i) {
      if (i < 0 || j < 0 || i >= static_cast<long>(f.nx) || j >= static_cast<long>(f.ny)) continue;
      const double h = f.at(static_cast<std::size_t>(i), static_cast<std::size_t>(j));
      const double d2 = (static_cast<double>(i) - u) * (static_cast<double>(i) - u) +
                        (static_cast<double>(j) - v) * (static_cast<double>(j) - v);
      if (!std::isnan(h) && d2 <= best_d2) {
        best_d2 = d2;
        best = h;
      }
    }
  }
  return best;
}

io::HeightField smooth(const io::HeightField& field, double sigma_m) {
  io::HeightField out = field;
  if (!(sigma_m > 0.0) || field.nx == 0) return out;
  // Gaussian smoothing as heat diffusion to variance sigma^2 with no flux through the wall: each
  // explicit step with weight kLambda adds 2 kLambda spacing^2 of variance per axis and moves
  // height only between neighbours, so the volume is conserved (a normalised convolution is not).
  constexpr double kLambda = 0.2;
  const double var = (sigma_m / field.spacing_m) * (sigma_m / field.spacing_m);
  const int steps = std::max(1, static_cast<int>(std::ceil(var / (2.0 * kLambda))));
  const double lambda = var / (2.0 * steps);
  const std::size_t nx = field.nx, ny = field.ny;
  std::vector<double> next(out.height_m.size());
  for (int step = 0; step < steps; ++step) {
    const std::vector<double>& h = out.height_m;
    for (std::size_t j = 0; j < ny; ++j) {
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t p = j * nx + i;
        if (std::isnan(h[p])) {
          next[p] = h[p];
          continue;
        }
        double flux = 0.0;
        if (i > 0 && !std::isnan(h[p - 1])) flux += h[p - 1] - h[p];
        if (i + 1 < nx && !std::isnan(h[p + 1])) flux += h[p + 1] - h[p];
        if (j > 0 && !std::isnan(h[p - nx])) flux += h[p - nx] - h[p];
        if (j + 1 < ny && !std::isnan(h[p + nx])) flux += h[p + nx] - h[p];
        next[p] = h[p] + lambda * flux;
      }
    }
    out.height_m.swap(next);
  }
  return out;
}

}  // namespace silosense::surface
