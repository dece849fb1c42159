#pragma once
// Linked cells + Verlet lists with a skin (Allen & Tildesley, ch. 5). The pair list is a half
// list in CSR form: row i holds partners j > i within ri + rj + skin. A reverse CSR lists, for
// each particle, the slots where it is the partner, so that the force gather of every particle
// visits its contacts in one fixed order (thread-count-independent sums, no atomics).
#include <cstdint>
#include <vector>

#include "silosense/dem/particle_store.h"
#include "silosense/dem/wall.h"

namespace silosense::dem {

struct NeighborLists {
  std::vector<std::uint32_t> pair_begin;  // size n + 1
  std::vector<std::uint32_t> partner;     // one per pair slot
  std::vector<std::uint32_t> rev_begin;   // size n + 1
  std::vector<std::uint32_t> rev_slot;    // slots where the particle is the partner
  std::vector<std::uint32_t> wall_begin;  // size n + 1
  std::vector<std::uint32_t> wall_index;  // one per particle-wall slot
  std::vector<Vec3> position_at_build;
  // Work of rows [0, i) of the force pass, counted from the pairs touching when the lists were
  // first used (a touching pair costs several times a listed one); it splits rows between
  // threads. Empty until then: the build clears it.
  std::vector<std::size_t> row_work;

  std::size_t pair_slots() const { return partner.size(); }
  std::size_t wall_slots() const { return wall_index.size(); }
};

// Permutation that orders particles by linked cell (x fastest), stable within a cell.
std::vector<std::uint32_t> cell_order(const ParticleStore& p, double cell_size);

void build_neighbor_lists(const ParticleStore& p, const std::vector<PreparedWall>& walls,
                          const std::vector<char>& wall_active, double skin, int threads,
                          NeighborLists& lists);

}  // namespace silosense::dem
