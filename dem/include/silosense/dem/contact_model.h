#pragma once
// The contract of a contact model (docs/dem_engine.md, "Adding a contact model"). A model is a
// stateless struct: a nested Params built once per material pair, the size of its per-contact
// history, and pure functions of (params, geometry, history). ContactLoop<Model> inlines it in the
// hot loop; the model is picked once per run from the table in engine.cpp, never per contact.
#include <concepts>
#include <string_view>

#include "silosense/dem/contact_geometry.h"
#include "silosense/dem/material.h"

namespace silosense::dem {

template <class M>
concept ContactModel = requires(const typename M::Params& p, const ContactGeometry& g, double* h,
                                const double* ch, const Material& mat, io::Problems& problems,
                                const ModelOptions& opt) {
  { M::kName } -> std::convertible_to<std::string_view>;
  // Number of doubles of history per contact. Every entry must be odd under exchanging i and j
  // (vectors seen from i), because the engine flips it when a rebuild swaps a pair's order.
  { M::kHistorySize } -> std::convertible_to<int>;
  { M::kUsesRollingInertia } -> std::convertible_to<bool>;
  // Range checks of the properties this model reads, one problem line each.
  { M::Params::check(mat, problems) } -> std::same_as<void>;
  // Pair parameters from two materials (symmetric in its arguments).
  { M::Params::combine(mat, mat, opt) } -> std::same_as<typename M::Params>;
  // Largest stiffness a contact of radius R* may show, for the critical time step.
  { M::stiffness_bound(p, 1.0, 0.1) } -> std::convertible_to<double>;
  // Force of one touching contact; updates the history in place.
  { M::evaluate(p, g, h) } -> std::same_as<ContactForce>;
  // Elastic energy stored in the contact (normal and history springs).
  { M::elastic_energy(p, g, ch) } -> std::convertible_to<double>;
};

}  // namespace silosense::dem
