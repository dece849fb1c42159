// silosense simulate SCENARIO.toml -o RUN.h5: a silo scenario (fill, settle, discharge) or a
// generic DEM scenario (explicit particles and walls), written as a snapshot file.
#include <fmt/core.h>

#include <filesystem>

#include "command.h"
#include "progress.h"
#include "silosense/dem/silo_run.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/toml_reader.h"
#include "simulate_generic.h"

namespace silosense::app {

namespace {
struct SimulateArgs {
  std::string scenario;
  std::string output;
  int threads = 0;
  bool quiet = false;
};

int run_simulate(const SimulateArgs& a) {
  const auto doc = io::parse_toml_file(a.scenario);
  if (!doc.root.contains("silo")) return simulate_generic(doc, a.output, a.threads, a.quiet);

  const auto scenario = dem::parse_silo_scenario(doc.text, doc.path);
  for (const auto& w : scenario.silo.warnings) fmt::print(stderr, "warning: {}: {}\n", a.scenario, w);
  io::SnapshotWriter writer(a.output, dem::silo_run_info(scenario));
  dem::SiloRunOptions options;
  options.threads = a.threads;
  if (!a.quiet)
    options.progress = [&](const dem::SiloProgress& p) { print_silo_progress(scenario.name, p); };
  const auto summary = dem::run_silo(scenario, writer, options);
  fmt::print("{}\n", summary.message);
  fmt::print("fill: {} grains (radius scale {:.3f}), settled {} after {:.3g} s ({} steps, "
             "mechanical ratio {:.2e}); bed height {:.3f} m, porosity {:.3f}\n",
             summary.particles_generated, summary.radius_scale,
             summary.settled ? "yes" : "NO (settle.max_time_s reached)", summary.settle_time_s,
             summary.settle_steps, summary.settled_mechanical_ratio, summary.bed_height_m,
             summary.bed_porosity);
  fmt::print("discharge: {:.3g} kg/s mean flow, {} frames, {} steps in {:.1f} s wall time -> {}\n",
             summary.mean_flow_rate_kg_s, summary.frames, summary.total_steps,
             summary.wall_time_s, a.output);
  return kExitOk;
}
}  // namespace

void add_simulate_command(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Simulate a scenario with the DEM engine and write a snapshot file (HDF5 + XDMF). A "
      "scenario with a [silo] table is filled, settled and discharged; otherwise its explicit "
      "[[particle]] and [[wall]] lists run for run.duration_s.");
  cmd->add_option("scenario", args->scenario, "scenario TOML file (see docs/formats.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output, "snapshot file to write (RUN.h5)")->required();
  cmd->add_option("--threads", args->threads, "OpenMP threads (0: the scenario's run.threads)")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cmd->callback([&action, args] { action = [args] { return run_simulate(*args); }; });
}

}  // namespace silosense::app
