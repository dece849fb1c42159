// The spatial re-sort (cell_order, dem/src/neighbor_list.cpp): threads take contiguous ranges of
// the sorted particles, so the first half of the order must be one side of a plane across the
// bed's slowest-varying axis. A flat bed is cut across its long axis (a cut into z slabs put
// every contact between its few layers on two threads); a bed about as wide as high keeps z.
#include <gtest/gtest.h>

#include <algorithm>

#include "neighbor_list.h"

namespace dem = silosense::dem;

namespace {
// A lattice of nx x ny x nz spheres of radius 0.5 at unit spacing, stored in a scrambled order.
dem::ParticleStore lattice(int nx, int ny, int nz) {
  dem::ParticleStore p;
  p.resize(static_cast<std::size_t>(nx * ny * nz));
  std::size_t k = 0;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x, ++k) {
        p.position[k] = dem::Vec3(x, y, z);
        p.radius[k] = 0.5;
      }
  std::vector<std::uint32_t> scramble(p.size());
  for (std::size_t i = 0; i < scramble.size(); ++i)
    scramble[i] = static_cast<std::uint32_t>((i * 7919) % scramble.size());  // 7919 prime
  p.permute(scramble);
  return p;
}

// The largest coordinate `axis` of the first half of the order, and the smallest of the second.
std::pair<double, double> halves(const dem::ParticleStore& p,
                                 const std::vector<std::uint32_t>& order, int axis) {
  const std::size_t half = order.size() / 2;
  double first_max = -1e9, second_min = 1e9;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const double c = p.position[order[k]][axis];
    if (k < half)
      first_max = std::max(first_max, c);
    else
      second_min = std::min(second_min, c);
  }
  return {first_max, second_min};
}
}  // namespace

TEST(CellOrder, FlatBedIsCutAcrossItsLongAxis) {
  const dem::ParticleStore p = lattice(20, 8, 2);  // 20 x 8 cells in plan, 2 layers
  const auto order = dem::cell_order(p, 1.0);
  ASSERT_EQ(order.size(), p.size());
  const auto [first_max, second_min] = halves(p, order, 0);
  EXPECT_LE(first_max, second_min) << "the halves overlap along x";
  // Row by row with z slowest, the halves would be the two layers instead.
  const auto [z_first, z_second] = halves(p, order, 2);
  EXPECT_EQ(z_first, 1.0);
  EXPECT_EQ(z_second, 0.0);
}

TEST(CellOrder, TallBedKeepsZSlowest) {
  const dem::ParticleStore p = lattice(8, 8, 6);
  const auto order = dem::cell_order(p, 1.0);
  const auto [first_max, second_min] = halves(p, order, 2);
  EXPECT_LE(first_max, second_min);
  // x varies fastest: the first particles walk along x.
  EXPECT_EQ(p.position[order[1]][0] - p.position[order[0]][0], 1.0);
}

TEST(CellOrder, IsAPermutation) {
  const dem::ParticleStore p = lattice(20, 8, 2);
  auto order = dem::cell_order(p, 1.0);
  std::sort(order.begin(), order.end());
  for (std::size_t i = 0; i < order.size(); ++i) ASSERT_EQ(order[i], i);
}
