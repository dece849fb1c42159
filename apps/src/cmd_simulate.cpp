// silosense simulate SCENARIO.toml -o RUN.h5: a silo scenario (fill, settle, discharge) or a
// generic DEM scenario (explicit particles and walls), written as a snapshot file.
#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

#include "command.h"
#include "progress.h"
#include "run_settings_options.h"
#include "silosense/io/checkpoint_file.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/toml_reader.h"
#include "silosense/scenario/silo_run.h"
#include "simulate_generic.h"
#include "simulate_triaxial.h"

namespace silosense::app {

namespace {
struct SimulateArgs {
  std::string scenario;
  std::string output;
  int threads = 0;
  bool quiet = false;
  double checkpoint_every_s = 0.0;
  std::string checkpoint;
  std::string resume;
};

// Checks the argument combinations CLI11 cannot express; throws InputError naming the fix.
void check_args(SimulateArgs& a) {
  if (!a.resume.empty()) {
    if (!a.scenario.empty())
      throw io::InputError(
          "simulate --resume takes the scenario from the checkpoint; drop the "
          "scenario file argument");
    return;
  }
  if (a.scenario.empty() || a.output.empty())
    throw io::InputError("simulate needs a scenario file and -o RUN.h5 (or --resume CHECKPOINT)");
  if (!a.checkpoint.empty() && a.checkpoint_every_s <= 0.0)
    throw io::InputError("--checkpoint needs --checkpoint-every SECONDS");
}

// A run file overwritten since the checkpoint (by another scenario, or by a generic run) makes
// the checkpoint stale; say so, naming both files, before the run file is touched.
void check_run_file(const io::Checkpoint& c, const std::string& run) {
  const io::SnapshotReader existing(run);
  if (existing.info().scenario_text == c.text("run.scenario_text")) return;
  const std::string& name = c.text("run.scenario_name");
  const std::string& other = existing.info().scenario_name;
  throw io::InputError(fmt::format(
      "{}: stale checkpoint: it belongs to scenario \"{}\", but {} holds a run of {}; the "
      "scenario differs, so it is not the run file this checkpoint belongs to (or it was "
      "replaced). Run the scenario afresh (without --resume), or give -o the run file the "
      "checkpoint was written with",
      c.source, name, run,
      other == name ? "another text of that scenario" : fmt::format("scenario \"{}\"", other)));
}

int run_simulate(SimulateArgs a) {
  check_args(a);
  std::optional<io::Checkpoint> resume;
  std::string text, path;
  if (!a.resume.empty()) {
    resume = io::read_checkpoint(a.resume);
    text = resume->text("run.scenario_text");
    path = resume->text("cli.scenario_path");
    if (a.output.empty()) a.output = resume->text("cli.output");
    if (a.checkpoint_every_s <= 0.0) {
      const std::string& every = resume->text("cli.checkpoint_every_s");
      a.checkpoint_every_s = std::strtod(every.c_str(), nullptr);
      if (!(a.checkpoint_every_s > 0.0))
        throw io::InputError(
            fmt::format("{}: checkpoint period \"{}\" is not a positive number; "
                        "give --checkpoint-every SECONDS",
                        a.resume, every));
    }
    a.checkpoint = a.resume;
    check_run_file(*resume, a.output);
  } else {
    const auto doc = io::parse_toml_file(a.scenario);
    if (doc.root.contains("triaxial")) return simulate_triaxial(doc, a.output, a.threads, a.quiet);
    if (!doc.root.contains("silo")) {
      if (a.checkpoint_every_s > 0.0)
        throw io::InputError(
            fmt::format("{}: --checkpoint-every applies to silo scenarios (a "
                        "[silo] table); generic scenarios run in one go",
                        a.scenario));
      return simulate_generic(doc, a.output, a.threads, a.quiet);
    }
    text = doc.text;
    path = doc.path;
    if (a.checkpoint.empty() && a.checkpoint_every_s > 0.0) a.checkpoint = a.output + ".ckpt";
  }

  const auto scenario = scenario::parse_silo_scenario(text, path);
  for (const auto& w : scenario.silo.warnings) fmt::print(stderr, "warning: {}: {}\n", path, w);
  io::SnapshotWriter writer(
      a.output, scenario::silo_run_info(scenario),
      resume ? io::SnapshotWriter::Mode::kAppend : io::SnapshotWriter::Mode::kCreate);
  scenario::SiloRunOptions options;
  options.threads = a.threads;
  if (!a.quiet)
    options.progress = [&](const scenario::SiloProgress& p) {
      print_silo_progress(scenario.name, p);
    };
  options.progress_every_s = progress_period_s();
  if (a.checkpoint_every_s > 0.0) {
    options.checkpoint_path = a.checkpoint;
    options.checkpoint_every_s = a.checkpoint_every_s;
    options.checkpoint_texts = {
        {"cli.scenario_path", path},
        {"cli.output", a.output},
        {"cli.checkpoint_every_s", fmt::format("{}", a.checkpoint_every_s)}};
  }
  if (resume) options.resume = &*resume;
  const auto summary = scenario::run_silo(scenario, writer, options);
  // The run is complete: its checkpoint would only resume a finished run.
  if (!options.checkpoint_path.empty()) std::filesystem::remove(options.checkpoint_path);
  fmt::print("{}\n", summary.message);
  fmt::print(
      "fill: {} grains (radius scale {:.3f}), settled {} after {:.3g} s ({} steps, "
      "mechanical ratio {:.2e}); bed height {:.3f} m, porosity {:.3f}\n",
      summary.particles_generated, summary.radius_scale,
      summary.settled ? "yes" : "NO (settle.max_time_s reached)", summary.settle_time_s,
      summary.settle_steps, summary.settled_mechanical_ratio, summary.bed_height_m,
      summary.bed_porosity);
  fmt::print("discharge: {:.3g} kg/s mean flow, {} frames, {} steps in {:.1f} s wall time -> {}\n",
             summary.mean_flow_rate_kg_s, summary.frames, summary.total_steps, summary.wall_time_s,
             a.output);
  return kExitOk;
}
}  // namespace

void add_simulate_command(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Simulate a scenario with the DEM engine and write a snapshot file (HDF5 + XDMF). A "
      "scenario with a [silo] table is filled, settled and discharged; otherwise its explicit "
      "[[particle]] and [[wall]] lists run for run.duration_s. A [triaxial] table runs the "
      "triaxial test and writes RUN.csv, RUN.json and RUN.png.");
  cmd->add_option("scenario", args->scenario, "scenario TOML file (see docs/formats.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output,
                  "snapshot file to write (RUN.h5); with --resume, the checkpoint's run file "
                  "unless given");
  cmd->add_option("--checkpoint-every", args->checkpoint_every_s,
                  "write the whole run state every SECONDS of wall-clock time (silo scenarios), "
                  "atomically, to --checkpoint (default RUN.h5.ckpt); removed when the run ends")
      ->check(number_in(kWallClockRule));
  cmd->add_option("--checkpoint", args->checkpoint, "checkpoint file (default RUN.h5.ckpt)");
  cmd->add_option("--resume", args->resume,
                  "continue the run a checkpoint holds (after a crash or a kill); frames and "
                  "history continue in its run file, and the result equals an uninterrupted run")
      ->check(CLI::ExistingFile);
  add_dem_threads_option(*cmd, args->threads);
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cmd->callback([&action, args] { action = [args] { return run_simulate(*args); }; });
}

}  // namespace silosense::app
