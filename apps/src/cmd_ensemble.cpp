// silosense ensemble expand|run|plan ENSEMBLE.toml -o DIR: an ensemble's member scenarios, their
// runs as child processes (simulate, then volume) with progress, resume and DIR/ensemble.json,
// or a Snakemake workflow that runs them; `ensemble collect DIR` gathers what the workflow ran.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>

#include "command.h"
#include "embedded_scenarios.h"
#include "number_options.h"
#include "run_settings_options.h"
#include "silosense/dem/engine.h"
#include "silosense/ensemble/collect.h"
#include "silosense/ensemble/expand.h"
#include "silosense/ensemble/runner.h"
#include "silosense/ensemble/workflow.h"
#include "silosense/io/errors.h"
#include "silosense/optimize/run_settings.h"
#include "silosense/optimize/validation.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::app {
namespace {
namespace fs = std::filesystem;

struct EnsembleArgs {
  std::string file;
  std::string output;
  int jobs = 0;
  double checkpoint_every_s = 0.0;  // 0: the ensemble file's run.checkpoint_every_s
  double progress_every_s = 30.0;
  bool dry_run = false;
  // plan
  std::string sensors = "1-4";
  std::string validate = "auto";
  int optimize_threads = 2;
  int simulate_runtime_min = 240;
};

struct CollectArgs {
  std::string directory;
  std::string list;
};

io::Ensemble expand_into(const EnsembleArgs& a, ensemble::EnsembleSpec& spec,
                         std::vector<std::string>* texts = nullptr) {
  std::vector<ensemble::Preset> presets;
  for (const auto& p : embedded_scenarios())
    if (std::string(p.name).find('/') == std::string::npos) presets.push_back({p.name, p.text});
  spec = ensemble::read_ensemble_spec(a.file, presets);
  const ensemble::Expansion x = ensemble::expand(spec);
  for (const auto& w : x.warnings) fmt::print(stderr, "warning: {}: {}\n", a.file, w);
  io::Ensemble e = ensemble::write_expansion(x, a.output);
  if (texts) *texts = x.scenario_texts;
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

// The simulate job's memory: the engine's estimate per grain (dem::kBytesPerParticle) over the
// member's grain count (fill.particles, or the fill height's volume at fill.porosity over the mean
// grain volume), plus 100 MB for the process' own (libraries, HDF5 buffers); a 400-grain member
// peaks at 19 MB resident, so the margin is wide on small members.
int member_memory_mb(const std::string& text, const std::string& path) {
  constexpr double kProcessMb = 100.0;
  const scenario::SiloScenario sc = scenario::parse_silo_scenario(text, path);
  const auto& f = sc.silo.fill;
  double grains = static_cast<double>(f.particles);
  if (grains <= 0.0) {
    const double r = sc.silo.geometry.radius_m, lo = f.radius_min_m, hi = f.radius_max_m;
    const double mean_r3 =
        hi > lo ? (std::pow(hi, 4) - std::pow(lo, 4)) / (4.0 * (hi - lo)) : std::pow(hi, 3);
    const double grain_m3 = 4.0 / 3.0 * std::numbers::pi * mean_r3;
    grains = grain_m3 > 0.0 ? std::numbers::pi * r * r * f.height_m * (1.0 - f.porosity) / grain_m3
                            : 0.0;
  }
  return static_cast<int>(std::ceil(kProcessMb + grains * dem::kBytesPerParticle / 1e6));
}

std::string command_line_of(const EnsembleArgs& a) {
  std::string out = fmt::format("silosense ensemble plan {} -o {}", a.file, a.output);
  if (a.checkpoint_every_s > 0.0)
    out += fmt::format(" --checkpoint-every {}", a.checkpoint_every_s);
  if (a.sensors != "1-4") out += " --sensors " + a.sensors;
  if (a.validate != "auto") out += " --validate " + a.validate;
  if (a.optimize_threads != 2) out += fmt::format(" --optimize-threads {}", a.optimize_threads);
  if (a.simulate_runtime_min != 240)
    out += fmt::format(" --simulate-runtime {}", a.simulate_runtime_min);
  return out;
}

int run_plan(const EnsembleArgs& a) {
  // The optimize settings are checked before anything is written: a workflow that would fail
  // after every member has run is an input error now.
  optimize::parse_sensor_range(a.sensors);
  ensemble::EnsembleSpec spec;
  std::vector<std::string> texts;
  const fs::path dir(a.output);
  if (fs::exists(dir) && !fs::is_directory(dir))
    throw io::InputError(fmt::format(
        "-o {}: is a file, not a directory; give -o a new or an ensemble directory", a.output));
  // Only names and axis values: resolve_schemes() reads nothing else.
  {
    std::vector<ensemble::Preset> presets;
    for (const auto& p : embedded_scenarios())
      if (std::string(p.name).find('/') == std::string::npos) presets.push_back({p.name, p.text});
    const ensemble::Expansion x = ensemble::expand(ensemble::read_ensemble_spec(a.file, presets));
    optimize::MemberSet set;
    set.axes = x.ensemble.axes;
    for (const auto& m : x.ensemble.members) {
      optimize::Member member;
      member.name = m.name;
      member.parameters = m.parameters;
      set.members.push_back(member);
    }
    try {
      optimize::resolve_schemes(a.validate, set);
    } catch (const io::InputError& err) {
      throw io::InputError(
          fmt::format("{}: {} (the workflow's optimize would refuse it after "
                      "every member has run; fix --validate)",
                      a.file, err.what()));
    }
  }
  io::Ensemble e = expand_into(a, spec, &texts);
  ensemble::WorkflowOptions o;
  o.program = fs::read_symlink("/proc/self/exe").string();
  o.checkpoint_every_s =
      a.checkpoint_every_s > 0.0 ? a.checkpoint_every_s : spec.run.checkpoint_every_s;
  o.sensors = a.sensors;
  o.validate = a.validate;
  o.optimize_threads = a.optimize_threads;
  o.simulate_runtime_min = a.simulate_runtime_min;
  o.planned_by = command_line_of(a);
  o.directory = a.output;
  for (std::size_t i = 0; i < texts.size(); ++i)
    o.member_mem_mb.push_back(member_memory_mb(texts[i], e.path_of(e.members[i].scenario)));
  const auto written = ensemble::write_workflow(e, o, a.output);
  const std::string snakefile = (dir / "Snakefile").string();
  fmt::print("workflow: {} ({} file{} written){}\n", snakefile, written.size(),
             written.size() == 1 ? "" : "s", written.empty() ? ", unchanged" : "");
  fmt::print("run it:   cd {} && snakemake -j 2 --keep-going\n", a.output);
  fmt::print("Slurm:    cd {} && snakemake --profile slurm\n", a.output);
  return kExitOk;
}

int run_collect(const CollectArgs& a) {
  if (!io::is_ensemble_path(a.directory))
    throw io::InputError(
        fmt::format("{}: holds no {}; give the directory `silosense ensemble plan` wrote",
                    a.directory, io::kEnsembleFileName));
  io::Ensemble e = io::read_ensemble_file(a.directory);
  const ensemble::CollectSummary s = ensemble::collect_members(e);
  std::string list;
  for (const auto& m : e.members)
    list += fmt::format("{} {}\n", m.name, io::member_status_name(m.status));
  for (const auto& why : s.missing) fmt::print(stderr, "warning: missing member {}\n", why);
  fmt::print(stderr, "ensemble {}: {}/{} members finished{}\n", e.name, s.done, s.members,
             s.missing.empty() ? "" : "; collect, optimize and report use those that finished");
  if (!a.list.empty()) {
    const std::string part = a.list + ".part";
    {
      std::ofstream os(part, std::ios::binary | std::ios::trunc);
      os << list;
      os.close();
      if (!os) throw io::RuntimeFailure(fmt::format("{}: cannot write the member list", a.list));
    }
    fs::rename(part, a.list);
  } else {
    fmt::print("{}", list);
  }
  if (s.done == 0) {
    fmt::print(stderr, "failure: {}: no member has finished; their logs say why\n", a.directory);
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

  auto plan_args = std::make_shared<EnsembleArgs>();
  auto* plan = cmd->add_subcommand(
      "plan",
      "Expand, and write a Snakemake workflow (DIR/Snakefile, DIR/workflow.yaml, a Slurm "
      "profile DIR/slurm/) whose rules run each member as `ensemble run` does, then optimize, "
      "evaluate and report (docs/scale-out.md)");
  add_common(*plan, *plan_args);
  plan->add_option("--checkpoint-every", plan_args->checkpoint_every_s,
                   "wall-clock seconds between a member's checkpoints (default: the ensemble "
                   "file's run.checkpoint_every_s, 30)")
      ->check(number_in(kWallClockRule));
  plan->add_option("--sensors", plan_args->sensors, "optimize --sensors: count or range, e.g. 1-4")
      ->check(sensor_count_limit())
      ->capture_default_str();
  plan->add_option("--validate", plan_args->validate,
                   "optimize --validate: auto, none, member, or ensemble axes to hold out")
      ->capture_default_str();
  plan->add_option("--optimize-threads", plan_args->optimize_threads,
                   "threads of the optimize job (its searches at once)")
      ->check(integer_in(1, kMaxThreads))
      ->capture_default_str();
  plan->add_option("--simulate-runtime", plan_args->simulate_runtime_min,
                   "minutes a member's simulate job may run on a cluster before it is stopped "
                   "(it resumes from its checkpoint when the workflow runs again)")
      ->check(integer_in(1, 60 * 24 * 365))
      ->capture_default_str();
  plan->callback([&action, plan_args] { action = [plan_args] { return run_plan(*plan_args); }; });

  auto collect_args = std::make_shared<CollectArgs>();
  auto* collect = cmd->add_subcommand(
      "collect",
      "Mark in DIR/ensemble.json the members whose run and surface files are there (done) and "
      "the others (failed with their log's last error, or pending), for optimize and report "
      "after a workflow engine ran them");
  collect->add_option("directory", collect_args->directory, "ensemble directory")->required();
  collect->add_option("-o,--output", collect_args->list,
                      "write 'NAME STATUS' per member here (default: stdout)");
  collect->callback(
      [&action, collect_args] { action = [collect_args] { return run_collect(*collect_args); }; });
}

}  // namespace silosense::app
