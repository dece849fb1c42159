#pragma once
// 2D bucket grid of vertical columns over the silo. A sphere is listed in every column its
// horizontal bounding square overlaps, so a query at (x, y) only looks at one column; each
// column is sorted by sphere top, highest first, so a downward ray stops after the first few.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace silosense::surface::detail {

struct Sphere {
  double x, y, z, r;  // z: centre height above the floor
  double top() const { return z + r; }
};

class ColumnGrid {
 public:
  ColumnGrid() = default;
  ColumnGrid(const std::vector<Sphere>& spheres, double half_width_m, double cell_m)
      : x0_(-half_width_m), cell_(cell_m) {
    n_ = static_cast<int>(std::ceil(2.0 * half_width_m / cell_m)) + 1;
    std::vector<std::uint32_t> count(static_cast<std::size_t>(n_) * n_ + 1, 0);
    for_each_cell_of(spheres, [&](std::size_t c, std::uint32_t) { ++count[c + 1]; });
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    offset_ = count;
    index_.resize(offset_.back());
    for_each_cell_of(spheres, [&](std::size_t c, std::uint32_t k) { index_[count[c]++] = k; });
    for (std::size_t c = 0; c + 1 < offset_.size(); ++c) {
      std::sort(index_.begin() + offset_[c], index_.begin() + offset_[c + 1],
                [&](std::uint32_t a, std::uint32_t b) {
                  return spheres[a].top() > spheres[b].top() ||
                         (spheres[a].top() == spheres[b].top() && a < b);
                });
    }
  }

  int n() const { return n_; }
  double cell() const { return cell_; }
  double x0() const { return x0_; }
  int cell_of(double v) const {
    return std::clamp(static_cast<int>(std::floor((v - x0_) / cell_)), 0, n_ - 1);
  }
  bool inside(double x, double y) const {
    const double hi = x0_ + cell_ * n_;
    return x >= x0_ && y >= x0_ && x < hi && y < hi;
  }
  // Indices of the spheres in column (i, j), highest top first.
  template <class F>
  void visit(int i, int j, F&& f) const {
    const std::size_t c = static_cast<std::size_t>(j) * n_ + i;
    for (std::uint32_t p = offset_[c]; p < offset_[c + 1]; ++p) {
      if (!f(index_[p])) return;
    }
  }

 private:
  template <class F>
  void for_each_cell_of(const std::vector<Sphere>& spheres, F&& f) const {
    for (std::uint32_t k = 0; k < spheres.size(); ++k) {
      const Sphere& s = spheres[k];
      const int i0 = cell_of(s.x - s.r), i1 = cell_of(s.x + s.r);
      const int j0 = cell_of(s.y - s.r), j1 = cell_of(s.y + s.r);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) f(static_cast<std::size_t>(j) * n_ + i, k);
    }
  }

  double x0_ = 0.0;
  double cell_ = 1.0;
  int n_ = 0;
  std::vector<std::uint32_t> offset_;
  std::vector<std::uint32_t> index_;
};

}  // namespace silosense::surface::detail
