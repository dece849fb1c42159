#include "silosense/dem/particle_store.h"

namespace silosense::dem {
namespace {

template <class T>
void permute_one(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

template <class T>
void erase_one(std::vector<T>& v, const std::vector<char>& flags) {
  std::size_t w = 0;
  for (std::size_t r = 0; r < v.size(); ++r) {
    if (!flags[r]) v[w++] = v[r];
  }
  v.resize(w);
}

template <class F>
void for_each_field(ParticleStore& s, F&& f) {
  f(s.position);
  f(s.velocity);
  f(s.angular_velocity);
  f(s.force);
  f(s.torque);
  f(s.radius);
  f(s.inv_mass);
  f(s.inv_inertia);
  f(s.material);
  f(s.id);
  f(s.velocity_pred);
  f(s.angular_velocity_pred);
}

}  // namespace

void ParticleStore::resize(std::size_t n) {
  for_each_field(*this, [n](auto& v) { v.resize(n); });
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  for_each_field(*this, [&order](auto& v) { permute_one(v, order); });
}

void ParticleStore::erase_flagged(const std::vector<char>& flags) {
  for_each_field(*this, [&flags](auto& v) { erase_one(v, flags); });
}

}  // namespace silosense::dem
