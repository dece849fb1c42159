// silosense ensemble expand|run ENSEMBLE.toml -o DIR: an ensemble's member scenarios, and their
// runs as child processes (simulate, then volume) with progress, resume and DIR/ensemble.json.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.h"
#include "embedded_scenarios.h"
#include "number_options.h"
#include "silosense/ensemble/expand.h"
#include "silosense/ensemble/runner.h"
#include "silosense/io/errors.h"

namespace silosense::app {
namespace {

struct EnsembleArgs {
  std::string file;
  std::string output;
  int jobs = 0;
  double checkpoint_every_s = 0.0;  // 0: the ensemble file's run.checkpoint_every_s
  double progress_every_s = 30.0;
  bool dry_run = false;
};

io::Ensemble expand_into(const EnsembleArgs& a, ensemble::EnsembleSpec& spec) {
  std::vector<ensemble::Preset> presets;
  for (const auto& p : embedded_scenarios())
    if (std::string(p.name).find('/') == std::string::npos) presets.push_back({p.name, p.text});
  spec = ensemble::read_ensemble_spec(a.file, presets);
  const ensemble::Expansion x = ensemble::expand(spec);
  for (const auto& w : x.warnings) fmt::print(stderr, "warning: {}: {}\n", a.file, w);
  io::Ensemble e = ensemble::write_expansion(x, a.output);
  std::size_t done = 0;
  for (const auto& m : e.members) done += m.status == io::MemberStatus::kDone;
  fmt::print("ensemble {}: {} members over {} ({} done) -> {}\n", e.name, e.members.size(),
             fmt::format("{}", fmt::join(e.axes, " x ")), done,
             (std::filesystem::path(a.output) / io::kEnsembleFileName).string());
  return e;
}

int run_expand(const EnsembleArgs& a) {
  ensemble::EnsembleSpec spec;
  expand_into(a, spec);
  return kExitOk;
}

int run_run(const EnsembleArgs& a) {
  ensemble::EnsembleSpec spec;
  io::Ensemble e = expand_into(a, spec);
  if (a.dry_run) return kExitOk;
  ensemble::RunnerOptions o;
  o.jobs = a.jobs;
  o.checkpoint_every_s =
      a.checkpoint_every_s > 0.0 ? a.checkpoint_every_s : spec.run.checkpoint_every_s;
  o.progress_every_s = a.progress_every_s;
  const auto s = ensemble::run_members(e, o);
  fmt::print(
      "ensemble {}: {}/{} done ({} skipped as done before, {} resumed), {} failed, in {:.0f} "
      "s wall time -> {}\n",
      e.name, s.done, s.members, s.skipped, s.resumed, s.failed, s.wall_time_s,
      (std::filesystem::path(a.output) / io::kEnsembleFileName).string());
  std::fflush(stdout);
  if (s.interrupted) {
    fmt::print(stderr, "failure: ensemble interrupted; run the same command again to resume\n");
    return kExitFailure;
  }
  if (s.failed > 0) {
    fmt::print(stderr,
               "failure: {} member{} failed; ensemble.json and each member's log.txt say "
               "why\n",
               s.failed, s.failed == 1 ? "" : "s");
    return kExitFailure;
  }
  return kExitOk;
}

void add_common(CLI::App& cmd, EnsembleArgs& a) {
  cmd.add_option("ensemble", a.file, "ensemble TOML file (docs/ensemble.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd.add_option("-o,--output", a.output,
                 "ensemble directory: DIR/ensemble.json and DIR/members/NAME/")
      ->required();
}

}  // namespace

void add_ensemble_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand(
      "ensemble",
      "Ensembles of silo runs: a base scenario and the axes to vary (fill seed, material, gate, "
      "fill method, fill height), expanded to member scenarios and run one member per core");
  cmd->require_subcommand(1);
  auto expand_args = std::make_shared<EnsembleArgs>();
  auto* expand = cmd->add_subcommand(
      "expand", "Write the member scenarios and DIR/ensemble.json without running anything");
  add_common(*expand, *expand_args);
  expand->callback(
      [&action, expand_args] { action = [expand_args] { return run_expand(*expand_args); }; });

  auto run_args = std::make_shared<EnsembleArgs>();
  auto* run = cmd->add_subcommand(
      "run",
      "Expand, then run every member not yet done as `silosense simulate` (one thread, with "
      "checkpoints) and `silosense volume`; a rerun skips finished members and resumes "
      "interrupted ones");
  add_common(*run, *run_args);
  run->add_option("-j,--jobs", run_args->jobs,
                  "members run at once (default: the number of cores; each member simulates "
                  "on one thread, so its result does not depend on this)")
      ->check(integer_in(1, kMaxThreads));
  run->add_option("--checkpoint-every", run_args->checkpoint_every_s,
                  "wall-clock seconds between a member's checkpoints (default: the ensemble "
                  "file's run.checkpoint_every_s, 30)")
      ->check(number_in(kWallClockRule));
  run->add_option("--progress-every", run_args->progress_every_s,
                  "wall-clock seconds between the 'N/M done, ETA' lines")
      ->check(number_in(kWallClockRule))
      ->capture_default_str();
  run->add_flag("--dry-run", run_args->dry_run, "expand only, as `ensemble expand`");
  run->callback([&action, run_args] { action = [run_args] { return run_run(*run_args); }; });
}

}  // namespace silosense::app
