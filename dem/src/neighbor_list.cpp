#include "neighbor_list.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "parallel_for.h"

namespace silosense::dem {
namespace {

struct CellGrid {
  Vec3 origin;
  double cell = 1.0;
  std::array<long, 3> dims{1, 1, 1};
  std::vector<std::uint32_t> cell_of;     // per particle
  std::vector<std::uint32_t> cell_start;  // size cells + 1
  std::vector<std::uint32_t> members;     // particles by cell

  long index(long x, long y, long z) const { return (z * dims[1] + y) * dims[0] + x; }
};

CellGrid make_grid(const ParticleStore& p, double min_cell) {
  CellGrid g;
  const std::size_t n = p.size();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(p.position[i]);
    hi = hi.cwiseMax(p.position[i]);
  }
  if (n == 0) lo = hi = Vec3::Zero();
  const Vec3 extent = hi - lo;
  g.origin = lo;
  g.cell = min_cell;
  // Keep the grid near one cell per particle: a sparse bed in a big box must not allocate
  // millions of empty cells.
  const double cap = 2.0 * static_cast<double>(n) + 64.0;
  for (;;) {
    // Capped before the cast: a grain flung far away (the escape guard runs every
    // guard_every_steps) must not make the conversion overflow.
    for (int d = 0; d < 3; ++d)
      g.dims[d] = static_cast<long>(std::min(extent[d] / g.cell, 1e15)) + 1;
    if (static_cast<double>(g.dims[0]) * static_cast<double>(g.dims[1]) *
            static_cast<double>(g.dims[2]) <=
        cap)
      break;
    g.cell *= 1.25;
  }
  const std::size_t cells = static_cast<std::size_t>(g.dims[0] * g.dims[1] * g.dims[2]);
  g.cell_of.resize(n);
  g.cell_start.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    long c[3];
    for (int d = 0; d < 3; ++d) {
      c[d] = std::clamp(static_cast<long>((p.position[i][d] - lo[d]) / g.cell), 0L, g.dims[d] - 1);
    }
    g.cell_of[i] = static_cast<std::uint32_t>(g.index(c[0], c[1], c[2]));
    ++g.cell_start[g.cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.members.resize(n);
  std::vector<std::uint32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    g.members[fill[g.cell_of[i]]++] = static_cast<std::uint32_t>(i);
  return g;
}

double max_radius(const ParticleStore& p) {
  double r = 0.0;
  for (double x : p.radius) r = std::max(r, x);
  return r;
}

// Prefix sum of per-row counts into a CSR begin array.
void prefix(std::vector<std::uint32_t>& begin) {
  std::partial_sum(begin.begin(), begin.end(), begin.begin());
}

// CSR rows 0..n-1 of what `visit(i, emit)` emits, in visit order, visiting each row once: each
// chunk of rows appends to its own buffer, and the buffers are copied into place after the
// prefix sum. Same rows in the same order for any thread count.
template <class Visit>
void build_csr(int threads, std::size_t n, Visit&& visit, std::vector<std::uint32_t>& begin,
               std::vector<std::uint32_t>& out) {
  begin.assign(n + 1, 0);
  const std::size_t chunks =
      threads > 1 && n >= kMinParallel ? chunk_count(pool_team(threads), n) : 1;
  std::vector<std::vector<std::uint32_t>> parts(chunks);
  auto rows = [&](std::size_t c, std::size_t) {
    const std::size_t lo = n * c / chunks, hi = n * (c + 1) / chunks;
    std::vector<std::uint32_t>& buf = parts[c];
    buf.reserve(hi - lo);
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t before = buf.size();
      visit(i, [&](std::uint32_t j) { buf.push_back(j); });
      begin[i + 1] = static_cast<std::uint32_t>(buf.size() - before);
    }
  };
  const PoolLoop loop = detail::pool_loop(chunks, rows);
  run_pool_loops(threads, &loop, 1);
  prefix(begin);
  out.resize(begin[n]);
  auto copy = [&](std::size_t c, std::size_t) {
    if (!parts[c].empty())
      std::copy(parts[c].begin(), parts[c].end(), out.begin() + begin[n * c / chunks]);
  };
  const PoolLoop place = detail::pool_loop(chunks, copy);
  run_pool_loops(threads, &place, 1);
}

}  // namespace

