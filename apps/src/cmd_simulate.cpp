// silosense simulate SCENARIO.toml -o RUN.h5: a silo scenario (fill, settle, discharge) or a
// generic DEM scenario (explicit particles and walls), written as a snapshot file.
#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <optional>

#include "command.h"
#include "progress.h"
#include "run_settings_options.h"
#include "silosense/io/atomic_file.h"
#include "silosense/io/checkpoint_file.h"
#include "silosense/io/run_output.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/toml_reader.h"
#include "silosense/io/version.h"
#include "silosense/scenario/silo_run.h"
#include "simulate_generic.h"
#include "simulate_output.h"
#include "simulate_triaxial.h"

namespace silosense::app {

namespace {
namespace fs = std::filesystem;

struct SimulateArgs {
  std::string scenario;
  std::string output;
  int threads = 0;
  bool quiet = false;
  double checkpoint_every_s = 0.0;
  std::string checkpoint;
  std::string resume;
  bool allow_other_version = false;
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

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  const auto pa = fs::absolute(a, ec).lexically_normal(),
             pb = fs::absolute(b, ec).lexically_normal();
  return pa == pb || (fs::exists(pa, ec) && fs::exists(pb, ec) && fs::equivalent(pa, pb, ec));
}

// Another silosense version may step differently, so its checkpoint would not continue into the
// run an uninterrupted one gives: refused unless --allow-other-version, then only a warning.
void check_writer_version(const io::Checkpoint& c, bool allow) {
  const std::string me = io::version_string();
  if (c.tool_version == me) return;
  const std::string other = c.tool_version.empty() ? "an unrecorded silosense" : c.tool_version;
  if (allow) {
    fmt::print(stderr,
               "warning: {}: written by {}, continued by {} (--allow-other-version); the result "
               "may differ from an uninterrupted run\n",
               c.source, other, me);
    return;
  }
  throw io::InputError(fmt::format(
      "{}: stale checkpoint: written by {}, but this is {}; a run continued by another version "
      "need not equal an uninterrupted run. Resume with {}, run the scenario afresh (without "
      "--resume), or pass --allow-other-version to continue anyway",
      c.source, other, me, other));
}

// The run file is checked against the whole checkpoint before anything is written to it: it must
// exist, hold a run of the checkpoint's scenario (hash and text) and at least the frames and
// history the checkpoint counted.
void check_run_file(const io::Checkpoint& c, const std::string& run, const std::string& output) {
  if (!fs::is_regular_file(run))
    throw io::InputError(fmt::format(
        "{}: its run file {} is missing ({}); there is nothing to resume: run the scenario afresh "
        "(without --resume)",
        c.source, run,
        fs::exists(output)
            ? fmt::format("the run may have finished into {}, or it was moved", output)
            : std::string("it was moved or removed")));
  const io::SnapshotReader existing(run);
  const std::string& name = c.text("run.scenario_name");
  const std::string& other = existing.info().scenario_name;
  if (io::content_hash(existing.info().scenario_text) != c.text("run.scenario_hash") ||
      existing.info().scenario_text != c.text("run.scenario_text"))
    throw io::InputError(fmt::format(
        "{}: stale checkpoint: it belongs to scenario \"{}\" (hash {}), but {} holds a run of {} "
        "(hash {}); the scenario differs, so it is not the run file this checkpoint belongs to (or "
        "it was replaced). Run the scenario afresh (without --resume)",
        c.source, name, c.text("run.scenario_hash"), run,
        other == name ? "another text of that scenario" : fmt::format("scenario \"{}\"", other),
        io::content_hash(existing.info().scenario_text)));
  if (io::content_hash(c.text("run.scenario_text")) != c.text("run.scenario_hash"))
    throw io::InputError(fmt::format(
        "{}: its scenario text does not match its scenario hash: the file is damaged; resume "
        "from an earlier checkpoint or run afresh (without --resume)",
        c.source));
  const auto frames = c.integer("silo.run_file.frames"),
             history = c.integer("silo.run_file.history");
  const auto has_frames = static_cast<std::int64_t>(existing.frame_count());
  const auto has_history = static_cast<std::int64_t>(existing.history().size());
  if (has_frames < frames || has_history < history)
    throw io::InputError(fmt::format(
        "{}: stale checkpoint: {} holds {} frames and {} history rows, fewer than the {} and {} "
        "the checkpoint counted; it is not the run file this checkpoint belongs to (or it was "
        "replaced). Run the scenario afresh (without --resume)",
        c.source, run, has_frames, has_history, frames, history));
}

// What a resume continues: the checkpoint, validated whole, and the files it names (stored
// relative to the checkpoint's folder).
struct Resume {
  io::Checkpoint checkpoint;
  std::string run_file;  // the temporary run file to continue
  std::string output;    // where it goes when finished
};

Resume open_resume(SimulateArgs& a) {
  Resume r{io::read_checkpoint(a.resume), {}, {}};
  const io::Checkpoint& c = r.checkpoint;
  check_writer_version(c, a.allow_other_version);
  r.output = io::resolve_beside(a.resume, c.text("cli.output"));
  r.run_file = io::resolve_beside(a.resume, c.text("cli.run_file"));
  if (!a.output.empty() && !same_file(a.output, r.output))
    throw io::InputError(fmt::format(
        "-o {}: {} continues the run for {} (its run file {}), not this file; drop -o, or run "
        "the scenario afresh (without --resume) to write {}",
        a.output, a.resume, r.output, r.run_file, a.output));
  a.output = r.output;
  if (a.checkpoint_every_s <= 0.0) {
    const std::string& every = c.text("cli.checkpoint_every_s");
    a.checkpoint_every_s = std::strtod(every.c_str(), nullptr);
    if (!(a.checkpoint_every_s > 0.0))
      throw io::InputError(
          fmt::format("{}: checkpoint period \"{}\" is not a positive number; "
                      "give --checkpoint-every SECONDS",
                      a.resume, every));
  }
  a.checkpoint = a.resume;
  return r;
}

// Outputs and checkpoint never name an input, nor each other.
void refuse_overlaps(const SimulateArgs& a, const std::string& part) {
  io::refuse_output_over_input(a.output, "-o", {a.scenario, a.resume, a.checkpoint});
  io::refuse_output_over_input(
      a.checkpoint, "--checkpoint",
      {a.scenario, part, io::xdmf_path_for(a.output), io::xdmf_path_for(part)});
}

std::string describe(const SimulateArgs& a) {
  return a.resume.empty() ? fmt::format("silosense simulate {} -o {}", a.scenario, a.output)
                          : fmt::format("silosense simulate --resume {}", a.resume);
}

int run_silo_simulate(SimulateArgs& a, const std::string& text, const std::string& path,
                      std::optional<Resume> resume) {
  const auto scenario = scenario::parse_silo_scenario(text, path);
  const std::string part = resume ? resume->run_file : io::part_path_for(a.output);
  if (!resume && a.checkpoint.empty() && a.checkpoint_every_s > 0.0)
    a.checkpoint = a.output + ".ckpt";
  refuse_overlaps(a, part);
  const io::OutputLock lock(a.output, "-o", describe(a));
  if (resume)
    check_run_file(resume->checkpoint, part, a.output);
  else  // an older run's checkpoints: this run starts their run file afresh
    for (const auto& old : {a.checkpoint, a.output + ".ckpt"})
      if (!old.empty()) remove_checkpoint(old);
  for (const auto& w : scenario.silo.warnings) fmt::print(stderr, "warning: {}: {}\n", path, w);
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
        {"cli.scenario_path", fs::absolute(path).lexically_normal().string()},
        {"cli.output", io::relative_to_checkpoint(a.checkpoint, a.output)},
        {"cli.run_file", io::relative_to_checkpoint(a.checkpoint, part)},
        {"cli.checkpoint_every_s", fmt::format("{}", a.checkpoint_every_s)}};
  }
  if (resume) options.resume = &resume->checkpoint;
  scenario::SiloRunSummary summary;
  {
    std::optional<io::SnapshotWriter> writer;
    try {
      writer.emplace(
          part, scenario::silo_run_info(scenario),
          resume ? io::SnapshotWriter::Mode::kAppend : io::SnapshotWriter::Mode::kCreate);
      summary = scenario::run_silo(scenario, *writer, options);
      writer.reset();
    } catch (const io::InputError&) {
      writer.reset();
      if (!resume) io::remove_run_file(part);
      throw;
    } catch (const std::exception& e) {
      writer.reset();
      fail_run(e.what(), part, a.output, options.checkpoint_path);
    }
  }
  io::publish_run_file(part, a.output);
  // The run is complete: its checkpoint would only resume a finished run.
  if (!options.checkpoint_path.empty()) remove_checkpoint(options.checkpoint_path);
  fmt::print("{}\n", summary.message);
  // The fill's rate only when this process ran it (a resumed run's fill is in its checkpoint).
  const std::string fill_rate =
      summary.fill_wall_s > 0.0
          ? fmt::format(", {:.3g} particle-steps/s over {:.1f} s",
                        summary.fill_particle_steps / summary.fill_wall_s, summary.fill_wall_s)
          : "";
  fmt::print(
      "fill: {} grains (radius scale {:.3f}{}), settled {} after {:.3g} s ({} steps, "
      "mechanical ratio {:.2e}); bed height {:.3f} m, porosity {:.3f}\n",
      summary.particles_generated, summary.radius_scale, fill_rate,
      summary.settled ? "yes" : "NO (settle.max_time_s reached)", summary.settle_time_s,
      summary.settle_steps, summary.settled_mechanical_ratio, summary.bed_height_m,
      summary.bed_porosity);
  fmt::print("discharge: {:.3g} kg/s mean flow, {} frames, {} steps in {:.1f} s wall time -> {}\n",
             summary.mean_flow_rate_kg_s, summary.frames, summary.total_steps, summary.wall_time_s,
             a.output);
  return kExitOk;
}

