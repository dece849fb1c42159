#include "silo_driver_state.h"

#include <fmt/format.h>

#include "silosense/io/checkpoint_file.h"
#include "silosense/io/errors.h"

namespace silosense::scenario {
namespace {

std::int64_t to_int(std::uint64_t v) { return static_cast<std::int64_t>(v); }

// A count or index; negative only in a damaged file.
std::size_t count(const io::Checkpoint& c, const std::string& key) {
  const auto v = c.integer(key);
  if (v < 0)
    throw io::InputError(
        fmt::format("{}: checkpoint entry \"{}\" is negative ({}); the file is "
                    "damaged",
                    c.source, key, v));
  return static_cast<std::size_t>(v);
}

// The settling history not yet written, one array per column.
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
  c.put("silo.settle_history.time_s", t);
  c.put("silo.settle_history.mass_inside_kg", mass);
  c.put("silo.settle_history.kinetic_energy_j", ke);
  c.put("silo.settle_history.mechanical_ratio", mr);
  c.put("silo.settle_history.max_overlap_ratio", ov);
  c.put("silo.settle_history.step", step);
  c.put("silo.settle_history.particles_inside", inside);
  c.put("silo.settle_history.contacts", contacts);
}

std::vector<io::HistorySample> get_history(const io::Checkpoint& c) {
  const auto& t = c.reals_of("silo.settle_history.time_s");
  const std::size_t n = t.size();
  const auto& mass = c.reals_of("silo.settle_history.mass_inside_kg", n);
  const auto& ke = c.reals_of("silo.settle_history.kinetic_energy_j", n);
  const auto& mr = c.reals_of("silo.settle_history.mechanical_ratio", n);
  const auto& ov = c.reals_of("silo.settle_history.max_overlap_ratio", n);
  const auto& step = c.ints_of("silo.settle_history.step", n);
  const auto& inside = c.ints_of("silo.settle_history.particles_inside", n);
  const auto& contacts = c.ints_of("silo.settle_history.contacts", n);
  std::vector<io::HistorySample> out(n);
  for (std::size_t i = 0; i < n; ++i)
    out[i] = {t[i], step[i], mass[i], inside[i], ke[i], mr[i], ov[i], contacts[i]};
  return out;
}

}  // namespace

// Entry names: docs/formats.md, "Checkpoint file".
void save_driver_state(const SiloDriverState& st, io::Checkpoint& c) {
  c.put_int("silo.phase", static_cast<std::int64_t>(st.phase));
  c.put("silo.rng_state", std::vector<std::int64_t>{to_int(st.rng[0]), to_int(st.rng[1]),
                                                    to_int(st.rng[2]), to_int(st.rng[3])});
  c.put_real("silo.wall_time_before_s", st.wall_time_before_s);
  c.put_real("silo.particle_steps_before", st.particle_steps);

  const SiloRunSummary& s = st.summary;
  c.put_int("silo.summary.particles_generated", static_cast<std::int64_t>(s.particles_generated));
  c.put_real("silo.summary.radius_scale", s.radius_scale);
  c.put_real("silo.summary.fill_time_s", s.fill_time_s);
  c.put_real("silo.summary.fill_wall_s", s.fill_wall_s);
  c.put_real("silo.summary.fill_particle_steps", s.fill_particle_steps);
  c.put_real("silo.summary.settle_time_s", s.settle_time_s);
  c.put_int("silo.summary.settle_steps", s.settle_steps);
  c.put_int("silo.summary.settled", s.settled ? 1 : 0);
  c.put_real("silo.summary.settled_mechanical_ratio", s.settled_mechanical_ratio);
  c.put_real("silo.summary.bed_height_m", s.bed_height_m);
  c.put_real("silo.summary.bed_porosity", s.bed_porosity);
  c.put_real("silo.summary.initial_mass_kg", s.initial_mass_kg);
  c.put_int("silo.summary.frames", static_cast<std::int64_t>(s.frames));

  c.put_real("silo.settle.start_time_s", st.t_settle0);
  c.put_int("silo.settle.start_step", st.step_settle0);
  c.put_int("silo.settle.wall_slide", static_cast<std::int64_t>(st.slide));
  c.put_int("silo.settle.wall_slide_end_step", st.slide_end_step);
  put_history(c, st.settle_history);

  c.put_real("silo.discharge.start_time_s", st.t_open);
  c.put_real("silo.discharge.start_removed_mass_kg", st.removed0);
  c.put_real("silo.discharge.time_s", st.t);
  c.put_real("silo.discharge.last_exit_time_s", st.last_exit_t);
  c.put_real("silo.discharge.time_20_percent_s", st.t20);
  c.put_real("silo.discharge.time_60_percent_s", st.t60);
  c.put_real("silo.discharge.next_frame_time_s", st.next_every);
  c.put_int("silo.discharge.snapshot_times_passed", static_cast<std::int64_t>(st.next_time));
  c.put_int("silo.discharge.snapshot_fractions_passed",
            static_cast<std::int64_t>(st.next_fraction));
  c.put("silo.discharge.gates_opened",
        std::vector<std::int64_t>(st.opened.begin(), st.opened.end()));
  c.put_real("silo.discharge.last_frame_time_s", st.last_frame_t);

  c.put_int("silo.run_file.frames", static_cast<std::int64_t>(st.frames_in_file));
  c.put_int("silo.run_file.history", static_cast<std::int64_t>(st.history_in_file));
}

