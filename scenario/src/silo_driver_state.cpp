#include "silo_driver_state.h"

#include <fmt/format.h>

#include <algorithm>

#include "silosense/io/checkpoint_file.h"
#include "silosense/io/errors.h"

namespace silosense::scenario {
namespace {

std::int64_t to_int(std::uint64_t v) { return static_cast<std::int64_t>(v); }

// The history columns, one array each.
void put_history(io::Checkpoint& c, const std::vector<io::HistorySample>& h) {
  std::vector<double> t, mass, ke, mr, ov;
  std::vector<std::int64_t> step, inside, contacts;
  for (const auto& s : h) {
    t.push_back(s.time_s);
    mass.push_back(s.mass_inside_kg);
    ke.push_back(s.kinetic_energy_j);
    mr.push_back(s.mechanical_ratio);
    ov.push_back(s.max_overlap_ratio);
    step.push_back(s.step);
    inside.push_back(s.particles_inside);
    contacts.push_back(s.contacts);
  }
  c.put("silo.settle_time_s", t);
  c.put("silo.settle_mass_inside_kg", mass);
  c.put("silo.settle_kinetic_energy_j", ke);
  c.put("silo.settle_mechanical_ratio", mr);
  c.put("silo.settle_max_overlap_ratio", ov);
  c.put("silo.settle_step", step);
  c.put("silo.settle_particles_inside", inside);
  c.put("silo.settle_contacts", contacts);
}

std::vector<io::HistorySample> get_history(const io::Checkpoint& c) {
  const auto& t = c.reals_of("silo.settle_time_s");
  const std::size_t n = t.size();
  const auto& mass = c.reals_of("silo.settle_mass_inside_kg", n);
  const auto& ke = c.reals_of("silo.settle_kinetic_energy_j", n);
  const auto& mr = c.reals_of("silo.settle_mechanical_ratio", n);
  const auto& ov = c.reals_of("silo.settle_max_overlap_ratio", n);
  const auto& step = c.ints_of("silo.settle_step", n);
  const auto& inside = c.ints_of("silo.settle_particles_inside", n);
  const auto& contacts = c.ints_of("silo.settle_contacts", n);
  std::vector<io::HistorySample> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = {t[i], step[i], mass[i], inside[i], ke[i], mr[i], ov[i], contacts[i]};
  return out;
}

}  // namespace

void save_driver_state(const SiloDriverState& st, io::Checkpoint& c) {
  const SiloRunSummary& s = st.summary;
  c.put_int("silo.phase", static_cast<std::int64_t>(st.phase));
  c.put("silo.rng", std::vector<std::int64_t>{to_int(st.rng[0]), to_int(st.rng[1]),
                                              to_int(st.rng[2]), to_int(st.rng[3])});
  c.put("silo.summary_reals",
        std::vector<double>{s.radius_scale, s.fill_time_s, s.settle_time_s,
                            s.settled_mechanical_ratio, s.bed_height_m, s.bed_porosity,
                            s.initial_mass_kg});
  c.put("silo.summary_ints",
        std::vector<std::int64_t>{static_cast<std::int64_t>(s.particles_generated),
                                  s.settle_steps, s.settled ? 1 : 0,
                                  static_cast<std::int64_t>(s.frames)});
  c.put("silo.clock",
        std::vector<double>{st.wall_time_before_s, st.particle_steps, st.t_settle0, st.t_open,
                            st.removed0, st.t, st.last_exit_t, st.t20, st.t60, st.next_every});
  c.put("silo.counters",
        std::vector<std::int64_t>{st.step_settle0, static_cast<std::int64_t>(st.next_time),
                                  static_cast<std::int64_t>(st.next_fraction),
                                  static_cast<std::int64_t>(st.frames_in_file),
                                  static_cast<std::int64_t>(st.history_in_file)});
  c.put("silo.gates_opened", std::vector<std::int64_t>(st.opened.begin(), st.opened.end()));
  put_history(c, st.settle_history);
}

SiloDriverState load_driver_state(const io::Checkpoint& c, std::size_t gates) {
  SiloDriverState st;
  const auto phase = c.integer("silo.phase");
  if (phase != static_cast<std::int64_t>(SiloPhase::kSettle) &&
      phase != static_cast<std::int64_t>(SiloPhase::kDischarge))
    throw io::InputError(fmt::format("{}: checkpoint phase {} is not settling or discharge; the "
                                     "file is damaged",
                                     c.source, phase));
  st.phase = static_cast<SiloPhase>(phase);
  const auto& rng = c.ints_of("silo.rng", 4);
  for (std::size_t k = 0; k < 4; ++k) st.rng[k] = static_cast<std::uint64_t>(rng[k]);
  SiloRunSummary& s = st.summary;
  const auto& sr = c.reals_of("silo.summary_reals", 7);
  s.radius_scale = sr[0];
  s.fill_time_s = sr[1];
  s.settle_time_s = sr[2];
  s.settled_mechanical_ratio = sr[3];
  s.bed_height_m = sr[4];
  s.bed_porosity = sr[5];
  s.initial_mass_kg = sr[6];
  const auto& si = c.ints_of("silo.summary_ints", 4);
  s.particles_generated = static_cast<std::size_t>(si[0]);
  s.settle_steps = si[1];
  s.settled = si[2] != 0;
  s.frames = static_cast<std::size_t>(si[3]);
  const auto& clock = c.reals_of("silo.clock", 10);
  st.wall_time_before_s = clock[0];
  st.particle_steps = clock[1];
  st.t_settle0 = clock[2];
  st.t_open = clock[3];
  st.removed0 = clock[4];
  st.t = clock[5];
  st.last_exit_t = clock[6];
  st.t20 = clock[7];
  st.t60 = clock[8];
  st.next_every = clock[9];
  const auto& n = c.ints_of("silo.counters", 5);
  if (*std::min_element(n.begin(), n.end()) < 0)
    throw io::InputError(fmt::format("{}: negative counters; the checkpoint is damaged", c.source));
  st.step_settle0 = n[0];
  st.next_time = static_cast<std::size_t>(n[1]);
  st.next_fraction = static_cast<std::size_t>(n[2]);
  st.frames_in_file = static_cast<std::size_t>(n[3]);
  st.history_in_file = static_cast<std::size_t>(n[4]);
  const auto& opened = c.ints_of("silo.gates_opened", gates);
  st.opened.assign(opened.begin(), opened.end());
  st.settle_history = get_history(c);
  return st;
}

}  // namespace silosense::scenario
