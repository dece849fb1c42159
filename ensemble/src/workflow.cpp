#include "silosense/ensemble/workflow.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "silosense/ensemble/member_commands.h"
#include "silosense/io/errors.h"

namespace silosense::ensemble {
namespace fs = std::filesystem;

namespace {

// The rules. Everything that varies lives in workflow.yaml, except the simulate and volume
// command lines, which come from member_commands.h so that they stay the runner's.
constexpr const char* kSnakefile =
    R"snakefile(# Snakemake workflow of ensemble "@NAME@" (docs/scale-out.md, "Workflow (Snakemake)").
# Written by `@PLANNED_BY@`; plan again rather than edit it.
#   one machine:    cd @DIR@ && snakemake -j 2 --keep-going
#   Slurm cluster:  cd @DIR@ && snakemake --profile slurm
#   after a failed member, on the members that finished: add --config partial=true
import json
import os
import re

workdir: workflow.basedir
configfile: os.path.join(workflow.basedir, "workflow.yaml")

with open(os.path.join(workflow.basedir, "ensemble.json")) as f:
    MEMBERS = [m["name"] for m in json.load(f)["members"]]
SILOSENSE = config["silosense"]

wildcard_constraints:
    member="|".join(re.escape(m) for m in MEMBERS),


def surfaces(wildcards):
    files = [f"members/{m}/surface.h5" for m in MEMBERS]
    if config.get("partial", False):
        # Only the members that finished; `ensemble collect` names the others.
        files = [f for f in files if os.path.exists(f)]
    return files


# The member surfaces are targets themselves: a deleted one is made again, and what depends on
# it after it.
rule all:
    input:
        surfaces,
        "report",
        "evaluate.json",


# One member's discharge, on one thread as `ensemble run` runs it; a killed job leaves its
# checkpoint (run.h5.ckpt) and the rerun resumes from it.
rule simulate:
    input:
        "members/{member}/scenario.toml",
    output:
        "members/{member}/run.h5",
    log:
        "members/{member}/log.txt",
    threads: 1
    resources:
        mem_mb=lambda wildcards: config["mem_mb"][wildcards.member],
        runtime=config["simulate_runtime_min"],
    shell:
        "if [ -e {output}.ckpt ]; then set -- @RESUME@; else set -- @SIMULATE@; fi; "
        "echo \"\\$ silosense $*\" >> {log}; {SILOSENSE:q} \"$@\" >> {log} 2>&1"


rule volume:
    input:
        "members/{member}/run.h5",
    output:
        "members/{member}/surface.h5",
    log:
        "members/{member}/volume.log",
    threads: 1
    resources:
        mem_mb=lambda wildcards: config["mem_mb"][wildcards.member],
        runtime=30,
    shell:
        "set -- @VOLUME@; echo \"\\$ silosense $*\" > {log}; {SILOSENSE:q} \"$@\" >> {log} 2>&1"


# Marks in ensemble.json the members whose files are here, so that optimize, evaluate and report
# read them; lists the missing ones with the last error of their logs.
rule collect:
    input:
        surfaces,
    output:
        "workflow/members.txt",
    log:
        "logs/collect.log",
    shell:
        "{SILOSENSE:q} ensemble collect . -o {output} 2> {log}"


rule optimize:
    input:
        "workflow/members.txt",
    output:
        "layouts.json",
        "layouts.errors.json",
    log:
        "logs/optimize.log",
    params:
        sensors=config["sensors"],
        validate=config["validate"],
    threads: config["optimize_threads"]
    resources:
        mem_mb=config["optimize_mem_mb"],
        runtime=config["optimize_runtime_min"],
    shell:
        "{SILOSENSE:q} optimize . --sensors {params.sensors:q} --validate {params.validate:q} "
        "--jobs {threads} -o {output[0]} > {log} 2>&1"


# The optimized layouts against the gate-oriented rules of thumb, on the same members.
rule evaluate:
    input:
        layouts="layouts.json",
        members="workflow/members.txt",
    output:
        "evaluate.json",
    log:
        "logs/evaluate.log",
    shell:
        "{SILOSENSE:q} evaluate . --layout {input.layouts} --layout 1/6D --layout 1/6D-pair "
        "--layout center --json > {output}.part 2> {log} && mv {output}.part {output}"


rule report:
    input:
        layouts="layouts.json",
        members="workflow/members.txt",
    output:
        directory("report"),
    log:
        "logs/report.log",
    shell:
        "{SILOSENSE:q} report . --layouts {input.layouts} -o {output} -q > {log} 2>&1"
)snakefile";

// A profile for Snakemake 7's generic cluster support (`--cluster`): each job becomes one
// sbatch job with the rule's threads, mem_mb and runtime; its Slurm log goes to logs/slurm/.
constexpr const char* kSlurmProfile =
    R"profile(# Slurm profile of a silosense ensemble workflow (docs/scale-out.md, "Workflow (Snakemake)").
# cd DIR && snakemake --profile slurm
# Each job is one sbatch job in DIR: the rule's threads as --cpus-per-task, its mem_mb as
# --mem, its runtime (minutes) as --time; Slurm's own log in DIR/logs/slurm/RULE-...-JOBID.log,
# silosense's in the rule's log file. Add --account/--partition to `cluster` as your site wants.
cluster: "mkdir -p logs/slurm && sbatch --parsable --job-name=silosense-{rule} --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output=logs/slurm/{rule}-{wildcards}-%j.log"
cluster-cancel: "scancel"
jobs: 100
keep-going: true
rerun-incomplete: true
latency-wait: 60
printshellcmds: true
default-resources:
  - mem_mb=1000
  - runtime=60
)profile";

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t pos = text.find(from); pos != std::string::npos;
       pos = text.find(from, pos + to.size()))
    text.replace(pos, from.size(), to);
  return text;
}

