#include "silosense/scenario/silo_run.h"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include "random.h"
#include "silo_driver_state.h"
#include "silo_fill.h"
#include "silosense/dem/engine.h"
#include "silosense/io/checkpoint_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/silo_shape.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/version.h"

namespace silosense::scenario {

const char* to_string(DischargeEnd end) {
  switch (end) {
    case DischargeEnd::kEmptied:
      return "emptied";
    case DischargeEnd::kStopFraction:
      return "stop fraction reached";
    case DischargeEnd::kMaxTime:
      return "maximum time reached";
    case DischargeEnd::kJammed:
      return "jammed";
    case DischargeEnd::kStalled:
      return "flow stopped (residual heap)";
  }
  return "unknown";
}

io::RunInfo silo_run_info(const SiloScenario& s) {
  io::RunInfo info;
  info.scenario_name = s.name;
  info.scenario_text = s.text;
  info.tool_version = io::version_string();
  info.silo = s.silo.geometry;
  for (const auto& m : s.system.materials) info.materials.push_back(m.record());
  return info;
}

std::vector<dem::WallSpec> silo_walls(const SiloScenario& s, double top_z) {
  const auto& g = s.silo.geometry;
  std::vector<dem::WallSpec> walls;
  // With a hopper the cylinder starts at the transition and the cone closes the bottom down to
  // the outlet, which the floor plane (its one hole, "outlet") closes until the gate opens.
  const double transition_z = g.floor_z_m + io::hopper_depth_m(g);
  walls.push_back({"wall", dem::CylinderWall{0.0, 0.0, g.radius_m, transition_z, top_z},
                   s.silo.wall_material, std::nullopt});
  if (g.hopper)
    walls.push_back(
        {"hopper",
         dem::ConeWall{g.hopper->outlet_x_m, g.hopper->outlet_y_m, g.hopper->outlet_radius_m,
                       g.floor_z_m, 0.0, 0.0, g.radius_m, transition_z},
         s.silo.wall_material, std::nullopt});
  dem::FloorWall floor;
  floor.z = g.floor_z_m;
  for (const auto& gate : g.gates) {
    dem::FloorHole hole;
    hole.name = gate.name;
    if (gate.shape == "circle") {
      hole.circle = true;
      hole.center_x = gate.center_x_m;
      hole.center_y = gate.center_y_m;
      hole.radius = gate.radius_m;
    } else {
      hole.polygon = gate_outline(gate);
    }
    floor.holes.push_back(hole);
  }
  walls.push_back({"floor", floor, s.silo.wall_material, std::nullopt});
  return walls;
}

double phase_eta_s(double wall_s, double simulated_s, double phase_time, double limit) {
  if (wall_s <= 0 || simulated_s <= 0 || limit <= phase_time) return -1.0;
  return wall_s / simulated_s * (limit - phase_time);
}

namespace {

double bed_top(const dem::Engine& e) {
  const auto& ps = e.particles();
  double top = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    top = std::max(top, ps.position[i].z() + ps.radius[i]);
  return top;
}

// Bulk porosity under the bed's mean height. The top is taken per column of width about one
// grain diameter (a column holds a grain centre), coarse but enough for a summary line; the
// surface stage measures the bed properly.
double bed_porosity(const dem::Engine& e, const io::SiloGeometry& g) {
  const double R = g.radius_m;
  const auto& ps = e.particles();
  double rmax = 0.0, solid = 0.0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    rmax = std::max(rmax, ps.radius[i]);
    solid += 4.0 / 3.0 * std::numbers::pi * std::pow(ps.radius[i], 3);
  }
  if (ps.size() == 0) return 0.0;
  const int n = std::max(1, static_cast<int>(R / rmax));
  std::vector<double> top(static_cast<std::size_t>(n * n), -1.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto& p = ps.position[i];
    const int ix = std::clamp(static_cast<int>((p.x() + R) / (2 * R) * n), 0, n - 1);
    const int iy = std::clamp(static_cast<int>((p.y() + R) / (2 * R) * n), 0, n - 1);
    auto& t = top[static_cast<std::size_t>(iy * n + ix)];
    t = std::max(t, p.z() + ps.radius[i] - g.floor_z_m);
  }
  double sum = 0.0;
  int count = 0;
  for (double t : top)
    if (t >= 0.0) {
      sum += t;
      ++count;
    }
  // Under the mean top, less what a hopper's cone walls fill below it.
  const double bulk =
      std::numbers::pi * R * R * (count ? sum / count : 0.0) - io::bottom_solid_volume_m3(g);
  return bulk > 0 ? 1.0 - solid / bulk : 0.0;
}

// Grains resting on the rim may overhang the hole; only centres a radius inside it count.
// A grain whose centre is over an opening rests only on other grains: an arch holds it. (Whole
// footprints inside the opening missed the arches of a gate about one grain wide.)
bool material_over_gates(const dem::Engine& e, const io::SiloGeometry& g) {
  const auto& ps = e.particles();
  for (std::size_t i = 0; i < ps.size(); ++i)
    for (const auto& gate : g.gates)
      if (gate_contains(gate, ps.position[i].x(), ps.position[i].y())) return true;
  return false;
}

}  // namespace

