#pragma once
// The DEM engine: built from a SystemSpec, stepped by velocity Verlet, read through plain values
// (io::Frame, io::HistorySample). Results are identical bit for bit for any thread count.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "silosense/dem/particle_store.h"
#include "silosense/dem/system_spec.h"
#include "silosense/io/snapshot.h"

namespace silosense::io {
struct Checkpoint;
}

namespace silosense::dem {

// The registered contact models ("linear_pfc", "hertz_mindlin", "linear_pfc+rolling_epsd",
// "hertz_mindlin+rolling_epsd").
std::vector<std::string> contact_model_names();

struct EnergyBudget {
  double kinetic_j = 0.0;        // translational + rotational
  double elastic_j = 0.0;        // stored in contact springs
  double gravitational_j = 0.0;  // -sum m g.x (relative to the origin)
  double total_j() const { return kinetic_j + elastic_j + gravitational_j; }
};

// A wall of one engine, found by name (Engine::wall). Only the engine reads its index.
class WallId {
 private:
  friend class Engine;
  explicit WallId(std::size_t index) : index_(index) {}
  std::size_t index_;
};

// The smallest time step an engine accepts [s]: below it a run of any length is endless (a
// grain of 10 um in a stiff material still steps at about 1e-9 s).
inline constexpr double kMinTimeStep = 1e-10;

// Memory an engine holds per particle [bytes], for the checks that refuse a particle count the
// machine cannot hold before anything is allocated: the store, the neighbour lists and contact
// slots of a dense bed, and a driver's copies while filling. An estimate with a wide margin, not
// a measurement (docs/dem_engine.md, "Limits").
inline constexpr double kBytesPerParticle = 4096.0;

class Engine {
 public:
  // Validates everything (materials for the chosen model, walls, time step) and throws
  // io::InputError listing every problem.
  explicit Engine(const SystemSpec& spec);
  ~Engine();
  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;

  // One velocity-Verlet step; throws io::RuntimeFailure when a guard trips (checked every
  // run.guard_every_steps steps).
  void step();
  // Steps until time_s() has grown by `seconds` (rounded to whole steps): run_steps.
  void advance(double seconds);
  // `steps` steps, the same bits as as many step() calls, with one pass over the particles and
  // one join fewer per step: inside the run a step's closing half kick and the next one's
  // opening kick and drift share a pass. The state is that of whole steps when it returns.
  void run_steps(std::int64_t steps);

  double time_s() const;
  std::int64_t step_index() const;
  double time_step_s() const;
  double critical_time_step_s() const;
  const ParticleStore& particles() const;
  std::size_t particle_count() const;
  void set_threads(int threads);

  // Removes the particles for which `remove(store, index)` is true; returns how many.
  std::size_t remove_particles_if(
      const std::function<bool(const ParticleStore&, std::size_t)>& remove);
  std::size_t remove_particles_below(double z_m);
  // From now on particles below z_m leave at every list rebuild, as LIGGGHTS loses the atoms
  // that have left its box when it re-neighbours: no rebuild of their own. nullopt stops it.
  void remove_below_at_rebuilds(std::optional<double> z_m);
  double removed_mass_kg() const;
  double total_mass_kg() const;

  // Adds grains during a run (pluviation). Ids must be new; the energy guard's reference is reset
  // because the grains bring energy in.
  void add_particles(const std::vector<ParticleSpec>& particles);
  // PFC local damping coefficient in [0, 1): on while settling, off during discharge.
  void set_local_damping(double alpha);
  // Walls by the name their WallSpec gave them: a driver looks a wall up once and addresses it
  // by the handle, so the order the walls were added in cannot pick the wrong one. Throws
  // io::InputError listing the walls when none has that name.
  WallId wall(std::string_view name) const;
  // Opens or closes the hole named `hole` (a silo gate, FloorHole::name) of the floor `floor`.
  void set_hole_open(WallId floor, std::string_view hole, bool open);

  // Moving walls (engine_walls_motion.cpp; triaxial tests): a plane or cylinder wall translates
  // at `velocity_m_s`, a cylinder's radius changes at `radial_velocity_m_s` (> 0 widens).
  // Contacts see the wall's surface velocity; lists are rebuilt as the wall travels.
  void set_wall_velocity(WallId wall, const Vec3& velocity_m_s);
  void set_wall_radial_velocity(WallId wall, double radial_velocity_m_s);
  // Total force the particles exert on a wall [N], summed in store order (thread-independent);
  // for a cylinder, the sum of its outward radial components; and the touching contacts.
  Vec3 wall_force(WallId wall) const;
  double wall_radial_force(WallId wall) const;
  std::size_t wall_contact_count(WallId wall) const;
  // Current geometry of a moving wall: a plane's point, a cylinder's radius.
  Vec3 wall_point(WallId wall) const;
  double wall_radius(WallId wall) const;

  bool wall_active(WallId wall) const;
  void remove_wall(WallId wall);

  EnergyBudget energy() const;
  double max_contact_force() const;
  // Max unbalanced force / max contact force; +inf while nothing touches.
  double mechanical_ratio() const;
  std::size_t contact_count() const;
  // Contact bonds (linear_pfc+bond): bonds every touching grain pair whose materials have a bond
  // strength and returns how many; the count of pairs still bonded. 0 for other models.
  std::size_t bond_touching_pairs();
  std::size_t bonded_pair_count() const;
  double max_overlap_ratio() const;
  std::size_t neighbor_rebuilds() const;
  // The particle count summed over every step taken: the work a throughput figure divides.
  double particle_steps() const;

  // The particles' state with the wall contacts (wall_contacts()).
  io::Frame frame() const;
  // Every touching grain-wall contact, in store order (thread-independent), with the force the
  // grain exerts on the wall as the last force evaluation left it (io::WallContacts). Reads the
  // contact slots only: taking it does not change the run.
  io::WallContacts wall_contacts() const;
  io::HistorySample history_sample() const;

  // Checkpoints: the whole dynamic state (particles in store order, neighbour lists with their
  // reference positions, contact slots and history, wall and gate states, clock, guard
  // references) as entries "PREFIX.*". restore() builds an engine from `spec` (the same
  // materials, walls and settings; its particles are ignored) and that state; stepping it
  // continues bit for bit as the saved engine would have, for any thread count.
  void save_state(io::Checkpoint& out, const std::string& prefix) const;
  static Engine restore(SystemSpec spec, const io::Checkpoint& in, const std::string& prefix);

 private:
  // Throws io::RuntimeFailure when any guard fails (non-finite state, overlap, escape, energy).
  void check_guards() const;
  template <class Damp>
  void run_steps_as(std::int64_t steps, Damp damp);
  double max_unbalanced_force() const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace silosense::dem