std::string joined(const std::vector<std::string>& args) {
  std::string out;
  for (const auto& a : args) out += (out.empty() ? "" : " ") + a;
  return out;
}

// A YAML double-quoted scalar.
std::string yaml_quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string read_file(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

}  // namespace

std::string snakefile_text(const io::Ensemble& e, const WorkflowOptions& o) {
  std::string t = kSnakefile;
  t = replace_all(t, "@DIR@", o.directory.empty() ? "DIR" : o.directory);
  t = replace_all(t, "@NAME@", e.name);
  t = replace_all(t, "@PLANNED_BY@", o.planned_by);
  t = replace_all(t, "@SIMULATE@",
                  joined(simulate_args("{input}", "{output}", o.checkpoint_every_s)));
  t = replace_all(t, "@RESUME@",
                  joined(resume_args("{output}.ckpt", "{output}", o.checkpoint_every_s)));
  t = replace_all(t, "@VOLUME@", joined(volume_args("{input}", "{output}")));
  return t;
}

std::string workflow_config_text(const io::Ensemble& e, const WorkflowOptions& o) {
  std::string t = fmt::format(
      "# Settings of the workflow in this folder (Snakefile); `silosense ensemble plan` wrote "
      "them.\n"
      "# A value given as `snakemake --config KEY=VALUE` wins over this file.\n"
      "silosense: {}\n"
      "# optimize --sensors, --validate and --jobs (the rule's threads)\n"
      "sensors: {}\n"
      "validate: {}\n"
      "optimize_threads: {}\n"
      "optimize_mem_mb: 2000\n"
      "optimize_runtime_min: 120\n"
      "# Per member: the simulate job's runtime limit (a job killed by it resumes from its\n"
      "# checkpoint when run again) and its memory estimate in MB.\n"
      "simulate_runtime_min: {}\n"
      "# true: collect, optimize, evaluate and report use the members that finished\n"
      "partial: false\n"
      "mem_mb:\n",
      yaml_quoted(o.program), yaml_quoted(o.sensors), yaml_quoted(o.validate), o.optimize_threads,
      o.simulate_runtime_min);
  for (std::size_t i = 0; i < e.members.size(); ++i)
    t += fmt::format("  {}: {}\n", yaml_quoted(e.members[i].name),
                     i < o.member_mem_mb.size() ? o.member_mem_mb[i] : 1000);
  return t;
}

std::string slurm_profile_text() { return kSlurmProfile; }

std::vector<std::string> write_workflow(const io::Ensemble& e, const WorkflowOptions& o,
                                        const std::string& directory) {
  const fs::path dir(directory);
  std::vector<std::string> written;
  for (const auto& [name, text] :
       {std::pair{fs::path("Snakefile"), snakefile_text(e, o)},
        std::pair{fs::path("workflow.yaml"), workflow_config_text(e, o)},
        std::pair{fs::path("slurm") / "config.yaml", slurm_profile_text()}}) {
    const fs::path path = dir / name;
    if (fs::exists(path) && read_file(path) == text) continue;
    fs::create_directories(path.parent_path());
    const fs::path part = path.string() + ".part";
    {
      std::ofstream os(part, std::ios::binary | std::ios::trunc);
      os << text;
      os.close();
      if (!os) {
        std::error_code ec;
        fs::remove(part, ec);
        throw io::RuntimeFailure(fmt::format("{}: cannot write the workflow file", path.string()));
      }
    }
    fs::rename(part, path);
    written.push_back(path.string());
  }
  return written;
}

}  // namespace silosense::ensemble