int run_simulate(SimulateArgs a) {
  check_args(a);
  if (!a.resume.empty()) {
    Resume r = open_resume(a);
    const std::string text = r.checkpoint.text("run.scenario_text");
    const std::string path = r.checkpoint.text("cli.scenario_path");
    return run_silo_simulate(a, text, path, std::move(r));
  }
  io::refuse_output_over_input(a.output, "-o", {a.scenario, a.checkpoint});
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
  return run_silo_simulate(a, doc.text, doc.path, std::nullopt);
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
                  "snapshot file to write (RUN.h5), built as RUN.h5.part and renamed when the "
                  "run has finished; with --resume, the checkpoint's (may be given, must match)");
  cmd->add_option("--checkpoint-every", args->checkpoint_every_s,
                  "write the whole run state every SECONDS of wall-clock time (silo scenarios), "
                  "atomically, to --checkpoint (default RUN.h5.ckpt); removed when the run ends")
      ->check(number_in(kWallClockRule));
  cmd->add_option("--checkpoint", args->checkpoint, "checkpoint file (default RUN.h5.ckpt)");
  cmd->add_option("--resume", args->resume,
                  "continue the run a checkpoint holds (after a crash or a kill); frames and "
                  "history continue in its run file, and the result equals an uninterrupted run")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--allow-other-version", args->allow_other_version,
                "with --resume: continue a checkpoint another silosense version wrote (refused "
                "otherwise; the result may then differ from an uninterrupted run)");
  add_dem_threads_option(*cmd, args->threads);
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cmd->callback([&action, args] { action = [args] { return run_simulate(*args); }; });
}

}  // namespace silosense::app
