#pragma once
// The Snakemake workflow of an expanded ensemble (`silosense ensemble plan`): DIR/Snakefile,
// its settings DIR/workflow.yaml and a Slurm profile DIR/slurm/config.yaml. Its rules call the
// command line: per member simulate (the runner's arguments, member_commands.h) and volume, then
// collect, optimize, evaluate and report on the whole ensemble (docs/scale-out.md).
#include <string>
#include <vector>

#include "silosense/io/ensemble_file.h"

namespace silosense::ensemble {

struct WorkflowOptions {
  std::string program;               // the silosense binary the rules call (absolute path)
  double checkpoint_every_s = 30.0;  // as `ensemble run --checkpoint-every`
  std::string sensors = "1-4";       // optimize --sensors
  std::string validate = "auto";     // optimize --validate
  int optimize_threads = 2;          // optimize --jobs, the rule's threads
  std::vector<int> member_mem_mb;    // per member, the simulate rule's mem_mb
  int simulate_runtime_min = 240;    // per member, the simulate rule's runtime (Slurm --time)
  std::string planned_by;            // the command line that wrote it, for the header
  std::string directory;             // the directory as the user named it, for the header
};

// The files' texts, deterministic in their inputs.
std::string snakefile_text(const io::Ensemble& ensemble, const WorkflowOptions& options);
std::string workflow_config_text(const io::Ensemble& ensemble, const WorkflowOptions& options);
std::string slurm_profile_text();

// Writes the three files into `directory` (each only when its text changed, so that a second
// plan leaves the workflow's state alone) and returns the paths written.
std::vector<std::string> write_workflow(const io::Ensemble& ensemble,
                                        const WorkflowOptions& options,
                                        const std::string& directory);

}  // namespace silosense::ensemble
