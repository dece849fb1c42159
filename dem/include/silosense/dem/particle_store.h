#pragma once
// Per-particle state as a structure of arrays: each field is one contiguous array, so the hot
// loops stream only the fields they read. The engine re-sorts the arrays by neighbour cell every
// few list rebuilds (locality); particles keep their `id` through sorting and removal.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "silosense/dem/types.h"

namespace silosense::dem {

struct ParticleStore {
  std::vector<Vec3> position;
  std::vector<Vec3> velocity;  // at the full step after step()
  std::vector<Vec3> angular_velocity;
  std::vector<Vec3> force;  // net force of the last step (contacts + gravity, undamped)
  std::vector<Vec3> torque;
  std::vector<double> radius;
  std::vector<double> inv_mass;
  std::vector<double> inv_inertia;
  std::vector<std::int32_t> material;
  std::vector<std::int64_t> id;
  // Scratch for the force pass: velocities predicted at the new time (see engine.cpp).
  std::vector<Vec3> velocity_pred;
  std::vector<Vec3> angular_velocity_pred;

  std::size_t size() const { return id.size(); }
  void resize(std::size_t n);
  // New order: element k takes the old element order[k].
  void permute(const std::vector<std::uint32_t>& order);
  // Drops every particle whose flag is set; keeps the order of the others.
  void erase_flagged(const std::vector<char>& flags);
  double mass(std::size_t i) const { return 1.0 / inv_mass[i]; }
};

}  // namespace silosense::dem
