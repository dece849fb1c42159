#include "simulate_generic.h"

#include <fmt/core.h>

#include <cstdio>
#include <optional>

#include "command.h"
#include "silosense/io/errors.h"
#include "silosense/io/run_output.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/scenario/scenario.h"
#include "simulate_output.h"

namespace silosense::app {

int simulate_generic(const io::TomlDocument& doc, const std::string& output, int threads,
                     bool quiet) {
  const auto scenario = scenario::parse_scenario(doc.text, doc.path);
  const io::OutputLock lock(output, "-o",
                            fmt::format("silosense simulate {} -o {}", doc.path, output));
  const std::string part = io::part_path_for(output);
  std::function<void(double)> progress;
  if (!quiet)
    progress = [&](double f) {
      fmt::print(stderr, "[{}] {:.1f} %\n", scenario.name, 100.0 * f);
      std::fflush(stderr);
    };
  scenario::ScenarioRunSummary summary;
  {
    std::optional<io::SnapshotWriter> writer;
    try {
      writer.emplace(part, scenario::scenario_run_info(scenario));
      summary = scenario::run_scenario(scenario, *writer, threads, progress);
      writer.reset();
    } catch (const io::InputError&) {
      writer.reset();
      io::remove_run_file(part);
      throw;
    } catch (const std::exception& e) {
      writer.reset();
      fail_run(e.what(), part, output, "");
    }
  }
  io::publish_run_file(part, output);
  fmt::print("{}: {} steps of {:.4g} s (stable step {:.4g} s), {} frames in {:.2f} s -> {}\n",
             scenario.name, summary.steps, summary.time_step_s, summary.critical_time_step_s,
             summary.frames, summary.wall_time_s, output);
  return kExitOk;
}

}  // namespace silosense::app
