#include "simulate_generic.h"

#include <fmt/core.h>

#include <cstdio>

#include "command.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/scenario/scenario.h"

namespace silosense::app {

int simulate_generic(const io::TomlDocument& doc, const std::string& output, int threads,
                     bool quiet) {
  const auto scenario = scenario::parse_scenario(doc.text, doc.path);
  io::SnapshotWriter writer(output, scenario::scenario_run_info(scenario));
  std::function<void(double)> progress;
  if (!quiet)
    progress = [&](double f) {
      fmt::print(stderr, "[{}] {:.1f} %\n", scenario.name, 100.0 * f);
      std::fflush(stderr);
    };
  const auto summary = scenario::run_scenario(scenario, writer, threads, progress);
  fmt::print("{}: {} steps of {:.4g} s (stable step {:.4g} s), {} frames in {:.2f} s -> {}\n",
             scenario.name, summary.steps, summary.time_step_s, summary.critical_time_step_s,
             summary.frames, summary.wall_time_s, output);
  return kExitOk;
}

}  // namespace silosense::app
