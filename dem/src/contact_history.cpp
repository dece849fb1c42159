#include <algorithm>

#include "engine_state.h"
#include "parallel_for.h"

namespace silosense::dem {

void ContactSlots::resize(std::size_t pairs, std::size_t wall_pairs) {
  const auto k = static_cast<std::size_t>(stride);
  history.assign(pairs * k, 0.0);
  force.assign(pairs, Vec3::Zero());
  torque_j.assign(pairs, Vec3::Zero());
  overlap.assign(pairs, 0.0);
  wall_history.assign(wall_pairs * k, 0.0);
  wall_force.assign(wall_pairs, Vec3::Zero());
  wall_overlap.assign(wall_pairs, 0.0);
}

HistoryArchive save_history(const EngineState& s) {
  HistoryArchive a;
  const auto& p = s.particles;
  const auto& l = s.lists;
  const auto& c = s.slots;
  const auto k = static_cast<std::size_t>(c.stride);
  // Rows of the lists as they were built; particles appended since (add_particles) have none.
  if (c.overlap.size() != l.pair_slots() || l.pair_begin.empty() ||
      l.pair_begin.size() > p.size() + 1) {
    return a;
  }
  a.rows = l.pair_begin.size() - 1;
  a.pair_begin.assign(a.rows + 1, 0);
  a.wall_begin.assign(a.rows + 1, 0);
  for (std::size_t i = 0; i < a.rows; ++i) {
    for (std::uint32_t s_ = l.pair_begin[i]; s_ < l.pair_begin[i + 1]; ++s_) {
      // Separated pairs are cleared to exactly 0; a bonded pair in tension keeps a negative one.
      if (c.overlap[s_] == 0.0) continue;
      a.pair_partner.push_back(l.partner[s_]);
      a.pair_values.insert(a.pair_values.end(),
                           c.history.begin() + static_cast<std::ptrdiff_t>(s_ * k),
                           c.history.begin() + static_cast<std::ptrdiff_t>((s_ + 1) * k));
      a.pair_values.push_back(c.overlap[s_]);
    }
    a.pair_begin[i + 1] = static_cast<std::uint32_t>(a.pair_partner.size());
    for (std::uint32_t w = l.wall_begin[i]; w < l.wall_begin[i + 1]; ++w) {
      if (c.wall_overlap[w] <= 0.0) continue;
      a.wall_index.push_back(l.wall_index[w]);
      a.wall_values.insert(a.wall_values.end(),
                           c.wall_history.begin() + static_cast<std::ptrdiff_t>(w * k),
                           c.wall_history.begin() + static_cast<std::ptrdiff_t>((w + 1) * k));
      a.wall_values.push_back(c.wall_overlap[w]);
    }
    a.wall_begin[i + 1] = static_cast<std::uint32_t>(a.wall_index.size());
  }
  return a;
}

void restore_history(const HistoryArchive& a, const std::vector<std::uint32_t>& old_of_new,
                     EngineState& s) {
  const auto& l = s.lists;
  auto& c = s.slots;
  const auto k = static_cast<std::size_t>(c.stride);
  const std::size_t block = k + 1;
  c.resize(l.pair_slots(), l.wall_slots());
  if (a.rows == 0) return;
  const std::size_t n = l.pair_begin.size() - 1;
  auto old = [&](std::size_t i) {
    const std::uint32_t o = i < old_of_new.size() ? old_of_new[i] : HistoryArchive::kNone;
    return o < a.rows ? o : HistoryArchive::kNone;
  };
  // Each slot is looked up and written by one thread: the same bits for any thread count. An
  // old row holds a few contacts, so a scan finds the pair.
  parallel_for(s.threads, n, [&](std::size_t i) {
    const std::uint32_t oi = old(i);
    if (oi == HistoryArchive::kNone) return;
    for (std::uint32_t s_ = l.pair_begin[i]; s_ < l.pair_begin[i + 1]; ++s_) {
      const std::uint32_t oj = old(l.partner[s_]);
      if (oj == HistoryArchive::kNone) continue;
      const std::uint32_t row = std::min(oi, oj), partner = std::max(oi, oj);
      for (std::uint32_t e = a.pair_begin[row]; e < a.pair_begin[row + 1]; ++e) {
        if (a.pair_partner[e] != partner) continue;
        // Shear and rolling springs are vectors seen from the row particle: odd under a swap.
        const double sign = oi < oj ? 1.0 : -1.0;
        const double* v = &a.pair_values[e * block];
        for (std::size_t q = 0; q < k; ++q) c.history[s_ * k + q] = sign * v[q];
        c.overlap[s_] = v[k];
        break;
      }
    }
    for (std::uint32_t w = l.wall_begin[i]; w < l.wall_begin[i + 1]; ++w) {
      for (std::uint32_t e = a.wall_begin[oi]; e < a.wall_begin[oi + 1]; ++e) {
        if (a.wall_index[e] != l.wall_index[w]) continue;
        const double* v = &a.wall_values[e * block];
        for (std::size_t q = 0; q < k; ++q) c.wall_history[w * k + q] = v[q];
        c.wall_overlap[w] = v[k];
        break;
      }
    }
  });
}

}  // namespace silosense::dem
