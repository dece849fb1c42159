// silosense export liggghts: a settled bed of a silo run handed to LIGGGHTS for large silos on
// MPI (docs/scale-out.md). The conversion itself is scenario::export_liggghts.
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "command.h"
#include "silo_scenario_file.h"
#include "silosense/io/atomic_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/scenario/liggghts_export.h"

namespace silosense::app {

namespace {

struct ExportArgs {
  std::string scenario;
  std::string output;
  std::string from;
  long long frame = 0;
  double time_s = 0.0;
  double frame_every_s = 0.0;
  double time_step_s = 0.0;
  bool quiet = false;
};

void check_positive(io::Problems& p, const char* option, double v, const char* what) {
  if (!(std::isfinite(v) && v >= 0.0))
    p.add(fmt::format("{} {} must be a positive {} (0: the scenario's)", option, v, what));
}

int run_export(const ExportArgs& a) {
  io::Problems problems;
  check_positive(problems, "--time-s", a.time_s, "simulated time in seconds");
  check_positive(problems, "--frame-every-s", a.frame_every_s, "interval in seconds");
  check_positive(problems, "--time-step-s", a.time_step_s, "time step in seconds");
  if (a.frame < 0) problems.add(fmt::format("--frame {} must be 0 or more", a.frame));
  problems.throw_if_any();
  io::refuse_output_over_input(a.output, "-o", {a.scenario, a.from});
  const auto s = read_silo_scenario(a.scenario, "SCENARIO");

  const io::SnapshotReader run(a.from);
  if (static_cast<std::size_t>(a.frame) >= run.frame_count())
    throw io::InputError(fmt::format(
        "--frame {}: {} holds {} frame(s) (0 to {}); frame 0 of a silo run is its settled bed",
        a.frame, a.from, run.frame_count(), run.frame_count() == 0 ? 0 : run.frame_count() - 1));
  if (const auto& silo = run.info().silo) {
    const auto& g = s.silo.geometry;
    if (std::abs(silo->radius_m - g.radius_m) > 1e-9 * g.radius_m ||
        std::abs(silo->floor_z_m - g.floor_z_m) > 1e-9 * std::max(1.0, g.radius_m))
      throw io::InputError(fmt::format(
          "--from {}: its silo (radius {:g} m, floor z = {:g} m) is not the silo of {} (radius "
          "{:g} m, floor z = {:g} m); export a run of this scenario",
          a.from, silo->radius_m, silo->floor_z_m, a.scenario, g.radius_m, g.floor_z_m));
  }
  const io::Frame bed = run.frame(static_cast<std::size_t>(a.frame));
  scenario::LiggghtsExportOptions options;
  options.run_time_s = a.time_s;
  options.frame_every_s = a.frame_every_s;
  options.time_step_s = a.time_step_s;
  const std::string source = fmt::format("{} frame {}", a.from, a.frame);
  const auto ex = scenario::export_liggghts(s, bed, source, options);
  scenario::write_liggghts_export(ex, a.output);
  if (run.info().scenario_text != s.text)
    fmt::print(stderr,
               "note: {} was made from another text of the scenario than {}; the export uses "
               "{}\n",
               a.from, a.scenario, a.scenario);
  for (const auto& n : ex.notes) fmt::print(stderr, "note: {}\n", n);
  if (!a.quiet) {
    fmt::print(
        "wrote {}: {} grains at t = {:g} s, dt = {:.6g} s, steps {} to {} ({:g} s), a frame "
        "every {} steps\n",
        a.output, ex.grains, bed.time_s, ex.time_step_s, ex.first_step, ex.last_step,
        static_cast<double>(ex.last_step - ex.first_step) * ex.time_step_s, ex.dump_every_steps);
    fmt::print("run:    cd {} && mpirun -np 2 liggghts -in in.silo\n", a.output);
    fmt::print(
        "import: silosense import {}/dump/silo.*.dump --scenario {} --timestep-s {:.12g} "
        "-o RUN.h5\n",
        a.output, a.scenario, ex.time_step_s);
  }
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("export", "Hand a silo run to another engine");
  cmd->require_subcommand(1);
  auto* lig = cmd->add_subcommand(
      "liggghts",
      "A bed of a silo run as a LIGGGHTS-PUBLIC 3.8 discharge: data file, floor and gate meshes "
      "(STL), input deck");
  lig->footer(
      "Writes DIR/data.silo (the grains of --from's frame: positions, velocities, spins; no "
      "contact history), DIR/floor.stl (the floor with the gates cut out), DIR/gateK.stl (a gate "
      "still closed at the frame's time, removed at its open time), DIR/in.silo (contact law "
      "and pair parameters combined as silosense combines them, time step, gravity, walls, "
      "frames every discharge.snapshot_every_s into DIR/dump/). Contact models: " +
      std::string(scenario::kLiggghtsModels) +
      ". Run it with mpirun -np N liggghts -in in.silo in DIR; read the frames back with "
      "silosense import DIR/dump/silo.*.dump --scenario SCENARIO.toml --timestep-s DT.");
  auto args = std::make_shared<ExportArgs>();
  lig->add_option("scenario", args->scenario, "The silo scenario (SCENARIO.toml)")->required();
  lig->add_option("-o,--output", args->output, "Folder to write (created)")->required();
  lig->add_option("--from", args->from, "Run file holding the bed (RUN.h5 of simulate)")
      ->required();
  lig->add_option("--frame", args->frame,
                  "Frame of --from to start from (default 0: the settled "
                  "bed)");
  lig->add_option("--time-s", args->time_s,
                  "Simulated time to run from the frame, s (default: to discharge.max_time_s)");
  lig->add_option("--frame-every-s", args->frame_every_s,
                  "Interval of the dumped frames, s (default: discharge.snapshot_every_s)");
  lig->add_option("--time-step-s", args->time_step_s,
                  "Time step, s (default: the scenario's run.time_step_s or its auto step)");
  lig->add_flag("-q,--quiet", args->quiet, "No summary (notes still shown)");
  lig->callback([&action, args] { action = [args] { return run_export(*args); }; });
}

}  // namespace silosense::app
