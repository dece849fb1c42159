#pragma once
// The error report: from run files (or surface files) and optionally a layouts.json, a folder a
// storage engineer opens in a browser — discharge curves with the Beverloo estimate, height maps
// with the sensor layouts, cross-sections over time, the thesis' tables (estimated vs reference
// volume per snapshot for its 18/3/2/random layouts and for the optimal ones), error against
// sensor count, the spread of random placements, train vs test errors, and a plain-language
// summary. Everything is computed from the inputs; nothing is typed in.
//
//   DIR/index.html   self-contained (figures embedded as data URIs, no external links)
//   DIR/report.md    the same text and tables, figures as plots/*.png
//   DIR/tables/      every table as CSV and JSON;  DIR/plots/  PNG + gnuplot script + data
//   DIR/summary.json the headline numbers
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "silosense/io/errors.h"
#include "silosense/optimize/run_settings.h"
#include "silosense/report/beverloo.h"

namespace silosense::report {

struct ReportOptions {
  // Run files (RUN.h5), surface files (SURFACES.h5) or ensemble directories (every finished
  // member: surfaces from its surface file, history and gates from its run file).
  std::vector<std::string> inputs;
  std::optional<std::string> layouts_json;  // `silosense optimize -o layouts.json`
  // Inventories from plant readings (`silosense inventory --json FILE`), one section each.
  std::vector<std::string> inventories;
  // Run files (RUN.h5) whose flow (docs/flow.md) gets a section each: the velocity section, the
  // mass-flow index with its verdict, the wall stress beside Janssen, the rate beside Beverloo.
  std::vector<std::string> flow_runs;
  std::string out_dir;
  // Each discharge turned so its gate lies at theta = 0, as the optimizer's gate frame; a
  // version 2 layouts.json's own frame decides (cmd_report sets it).
  bool gate_frame = true;
  // Estimator, objective (aggregate, scale), sensor model, noise, seed and frame stride, as the
  // optimizer takes them; its train/test file lists and gate angles are not used here.
  optimize::RunSettings settings;
  int random_draws = 1000;        // random layouts per sensor count for the error distribution
  int max_map_snapshots = 4;      // top-view maps per scenario, evenly spread over the run
  int max_section_snapshots = 8;  // cross-section curves per scenario
  BeverlooConstants beverloo;
  std::string title = "Silo inventory error report";
  // Receives one line per stage ("loading run.h5", "figure 3/12"); may be empty.
  std::function<void(const std::string&)> progress;

  // Every problem with the options, each naming the option (exit 2).
  io::Problems check() const;
};

struct ReportSummary {
  std::string out_dir;
  // Each discharge turned so its gate lies at theta = 0, as the optimizer's gate frame; a
  // version 2 layouts.json's own frame decides (cmd_report sets it).
  bool gate_frame = true;
  std::string index_html;  // absolute paths
  std::string report_md;
  std::vector<std::string> tables;   // CSV paths
  std::vector<std::string> figures;  // PNG paths
  std::size_t scenarios = 0;
  std::size_t snapshots = 0;
  // The plain-language conclusion, as on the page.
  std::string headline;
  // The recommended layout and its error (max |e| relative to the current volume, a fraction).
  std::string recommended_layout;
  int recommended_sensors = 0;
  double recommended_error = 0.0;
  double one_sixth_d_error = 0.0;  // the single 1/6 D sensor, same measure
  double wall_time_s = 0.0;
};

// Throws io::InputError (bad options, unreadable inputs, a layouts.json for another silo) and
// io::RuntimeFailure (gnuplot missing or failing, the folder not writable).
ReportSummary write_report(const ReportOptions& options);

}  // namespace silosense::report