std::vector<std::uint32_t> cell_order(const ParticleStore& p, double cell_size) {
  // Cells row by row, x fastest, z slowest, unless the bed is flat: then its longest axis
  // varies slowest. Threads take contiguous ranges, so their boundaries are planes across the
  // slowest axis; a flat bed cut into z slabs had every contact between its few layers cross
  // threads (the 3,000-grain bed: 2 threads 27 % faster with the long axis slowest). A bed less
  // than twice as wide as high keeps z slowest: there y slowest was 2-4 % slower on 1 thread.
  CellGrid g = make_grid(p, cell_size);
  const int longest = g.dims[0] >= g.dims[1] ? 0 : 1;
  if (g.dims[longest] < 2 * g.dims[2]) return std::move(g.members);  // already x fastest
  const std::size_t n = p.size();
  const std::array<int, 3> axis{1 - longest, 2, longest};  // fastest first
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const long c = g.cell_of[i];
    const std::array<long, 3> at{c % g.dims[0], (c / g.dims[0]) % g.dims[1],
                                 c / (g.dims[0] * g.dims[1])};
    key[i] = static_cast<std::uint64_t>(
        (at[axis[2]] * g.dims[axis[1]] + at[axis[1]]) * g.dims[axis[0]] + at[axis[0]]);
  }
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  return order;
}

void build_neighbor_lists(const ParticleStore& p, const std::vector<PreparedWall>& walls,
                          const std::vector<char>& wall_active, double skin, int threads,
                          NeighborLists& lists) {
  const std::size_t n = p.size();
  const CellGrid g = make_grid(p, 2.0 * max_radius(p) + skin);

  // Each row visits its 27 cells in a fixed order (build_csr keeps that order).
  auto visit = [&](std::size_t i, auto&& emit) {
    const std::uint32_t c = g.cell_of[i];
    const long cx = c % g.dims[0];
    const long cy = (c / g.dims[0]) % g.dims[1];
    const long cz = c / (g.dims[0] * g.dims[1]);
    for (long z = std::max(cz - 1, 0L); z <= std::min(cz + 1, g.dims[2] - 1); ++z) {
      for (long y = std::max(cy - 1, 0L); y <= std::min(cy + 1, g.dims[1] - 1); ++y) {
        for (long x = std::max(cx - 1, 0L); x <= std::min(cx + 1, g.dims[0] - 1); ++x) {
          const auto cell = static_cast<std::size_t>(g.index(x, y, z));
          const std::uint32_t first = g.cell_start[cell], last = g.cell_start[cell + 1];
          // A cell lists its members in ascending order: skip it if all come before i.
          if (first == last || g.members[last - 1] <= i) continue;
          for (std::uint32_t k = first; k < last; ++k) {
            const std::uint32_t j = g.members[k];
            if (j <= i) continue;
            const double cut = p.radius[i] + p.radius[j] + skin;
            if ((p.position[i] - p.position[j]).squaredNorm() < cut * cut) emit(j);
          }
        }
      }
    }
  };
  build_csr(threads, n, visit, lists.pair_begin, lists.partner);

  // Reverse CSR, filled in slot order.
  lists.rev_begin.assign(n + 1, 0);
  for (std::uint32_t j : lists.partner) ++lists.rev_begin[j + 1];
  prefix(lists.rev_begin);
  lists.rev_slot.resize(lists.partner.size());
  {
    std::vector<std::uint32_t> fill(lists.rev_begin.begin(), lists.rev_begin.end() - 1);
    for (std::size_t s = 0; s < lists.partner.size(); ++s) {
      lists.rev_slot[fill[lists.partner[s]]++] = static_cast<std::uint32_t>(s);
    }
  }

  // Particle-wall slots: every active wall within reach of r + skin.
  auto wall_visit = [&](std::size_t i, auto&& emit) {
    const double reach = p.radius[i] + skin;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (!wall_active[w]) continue;
      const WallProximity q = walls[w].proximity(p.position[i], reach);
      if (q.near && q.distance < reach) emit(static_cast<std::uint32_t>(w));
    }
  };
  build_csr(threads, n, wall_visit, lists.wall_begin, lists.wall_index);
  lists.position_at_build = p.position;
  lists.row_work.clear();
}

}  // namespace silosense::dem
