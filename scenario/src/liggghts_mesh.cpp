// The floor meshes of the LIGGGHTS export (liggghts_export.h): the floor square with the gates
// cut out, and each gate's own piece.
//
// LIGGGHTS finds a grain's contact with a mesh triangle by triangle and merges the contacts of
// neighbouring triangles only across the edges they share, so the floor must be conformal: a
// vertex of one triangle lying inside another's edge (a T-junction) leaves that edge "active" and
// a grain resting over it would feel the floor twice. The triangulation below cuts the square
// into vertical slabs at every hole vertex; inside a slab each hole is bounded by one straight
// edge below and one above, so the free parts are trapezoids. Every point any slab places on a
// slab boundary is inserted into the trapezoids on both sides, and each trapezoid is fanned from
// its centre, so every edge is shared whole or lies on the boundary.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "silosense/io/errors.h"
#include "silosense/scenario/liggghts_export.h"

namespace silosense::scenario {

namespace {

using Point = std::array<double, 2>;
using Polygon = std::vector<Point>;

// The lowest and highest y of a convex polygon's boundary on the line x (false: it misses it).
bool chain_at(const Polygon& p, double x, double eps, double& lo, double& hi) {
  bool hit = false;
  lo = 1e300, hi = -1e300;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Point& a = p[k];
    const Point& b = p[(k + 1) % p.size()];
    if (x < std::min(a[0], b[0]) - eps || x > std::max(a[0], b[0]) + eps) continue;
    if (std::abs(b[0] - a[0]) <= eps) {
      lo = std::min({lo, a[1], b[1]});
      hi = std::max({hi, a[1], b[1]});
    } else {
      const double t = std::clamp((x - a[0]) / (b[0] - a[0]), 0.0, 1.0);
      const double y = a[1] + t * (b[1] - a[1]);
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    hit = true;
  }
  return hit;
}

class StlWriter {
 public:
  explicit StlWriter(const std::string& solid) : solid_(solid) {
    text_ = fmt::format("solid {}\n", solid);
  }
  // A triangle (counter-clockwise seen from above); slivers of no area are skipped.
  void triangle(const Point& a, const Point& b, const Point& c, double z) {
    const double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (area2 <= 1e-14) return;
    text_ += "  facet normal 0 0 1\n    outer loop\n";
    for (const Point* v : {&a, &b, &c})
      text_ += fmt::format("      vertex {:.12g} {:.12g} {:.12g}\n", (*v)[0], (*v)[1], z);
    text_ += "    endloop\n  endfacet\n";
    ++count_;
  }
  // A convex polygon (CCW, collinear points allowed) fanned from its vertex mean.
  void fan(const Polygon& p, double z) {
    Point c{0.0, 0.0};
    for (const Point& v : p) c[0] += v[0], c[1] += v[1];
    c[0] /= static_cast<double>(p.size());
    c[1] /= static_cast<double>(p.size());
    for (std::size_t k = 0; k < p.size(); ++k) triangle(c, p[k], p[(k + 1) % p.size()], z);
  }
  std::string finish() {
    if (count_ == 0) throw io::InputError(fmt::format("mesh {} has no triangle", solid_));
    return text_ + fmt::format("endsolid {}\n", solid_);
  }

 private:
  std::string solid_;
  std::string text_;
  std::size_t count_ = 0;
};

}  // namespace

std::string polygon_stl(const std::string& solid, double z, const Polygon& outline) {
  StlWriter out(solid);
  out.fan(outline, z);
  return out.finish();
}

std::string floor_stl(const std::string& solid, double half, double z,
                      const std::vector<Polygon>& holes) {
  const double eps = 1e-12 * std::max(1.0, half);
  std::vector<double> xs{-half, half};
  for (const auto& h : holes)
    for (const Point& v : h) {
      if (std::abs(v[0]) >= half - eps || std::abs(v[1]) >= half - eps)
        throw io::InputError(
            fmt::format("a gate reaches ({:.4g}, {:.4g}) m, outside the floor square of half "
                        "width {:.4g} m; keep the gates inside the silo",
                        v[0], v[1], half));
      xs.push_back(v[0]);
    }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [&](double a, double b) { return b - a <= eps; }),
           xs.end());

  // Every y where the square or a hole's boundary meets the line x, ascending.
  auto cuts = [&](double x) {
    std::vector<double> ys{-half, half};
    for (const auto& h : holes) {
      double lo = 0.0, hi = 0.0;
      if (chain_at(h, x, eps, lo, hi)) ys.push_back(lo), ys.push_back(hi);
    }
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end(), [&](double a, double b) { return b - a <= eps; }),
             ys.end());
    return ys;
  };

  StlWriter out(solid);
  for (std::size_t s = 0; s + 1 < xs.size(); ++s) {
    const double x0 = xs[s], x1 = xs[s + 1], xm = 0.5 * (x0 + x1);
    const std::vector<double> left = cuts(x0), right = cuts(x1);
    // The holes across this slab, bottom to top, as (lo, hi) at x0 and at x1.
    struct Span {
      double lo0, hi0, lo1, hi1, mid;
    };
    std::vector<Span> spans;
    for (const auto& h : holes) {
      double lo = 0.0, hi = 0.0;
      if (!chain_at(h, xm, 0.0, lo, hi)) continue;
      Span sp{};
      chain_at(h, x0, eps, sp.lo0, sp.hi0);
      chain_at(h, x1, eps, sp.lo1, sp.hi1);
      sp.mid = lo;
      spans.push_back(sp);
    }
    std::sort(spans.begin(), spans.end(),
              [](const Span& a, const Span& b) { return a.mid < b.mid; });
    for (std::size_t k = 1; k < spans.size(); ++k)
      if (spans[k].lo0 < spans[k - 1].hi0 - eps || spans[k].lo1 < spans[k - 1].hi1 - eps)
        throw io::InputError("two gates overlap; separate them");
    // Free trapezoids: below the first hole, between holes, above the last.
    for (std::size_t k = 0; k <= spans.size(); ++k) {
      const double b0 = k == 0 ? -half : spans[k - 1].hi0, b1 = k == 0 ? -half : spans[k - 1].hi1;
      const double t0 = k == spans.size() ? half : spans[k].lo0;
      const double t1 = k == spans.size() ? half : spans[k].lo1;
      Polygon p;
      auto add = [&](double x, double y) {
        if (p.empty() || std::abs(p.back()[0] - x) > eps || std::abs(p.back()[1] - y) > eps)
          p.push_back({x, y});
      };
      add(x0, b0);
      add(x1, b1);
      for (double y : right)
        if (y > b1 + eps && y < t1 - eps) add(x1, y);
      add(x1, t1);
      add(x0, t0);
      for (auto it = left.rbegin(); it != left.rend(); ++it)
        if (*it<t0 - eps&& * it> b0 + eps) add(x0, *it);
      if (p.size() > 1 && std::abs(p.front()[0] - p.back()[0]) <= eps &&
          std::abs(p.front()[1] - p.back()[1]) <= eps)
        p.pop_back();
      if (p.size() >= 3) out.fan(p, z);
    }
  }
  return out.finish();
}

}  // namespace silosense::scenario
