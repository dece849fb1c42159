// silosense report: the error report of a set of runs (and optionally the optimizer's layouts)
// as a self-contained HTML page, Markdown, and CSV/JSON tables. The work is in report/; this file
// only maps the command line onto ReportOptions.
#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "command.h"
#include "run_settings_options.h"
#include "silosense/optimize/layout_file.h"
#include "silosense/report/report.h"

namespace silosense::app {
namespace {

struct ReportArgs {
  report::ReportOptions options;
  std::string layouts;
  bool quiet = false;
  const CLI::App* cmd = nullptr;
};

int run_report(ReportArgs& a) {
  if (!a.layouts.empty()) {
    a.options.layouts_json = a.layouts;
    // The report judges the layouts as they were optimised: the file's settings and frame.
    if (std::filesystem::exists(a.layouts)) {
      const optimize::LayoutDocument doc = optimize::read_layout_document(a.layouts);
      if (doc.header.settings)
        apply_layout_file_settings(*a.cmd, *doc.header.settings, a.layouts, a.options.settings);
      a.options.gate_frame = doc.header.frame == "gate";
    }
  }
  if (!a.quiet) {
    a.options.progress = [](const std::string& line) {
      fmt::print(stderr, "[report] {}\n", line);
      std::fflush(stderr);
    };
  }
  const report::ReportSummary s = report::write_report(a.options);
  fmt::print("{}\n\nreport: {} ({} scenarios, {} snapshots, {} figures, {} tables, {:.1f} s)\n",
             s.headline, s.index_html, s.scenarios, s.snapshots, s.figures.size(), s.tables.size(),
             s.wall_time_s);
  return kExitOk;
}

}  // namespace

void add_report_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("report", "Error report (HTML, Markdown, CSV/JSON)");
  auto args = std::make_shared<ReportArgs>();
  auto& o = args->options;
  cmd->add_option("inputs", o.inputs,
                  "Ensemble directories, run files (RUN.h5) or surface files (SURFACES.h5), one "
                  "scenario each")
      ->required();
  cmd->add_option("--layouts", args->layouts, "layouts.json written by `silosense optimize`");
  cmd->add_option("--inventory", args->options.inventories,
                  "Inventory JSON (`silosense inventory --json`): a section each");
  cmd->add_option("--flow", args->options.flow_runs,
                  "Run file (RUN.h5) whose flow gets a section (docs/flow.md); repeatable");
  cmd->add_option("-o,--out", o.out_dir, "Output folder (index.html, report.md, tables/, plots/)")
      ->required();
  cmd->add_option("--title", o.title, "Page title")->capture_default_str();
  add_run_settings_options(
      *cmd, o.settings,
      {.scale = false, .gate_angles = false, .seed_help = "Seed of noise and random layouts"});
  cmd->add_option("--random-draws", o.random_draws, "Random layouts per sensor count")
      ->check(integer_in(0, 100000, "each draw is scored on every snapshot"))
      ->capture_default_str();
  cmd->add_option("--maps", o.max_map_snapshots, "Height maps per scenario")
      ->check(integer_in(0, 100, "a figure each"))
      ->capture_default_str();
  cmd->add_option("--sections", o.max_section_snapshots, "Cross-section curves per scenario")
      ->check(integer_in(0, 100, "a curve each"))
      ->capture_default_str();
  cmd->add_option("--beverloo-c", o.beverloo.c, "Beverloo discharge coefficient C")
      ->check(number_in({0.0, 10.0, true, "", "measured C lies near 0.5 to 0.7"}))
      ->capture_default_str();
  cmd->add_option("--beverloo-k", o.beverloo.k, "Beverloo empty-annulus coefficient k")
      ->check(number_in({0.0, 10.0, false, "", "measured k lies near 1 to 3"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "No progress lines");
  args->cmd = cmd;
  cmd->callback([&action, args] { action = [args] { return run_report(*args); }; });
}

}  // namespace silosense::app
