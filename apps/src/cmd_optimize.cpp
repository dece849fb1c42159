// silosense optimize: for each sensor count, the layout with the least volume error over a set
// of discharges (whole runs, in the gate's frame), its error on discharges it was not tuned on
// (cross-validated by member), and the gate-oriented rules of thumb judged the same way.
#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "command.h"
#include "run_settings_options.h"
#include "silosense/io/atomic_file.h"
#include "silosense/io/display.h"
#include "silosense/optimize/findings.h"
#include "silosense/optimize/layout_file.h"
#include "silosense/optimize/study.h"

namespace silosense::app {
namespace {

struct OptimizeArgs {
  optimize::RunSettings run;
  SearchArgs search;
  optimize::StudyOptions study;
  std::string frame = "gate";
  std::vector<std::string> extra_train;
  std::string output;
  bool json = false;
  bool per_snapshot = false;
  bool quiet = false;
};

void print_row(const std::string& label, const optimize::ErrorStats& cur,
               const optimize::ErrorStats& cap) {
  fmt::print(
      "  {:<14} mean {:7.3f} %  rms {:7.3f} %  max {:7.3f} %  p95 {:7.3f} %  bias {:+7.3f} %  "
      "(of capacity: max {:6.3f} %)\n",
      label, 100 * cur.mean_abs, 100 * cur.rms, 100 * cur.max_abs, 100 * cur.p95, 100 * cur.bias,
      100 * cap.max_abs);
}

// The robust objective's parts, when it is not the plain nominal error.
void print_robust(const optimize::Evaluation& ev) {
  const optimize::RobustBreakdown& b = ev.robust;
  if (!(b.mount > 0.0 || b.failed_index >= 0 || ev.value != b.nominal)) return;
  fmt::print("  {:<14} robust objective {:.3f} %: nominal {:.3f} %", "", 100 * ev.value,
             100 * b.nominal);
  if (!b.mount_case.empty()) fmt::print(", mount {:.3f} % ({})", 100 * b.mount, b.mount_case);
  if (b.failed_index >= 0)
    fmt::print(", sensor {} lost {:.3f} %", b.failed_index, 100 * b.failed_sensor);
  fmt::print("\n");
}

void write_whole(const std::string& path, const std::string& text) {
  io::write_file_atomically(path, text, "the layout file");
}

int run_optimize(OptimizeArgs& a) {
  for (auto& f : a.extra_train) a.run.train_files.push_back(f);
  if (a.frame != "gate" && a.frame != "absolute")
    throw io::InputError(fmt::format("--frame '{}': expected gate or absolute", a.frame));
  a.study.gate_frame = a.frame == "gate";
  a.study.search = search_options(a.search);
  if (!a.output.empty()) {
    std::vector<std::string> inputs = a.run.train_files;
    inputs.insert(inputs.end(), a.run.test_files.begin(), a.run.test_files.end());
    io::refuse_output_over_input(a.output, "-o", inputs);
    io::refuse_output_over_input(optimize::error_models_path(a.output), "-o (its .errors.json)",
                                 inputs);
  }
  if (!a.quiet) {
    a.study.progress = [](const std::string& line) {
      fmt::print(stderr, "[optimize] {}\n", line);
      std::fflush(stderr);
    };
  }
  const optimize::LayoutStudy study = optimize::run_layout_study(a.run, a.study);
  const std::string json = optimize::layouts_to_json(study.header, study.layouts, a.per_snapshot);
  if (!a.output.empty()) {
    // The error models first: a layouts file never stands beside another run's error models.
    write_whole(optimize::error_models_path(a.output),
                io::json_text(optimize::error_models_json(study.error_models)));
    write_whole(a.output, json);
  }
  if (a.json) {
    fmt::print("{}", json);
    return kExitOk;
  }
  const optimize::Findings f = optimize::summarize(study.header, study.layouts);
  const double radius = study.silo_radius_m;
  const double install = study.header.install_gate_theta_deg;
  fmt::print(
      "Layouts: {} |e| relative to {} volume, estimator {}, sensor {}; theta {}\n", a.run.objective,
      a.run.scale, a.run.estimator, a.run.sensor,
      study.header.frame == "gate"
          ? fmt::format("from the gate direction (install frame: gate at {:.1f} deg)", install)
          : std::string("from +x"));
  fmt::print("{}\n", study.settings_note);
  for (const auto& r : study.layouts) {
    fmt::print("{} ({} sensor{}{})\n", r.layout.name, r.layout.size(),
               r.layout.size() == 1 ? "" : "s", r.feasible ? "" : ", INFEASIBLE");
    for (const auto& s : r.layout.sensors) {
      const double theta = s.shown_theta_rad();
      const optimize::SensorPosition abs{s.r_m, theta + install * std::numbers::pi / 180.0};
      const auto [x, y] = io::tidy_xy(abs.x_m(), abs.y_m());
      fmt::print("    r/R {:.3f}  theta {:+6.1f} deg  (install x {:+.3f} m, y {:+.3f} m)\n",
                 s.r_over_radius(radius), theta * 180.0 / std::numbers::pi, x, y);
    }
    print_row("train", r.train->current, r.train->capacity);
    print_robust(*r.train);
    if (r.test) print_row("test runs", r.test->current, r.test->capacity);
    for (const auto& h : r.held_out) {
      print_row(h.scheme == "all" ? "held out" : "held out/" + h.scheme, h.pooled.current,
                h.pooled.capacity);
      fmt::print("  {:<14} {} {}\n", "", a.run.objective,
                 optimize::percent_with_interval(h.interval));
    }
    fmt::print("  {:<14} {}\n", "quoted as", optimize::headline_text(r));
  }
  fmt::print("\n{}, per sensor count:\n", f.measure);
  fmt::print("  {:>2}  {:<32} {:<44}\n", "k", "optimized",
             "rule of thumb (best; worst orientation)");
  for (const auto& row : f.rows) {
    std::string rule = "-";
    if (row.rule_best) {
      rule =
          fmt::format("{} {}", row.rule_best->layout.name, optimize::headline_text(*row.rule_best));
      if (row.rule_worst != row.rule_best)
        rule += fmt::format("; {} {}", row.rule_worst->layout.name,
                            optimize::headline_text(*row.rule_worst));
    }
    fmt::print("  {:>2}  {:<32} {}\n", row.sensors, optimize::headline_text(*row.optimized), rule);
  }
  fmt::print("\n{}\n", f.headline);
  if (!f.versus_rule.empty()) fmt::print("{}\n", f.versus_rule);
  for (const auto& w : study.warnings) fmt::print("warning: {}\n", w);
  fmt::print("{}\n", f.coverage);
  if (!a.output.empty()) fmt::print("layouts written to {}\n", a.output);
  return kExitOk;
}

}  // namespace

void add_optimize_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("optimize",
                                 "Search sensor count and positions for the least volume error");
  auto args = std::make_shared<OptimizeArgs>();
  cmd->add_option("inputs", args->run.train_files,
                  "Ensemble directories (silosense ensemble run -o DIR), surface or snapshot "
                  "files (.h5) of the training discharges");
  cmd->add_option("--train", args->extra_train, "More training discharges");
  cmd->add_option("--test", args->run.test_files, "Held-out discharges the layouts are judged on");
  cmd->add_option("--validate", args->study.validate,
                  "Cross-validation by member: auto, none, member (leave one out) or ensemble "
                  "axes to hold out in turn, or AXIS=V1/V2 for some values only, e.g. "
                  "material,gate=side/side-90")
      ->capture_default_str();
  cmd->add_option("--frame", args->frame,
                  "gate: each discharge turned so its gate is at theta 0, layouts relative to the "
                  "gate; absolute: as simulated")
      ->capture_default_str();
  cmd->add_option("--jobs", args->study.jobs, "Searches at once (0: the machine's cores)")
      ->check(integer_in(0, kMaxThreads))
      ->capture_default_str();
  cmd->add_option("--bootstrap", args->study.bootstrap_draws,
                  "Bootstrap resamples of the members for the 90 % intervals")
      ->check(integer_in(0, kMaxBootstrapDraws,
                         "each draw re-scores every layout; 1000 already settles a 90 % interval"))
      ->capture_default_str();
  add_run_settings_options(*cmd, args->run,
                           {.mount = true,
                            .robust = true,
                            .seed_help = "Seed of noise, random starts and stochastic searches"});
  add_search_options(*cmd, args->search);
  cmd->add_option("-o,--output", args->output, "Write the layouts (JSON) here");
  cmd->add_flag("--json", args->json, "Print the JSON document instead of the table");
  cmd->add_flag("--per-snapshot", args->per_snapshot, "Include every snapshot's error in the JSON");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress on stderr");
  cmd->callback([&action, args] { action = [args] { return run_optimize(*args); }; });
}

}  // namespace silosense::app
