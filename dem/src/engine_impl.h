#pragma once
// Engine internals shared by engine.cpp (building, stepping) and engine_report.cpp (energy,
// statistics, guards, frames).
#include <optional>
#include <variant>

#include "contact_loop.h"
#include "engine_state.h"
#include "silosense/dem/contact_bond.h"
#include "silosense/dem/engine.h"
#include "silosense/dem/hertz_mindlin.h"
#include "silosense/dem/linear_pfc.h"
#include "silosense/dem/rolling_resistance.h"

namespace silosense::dem {

// One alternative per registered model; std::visit picks the instantiation once per pass.
using AnyContactLoop =
    std::variant<ContactLoop<LinearPfc>, ContactLoop<HertzMindlin>,
                 ContactLoop<WithRollingEpsd<LinearPfc>>,
                 ContactLoop<WithRollingEpsd<HertzMindlin>>, ContactLoop<LinearPfcBond>>;

// Writes particle i of the store from its spec: state at rest of forces, mass and inertia of a
// solid sphere of the material's density. Shared by the constructor and add_particles.
void init_particle(ParticleStore& p, std::size_t i, const ParticleSpec& q, std::int32_t material,
                   double density, std::int64_t id);

struct Engine::Impl {
  EngineState s;
  std::optional<AnyContactLoop> loop;

  // Saves history, optionally drops flagged particles, re-sorts when due, rebuilds the lists
  // and restores history.
  void rebuild(const std::vector<char>* erase = nullptr);
  void compute_forces() {
    std::visit([this](const auto& l) { l.compute(s); }, *loop);
  }
  // The same, running `after(i)` for each particle as soon as its force is gathered.
  template <class After>
  void compute_forces(After&& after) {
    std::visit([&](const auto& l) { l.compute(s, after); }, *loop);
  }
  double elastic_energy() const {
    return std::visit([this](const auto& l) { return l.elastic_energy(s); }, *loop);
  }
};

}  // namespace silosense::dem