SiloDriverState load_driver_state(const io::Checkpoint& c, std::size_t gates) {
  SiloDriverState st;
  const auto phase = c.integer("silo.phase");
  if (phase != static_cast<std::int64_t>(SiloPhase::kSettle) &&
      phase != static_cast<std::int64_t>(SiloPhase::kDischarge))
    throw io::InputError(
        fmt::format("{}: checkpoint phase {} is not settling or discharge; the "
                    "file is damaged",
                    c.source, phase));
  st.phase = static_cast<SiloPhase>(phase);
  const auto& rng = c.ints_of("silo.rng_state", 4);
  for (std::size_t k = 0; k < 4; ++k) st.rng[k] = static_cast<std::uint64_t>(rng[k]);
  st.wall_time_before_s = c.real("silo.wall_time_before_s");
  st.particle_steps = c.real("silo.particle_steps_before");

  SiloRunSummary& s = st.summary;
  s.particles_generated = count(c, "silo.summary.particles_generated");
  s.radius_scale = c.real("silo.summary.radius_scale");
  s.fill_time_s = c.real("silo.summary.fill_time_s");
  // Checkpoints from before the fill's throughput was kept have neither entry: 0.
  if (c.has("silo.summary.fill_wall_s")) {
    s.fill_wall_s = c.real("silo.summary.fill_wall_s");
    s.fill_particle_steps = c.real("silo.summary.fill_particle_steps");
  }
  s.settle_time_s = c.real("silo.summary.settle_time_s");
  s.settle_steps = c.integer("silo.summary.settle_steps");
  s.settled = c.integer("silo.summary.settled") != 0;
  s.settled_mechanical_ratio = c.real("silo.summary.settled_mechanical_ratio");
  s.bed_height_m = c.real("silo.summary.bed_height_m");
  s.bed_porosity = c.real("silo.summary.bed_porosity");
  s.initial_mass_kg = c.real("silo.summary.initial_mass_kg");
  s.frames = count(c, "silo.summary.frames");

  st.t_settle0 = c.real("silo.settle.start_time_s");
  st.step_settle0 = static_cast<std::int64_t>(count(c, "silo.settle.start_step"));
  // Checkpoints from before the wall slide existed have neither entry: no slide.
  if (c.has("silo.settle.wall_slide")) {
    const auto slide = c.integer("silo.settle.wall_slide");
    if (slide < 0 || slide > 2)
      throw io::InputError(fmt::format(
          "{}: checkpoint entry \"silo.settle.wall_slide\" is {} (0, 1 or 2); the file is damaged",
          c.source, slide));
    st.slide = static_cast<SiloDriverState::Slide>(slide);
    st.slide_end_step = c.integer("silo.settle.wall_slide_end_step");
  }
  st.settle_history = get_history(c);

  st.t_open = c.real("silo.discharge.start_time_s");
  st.removed0 = c.real("silo.discharge.start_removed_mass_kg");
  st.t = c.real("silo.discharge.time_s");
  st.last_exit_t = c.real("silo.discharge.last_exit_time_s");
  st.t20 = c.real("silo.discharge.time_20_percent_s");
  st.t60 = c.real("silo.discharge.time_60_percent_s");
  st.next_every = c.real("silo.discharge.next_frame_time_s");
  st.next_time = count(c, "silo.discharge.snapshot_times_passed");
  st.next_fraction = count(c, "silo.discharge.snapshot_fractions_passed");
  const auto& opened = c.ints_of("silo.discharge.gates_opened", gates);
  st.opened.assign(opened.begin(), opened.end());
  // Absent from checkpoints written before the entry existed: the run then ends with a frame
  // even when it just wrote one, as those runs did.
  if (c.has("silo.discharge.last_frame_time_s"))
    st.last_frame_t = c.real("silo.discharge.last_frame_time_s");

  st.frames_in_file = count(c, "silo.run_file.frames");
  st.history_in_file = count(c, "silo.run_file.history");
  return st;
}

}  // namespace silosense::scenario
