#include <algorithm>
#include <numeric>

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

namespace {

// Sorts keys and their value blocks together.
void sort_archive(std::vector<HistoryArchive::Key>& keys, std::vector<double>& values,
                  std::size_t block) {
  std::vector<std::size_t> order(keys.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return keys[x] < keys[y]; });
  std::vector<HistoryArchive::Key> k2(keys.size());
  std::vector<double> v2(values.size());
  for (std::size_t r = 0; r < order.size(); ++r) {
    k2[r] = keys[order[r]];
    std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(order[r] * block), block,
                v2.begin() + static_cast<std::ptrdiff_t>(r * block));
  }
  keys.swap(k2);
  values.swap(v2);
}

}  // namespace

HistoryArchive save_history(const EngineState& s) {
  HistoryArchive a;
  const auto& p = s.particles;
  const auto& l = s.lists;
  const auto& c = s.slots;
  const auto k = static_cast<std::size_t>(c.stride);
  const std::size_t block = k + 1;
  // Rows of the lists as they were built; particles appended since (add_particles) have none.
  if (c.overlap.size() != l.pair_slots() || l.pair_begin.empty() || l.pair_begin.size() > p.size() + 1) {
    return a;
  }
  const std::size_t rows = l.pair_begin.size() - 1;
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::uint32_t s_ = l.pair_begin[i]; s_ < l.pair_begin[i + 1]; ++s_) {
      // Separated pairs are cleared to exactly 0; a bonded pair in tension keeps a negative one.
      if (c.overlap[s_] == 0.0) continue;
      const std::int64_t a_id = p.id[i];
      const std::int64_t b_id = p.id[l.partner[s_]];
      // Shear and rolling springs are vectors seen from i: odd under swapping i and j.
      const double sign = a_id < b_id ? 1.0 : -1.0;
      a.pair_keys.push_back({std::min(a_id, b_id), std::max(a_id, b_id)});
      for (std::size_t q = 0; q < k; ++q) a.pair_values.push_back(sign * c.history[s_ * k + q]);
      a.pair_values.push_back(c.overlap[s_]);
    }
    for (std::uint32_t w = l.wall_begin[i]; w < l.wall_begin[i + 1]; ++w) {
      if (c.wall_overlap[w] <= 0.0) continue;
      a.wall_keys.push_back({p.id[i], static_cast<std::int64_t>(l.wall_index[w])});
      for (std::size_t q = 0; q < k; ++q) a.wall_values.push_back(c.wall_history[w * k + q]);
      a.wall_values.push_back(c.wall_overlap[w]);
    }
  }
  sort_archive(a.pair_keys, a.pair_values, block);
  sort_archive(a.wall_keys, a.wall_values, block);
  return a;
}

void restore_history(const HistoryArchive& a, EngineState& s) {
  const auto& p = s.particles;
  const auto& l = s.lists;
  auto& c = s.slots;
  const auto k = static_cast<std::size_t>(c.stride);
  const std::size_t block = k + 1;
  c.resize(l.pair_slots(), l.wall_slots());
  auto find = [](const std::vector<HistoryArchive::Key>& keys, HistoryArchive::Key key) {
    const auto it = std::lower_bound(keys.begin(), keys.end(), key);
    return it != keys.end() && *it == key ? static_cast<std::ptrdiff_t>(it - keys.begin()) : -1;
  };
  // Each slot is looked up and written by one thread: the same bits for any thread count.
  if (!a.pair_keys.empty()) {
    parallel_for(s.threads, p.size(), [&](std::size_t i) {
      for (std::uint32_t s_ = l.pair_begin[i]; s_ < l.pair_begin[i + 1]; ++s_) {
        const std::int64_t a_id = p.id[i];
        const std::int64_t b_id = p.id[l.partner[s_]];
        const auto at = find(a.pair_keys, {std::min(a_id, b_id), std::max(a_id, b_id)});
        if (at < 0) continue;
        const double sign = a_id < b_id ? 1.0 : -1.0;
        const double* v = &a.pair_values[static_cast<std::size_t>(at) * block];
        for (std::size_t q = 0; q < k; ++q) c.history[s_ * k + q] = sign * v[q];
        c.overlap[s_] = v[k];
      }
    });
  }
  if (!a.wall_keys.empty()) {
    parallel_for(s.threads, p.size(), [&](std::size_t i) {
      for (std::uint32_t w = l.wall_begin[i]; w < l.wall_begin[i + 1]; ++w) {
        const auto at = find(a.wall_keys, {p.id[i], static_cast<std::int64_t>(l.wall_index[w])});
        if (at < 0) continue;
        const double* v = &a.wall_values[static_cast<std::size_t>(at) * block];
        for (std::size_t q = 0; q < k; ++q) c.wall_history[w * k + q] = v[q];
        c.wall_overlap[w] = v[k];
      }
    });
  }
}

}  // namespace silosense::dem