namespace {

// One silo run, resumable: the fill makes the engine, then settle() and discharge() advance in
// chunks, and between chunks the engine and the driver state can go to a checkpoint.
class SiloDriver {
 public:
  SiloDriver(const SiloScenario& s, io::SnapshotWriter& w, const SiloRunOptions& o)
      : s_(s),
        writer_(w),
        options_(o),
        rep_(o),
        rng_(s.silo.fill.seed),
        walls_(silo_walls(s, s.silo.geometry.floor_z_m + s.silo.geometry.height_m +
                                 4.0 * s.silo.fill.radius_max_m)),
        last_checkpoint_(Clock::now()) {}

  SiloRunSummary run() {
    if (options_.resume) {
      resume(*options_.resume);
    } else {
      // The fill's engines take the thread count from the scenario: the caller's goes there too.
      const double steps0 = rep_.particle_steps(), wall0 = rep_.wall_time();
      SiloScenario fs = s_;
      if (options_.threads > 0) fs.system.run.threads = options_.threads;
      dem::Engine e = fs.silo.fill.method == FillSpec::Method::kPluviation
                          ? fill_pluviation(fs, walls_, st_.summary, rng_, rep_, &fill_frames_)
                          : fill_radius_expansion(fs, walls_, st_.summary, rng_, rep_);
      st_.summary.fill_wall_s = rep_.wall_time() - wall0;
      st_.summary.fill_particle_steps = rep_.particle_steps() - steps0;
      e_.emplace(std::move(e));
      st_.phase = SiloPhase::kSettle;
      st_.t_settle0 = e_->time_s();
      st_.step_settle0 = e_->step_index();
      st_.opened.assign(s_.silo.geometry.gates.size(), 0);
      if (checkpointing()) checkpoint();
    }
    if (options_.threads > 0) e_->set_threads(options_.threads);
    if (st_.phase == SiloPhase::kSettle) {
      try {
        settle();
      } catch (const io::RuntimeFailure&) {
        // Keep the settling history for the diagnosis, its times counted to the failure.
        for (auto h : st_.settle_history) {
          h.time_s -= e_->time_s();
          writer_.append_history(h);
        }
        writer_.flush();
        throw;
      }
      open_gates_clock();
    }
    discharge();
    return finish();
  }

 private:
  // Fill frames wait in memory for their times (counted from the gates' opening, known once the
  // bed has settled), so no checkpoint is taken before they are in the file: a run killed
  // while settling starts again from the fill.
  bool checkpointing() const {
    return !options_.checkpoint_path.empty() && options_.checkpoint_every_s > 0.0 &&
           fill_frames_.empty();
  }

