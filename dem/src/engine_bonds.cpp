// Contact bonds: the engine's side of linear_pfc+bond (dem/include/silosense/dem/contact_bond.h).
#include "engine_impl.h"

namespace silosense::dem {

std::size_t Engine::bond_touching_pairs() {
  return std::visit([this](const auto& l) { return l.bond_touching_pairs(impl_->s); },
                    *impl_->loop);
}

std::size_t Engine::bonded_pair_count() const {
  return std::visit([this](const auto& l) { return l.bonded_pairs(impl_->s); }, *impl_->loop);
}

}  // namespace silosense::dem
