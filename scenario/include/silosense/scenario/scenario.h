#pragma once
// Generic scenario files: explicit [[particle]] and [[wall]] lists, [material.NAME] tables and
// [run] settings (keys in docs/dem_engine.md). The section readers are shared with the silo
// scenarios (silo_run.h), which add [silo], [[gate]], [fill], [settle] and [discharge].
#include <functional>
#include <string>
#include <vector>

#include "silosense/dem/system_spec.h"
#include "silosense/io/snapshot.h"
#include "silosense/io/toml_reader.h"

namespace silosense::io {
class SnapshotWriter;
}

namespace silosense::scenario {

struct Scenario {
  std::string name;
  std::string text;  // the file as written, stored in the run file
  dem::SystemSpec system;
};

// Section readers: each records its problems in the reader's collector.
dem::RunSettings read_run_settings(io::TableReader& root);
std::vector<dem::Material> read_materials(io::TableReader& root);
std::vector<dem::ParticleSpec> read_particles(io::TableReader& root);
std::vector<dem::WallSpec> read_walls(io::TableReader& root);

// Parses a generic scenario; throws io::InputError with every problem of the file.
Scenario parse_scenario(const std::string& text, const std::string& path);

io::RunInfo scenario_run_info(const Scenario& scenario);

struct ScenarioRunSummary {
  std::int64_t steps = 0;
  double time_step_s = 0.0;
  double critical_time_step_s = 0.0;
  std::size_t frames = 0;
  double wall_time_s = 0.0;
};

// Runs for run.duration_s, writing the first frame, one every run.output_every_s (0: none
// between) and the last, with a history sample every 1 % of the run. `progress` gets the
// fraction done about once a second.
ScenarioRunSummary run_scenario(const Scenario& scenario, io::SnapshotWriter& writer,
                                int threads = 0,
                                const std::function<void(double fraction)>& progress = {});

}  // namespace silosense::scenario