  void checkpoint() {
    writer_.flush();  // the file then holds exactly what the checkpoint says it holds
    st_.rng = rng_.state();
    st_.wall_time_before_s = rep_.wall_time();
    st_.particle_steps = rep_.particle_steps();
    st_.frames_in_file = writer_.frame_count();
    st_.history_in_file = writer_.history_count();
    io::Checkpoint c;
    c.put("run.scenario_name", s_.name);
    c.put("run.scenario_text", s_.text);
    c.put("run.scenario_hash", io::content_hash(s_.text));
    for (const auto& [key, text] : options_.checkpoint_texts) c.put(key, text);
    save_driver_state(st_, c);
    e_->save_state(c, "engine");
    io::write_checkpoint(options_.checkpoint_path, c);
    last_checkpoint_ = Clock::now();
  }

  void maybe_checkpoint() {
    if (checkpointing() && std::chrono::duration<double>(Clock::now() - last_checkpoint_).count() >=
                               options_.checkpoint_every_s)
      checkpoint();
  }

  void resume(const io::Checkpoint& c) {
    if (c.text("run.scenario_text") != s_.text)
      throw io::InputError(fmt::format(
          "{}: the checkpoint belongs to another scenario: its scenario \"{}\" differs from "
          "\"{}\" given to continue it; run the scenario afresh (without --resume), or resume "
          "with the scenario text the checkpoint holds",
          c.source, c.text("run.scenario_name"), s_.name));
    st_ = load_driver_state(c, s_.silo.geometry.gates.size());
    rng_.set_state(st_.rng);
    rep_.carry_over(st_.wall_time_before_s, st_.particle_steps);
    e_.emplace(dem::Engine::restore(phase_spec(s_, walls_), c, "engine"));
    writer_.truncate(st_.frames_in_file, st_.history_in_file);
  }

  // Settling with gravity and friction, PFC local damping on, until the mechanical ratio falls
  // below the threshold (thesis: 1e-3) or the kinetic energy per grain below its own. With
  // settle.wall_slide, the first time the bed is settled the wall slides up and the bed settles
  // again; the settle clock and its max_time_s cover both.
  void settle() {
    dem::Engine& e = *e_;
    const SettleSpec& sp = s_.silo.settle;
    using Slide = SiloDriverState::Slide;
    e.set_local_damping(sp.local_damping);
    const double chunk = std::max(0.01, 50 * e.time_step_s());
    bool settled = false;
    while (e.time_s() - st_.t_settle0 < sp.max_time_s) {
      if (st_.slide == Slide::kSliding) {
        const auto left = st_.slide_end_step - e.step_index();
        advance_counted(e, std::min(chunk, static_cast<double>(left) * e.time_step_s()), rep_);
        if (e.step_index() >= st_.slide_end_step) end_slide(e);
      } else {
        advance_counted(e, chunk, rep_);
      }
      st_.settle_history.push_back(e.history_sample());
      const double ke_per = e.energy().kinetic_j / std::max<std::size_t>(1, e.particle_count());
      const bool mr_ok = e.mechanical_ratio() <= sp.mechanical_ratio;
      const bool ke_ok =
          sp.kinetic_energy_per_particle_j > 0.0 && ke_per <= sp.kinetic_energy_per_particle_j;
      rep_.maybe(e, SiloPhase::kSettle, e.time_s() - st_.t_settle0, sp.max_time_s, 0.0);
      // Early in the fall the ratio is meaningless (no contacts yet): require some time first.
      if ((mr_ok || ke_ok) && e.time_s() - st_.t_settle0 > 0.2 && st_.slide != Slide::kSliding) {
        if (sp.wall_slide_m > 0.0 && st_.slide == Slide::kNone) {
          begin_slide(e, sp);
        } else {
          settled = true;
          break;
        }
      }
      maybe_checkpoint();
    }
    if (st_.slide == Slide::kSliding) end_slide(e);  // max_time_s ran out mid-slide
    SiloRunSummary& sum = st_.summary;
    sum.settled = settled;
    sum.settle_time_s = e.time_s() - st_.t_settle0;
    sum.settle_steps = e.step_index() - st_.step_settle0;
    sum.settled_mechanical_ratio = e.mechanical_ratio();
    sum.bed_height_m = bed_top(e);
    sum.bed_porosity = bed_porosity(e, s_.silo.geometry);
    sum.initial_mass_kg = e.total_mass_kg();
  }

  // The wall moves up at about wall_slide_speed for a whole number of steps that makes exactly
  // wall_slide (so the slide ends on a step, whatever the chunks and checkpoints).
  void begin_slide(dem::Engine& e, const SettleSpec& sp) {
    const double dt = e.time_step_s();
    const auto steps = std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::ceil(sp.wall_slide_m / (sp.wall_slide_speed_m_s * dt))));
    e.set_wall_velocity(e.wall("wall"),
                        dem::Vec3(0.0, 0.0, sp.wall_slide_m / (static_cast<double>(steps) * dt)));
    st_.slide = SiloDriverState::Slide::kSliding;
    st_.slide_end_step = e.step_index() + steps;
  }

  void end_slide(dem::Engine& e) {
    e.set_wall_velocity(e.wall("wall"), dem::Vec3::Zero());
    st_.slide = SiloDriverState::Slide::kDone;
  }

  // The gates' clock starts: settling samples go out on it (negative times), frame 0 is the bed.
  void open_gates_clock() {
    dem::Engine& e = *e_;
    e.set_local_damping(0.0);
    st_.phase = SiloPhase::kDischarge;
    st_.t_open = e.time_s();
    for (auto h : st_.settle_history) {
      h.time_s -= st_.t_open;
      writer_.append_history(h);
    }
    st_.settle_history.clear();
    for (auto& fr : fill_frames_) {
      fr.time_s -= st_.t_open;
      writer_.write_frame(fr);
      ++st_.summary.frames;
    }
    fill_frames_.clear();
    st_.removed0 = e.removed_mass_kg();
    const DischargeSpec& ds = s_.silo.discharge;
    st_.next_every = ds.snapshot_every_s > 0 ? ds.snapshot_every_s : 1e300;
    frame(0.0);
  }

  double discharged() const { return e_->removed_mass_kg() - st_.removed0; }

  void frame(double t) {
    io::Frame fr = e_->frame();
    if (wall_contacts_) fr.wall_contacts = *wall_contacts_;
    fr.time_s = t;
    fr.stage = io::kStageDischarge;
    fr.discharged_mass_kg = discharged();
    writer_.write_frame(fr);
    ++st_.summary.frames;
    st_.last_frame_t = t;
  }

  // Dynamics without local damping; gates open at their times; grains that fall below the floor
  // leave the silo. Snapshots by time, by interval and by discharged fraction.
  void discharge() {
    dem::Engine& e = *e_;
    const auto& g = s_.silo.geometry;
    const DischargeSpec& ds = s_.silo.discharge;
    SiloRunSummary& sum = st_.summary;
    const double exit_z = g.floor_z_m - 4.0 * s_.silo.fill.radius_max_m;
    const double sample_dt = std::max(0.01, 10 * e.time_step_s());
    end_ = DischargeEnd::kMaxTime;
    while (st_.t < ds.max_time_s) {
      for (std::size_t k = 0; k < g.gates.size(); ++k)
        if (!st_.opened[k] && st_.t >= g.gates[k].open_time_s) {
          e.set_hole_open(e.wall("floor"), g.gates[k].name, true);
          st_.opened[k] = 1;
        }
      const double before = discharged();
      advance_counted(e, sample_dt, rep_);
      const double t = st_.t = e.time_s() - st_.t_open;
      // Removing grains rebuilds the lists, which clears the contact forces until the next
      // step: a frame taken before then records the wall contacts of the last force evaluation
      // (the grains removed, 4 r_max below the floor, touch no wall).
      io::WallContacts contacts = e.wall_contacts();
      if (e.remove_particles_below(exit_z) > 0)
        wall_contacts_ = std::move(contacts);
      else
        wall_contacts_.reset();
      const double out = discharged();
      if (out > before) st_.last_exit_t = t;
      const double fraction = sum.initial_mass_kg > 0 ? out / sum.initial_mass_kg : 0.0;
      // Flow rate from the middle of the discharge (20 % to 60 % gone), where Beverloo applies.
      if (st_.t20 < 0 && fraction >= 0.2) st_.t20 = t;
      if (st_.t60 < 0 && fraction >= 0.6) st_.t60 = t;
      io::HistorySample h = e.history_sample();
      h.time_s = t;
      h.mass_inside_kg = e.total_mass_kg();
      writer_.append_history(h);
      bool snap = false;
      while (st_.next_time < ds.snapshot_times_s.size() &&
             t >= ds.snapshot_times_s[st_.next_time]) {
        ++st_.next_time;
        snap = true;
      }
      while (st_.next_fraction < ds.snapshot_mass_fractions.size() &&
             fraction >= ds.snapshot_mass_fractions[st_.next_fraction]) {
        ++st_.next_fraction;
        snap = true;
      }
      if (t >= st_.next_every) {
        snap = true;
        while (st_.next_every <= t) st_.next_every += ds.snapshot_every_s;
      }
      if (snap) frame(t);
      rep_.maybe(e, SiloPhase::kDischarge, t, ds.max_time_s, fraction);
      if (e.particle_count() == 0) {
        end_ = DischargeEnd::kEmptied;
        break;
      }
      if (fraction >= ds.stop_mass_fraction) {
        end_ = DischargeEnd::kStopFraction;
        break;
      }
      const bool all_open =
          std::all_of(st_.opened.begin(), st_.opened.end(), [](char b) { return b != 0; });
      if (all_open && t - st_.last_exit_t >= ds.jam_time_s) {
        end_ = material_over_gates(e, g) ? DischargeEnd::kJammed : DischargeEnd::kStalled;
        break;
      }
      maybe_checkpoint();
    }
  }

  SiloRunSummary finish() {
    dem::Engine& e = *e_;
    SiloRunSummary sum = st_.summary;
    const double t = st_.t;
    // The last state is a frame, once: the step that ended the discharge may have written it.
    if (st_.summary.frames == 0 || (e.time_s() - st_.t_open > 0 && t != st_.last_frame_t)) frame(t);
    sum.frames = st_.summary.frames;
    writer_.flush();
    sum.end = end_;
    sum.discharge_time_s = t;
    sum.discharged_mass_kg = discharged();
    if (st_.t20 >= 0 && st_.t60 > st_.t20)
      sum.mean_flow_rate_kg_s = 0.4 * sum.initial_mass_kg / (st_.t60 - st_.t20);
    else if (t > 0)
      sum.mean_flow_rate_kg_s = sum.discharged_mass_kg / t;
    sum.total_steps = e.step_index();
    sum.wall_time_s = rep_.wall_time();
    const DischargeSpec& ds = s_.silo.discharge;
    rep_.maybe(e, SiloPhase::kDone, t, ds.max_time_s,
               sum.initial_mass_kg > 0 ? sum.discharged_mass_kg / sum.initial_mass_kg : 0, true);
    const double left = sum.initial_mass_kg - sum.discharged_mass_kg;
    sum.message = fmt::format(
        "{}: {} after {:.3g} s; {:.4g} kg of {:.4g} kg discharged, {:.4g} kg left{}", s_.name,
        to_string(sum.end), t, sum.discharged_mass_kg, sum.initial_mass_kg, left,
        sum.end == DischargeEnd::kJammed ? " above the gate (arching: widen the gate)" : "");
    return sum;
  }

  const SiloScenario& s_;
  io::SnapshotWriter& writer_;
  std::optional<io::WallContacts> wall_contacts_;  // set while a removal left the forces cleared
  const SiloRunOptions& options_;
  Reporter rep_;
  Rng rng_;
  std::vector<dem::WallSpec> walls_;
  std::optional<dem::Engine> e_;
  std::vector<io::Frame> fill_frames_;  // stage "fill", on the engine's clock until written
  SiloDriverState st_;
  DischargeEnd end_ = DischargeEnd::kMaxTime;
  Clock::time_point last_checkpoint_;
};

}  // namespace

SiloRunSummary run_silo(const SiloScenario& s, io::SnapshotWriter& writer,
                        const SiloRunOptions& options) {
  return SiloDriver(s, writer, options).run();
}

}  // namespace silosense::scenario
