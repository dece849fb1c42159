// `ensemble plan` and `ensemble collect`: bad options are refused before anything is written
// (exit 2, naming the option and the fix), a good plan writes the workflow, and collect on a
// directory where no member finished says so (exit 1) and records each member's reason.
#include <filesystem>

#include "matrix.h"

namespace silosense::test {
namespace {
namespace fs = std::filesystem;

void write_ensemble(const std::string& dir) {
  put_text(dir + "/ens.toml", "name = \"t\"\nbase = \"tiny.toml\"\n[axes]\nseed = [1, 2]\n");
}

// A planned directory by hand: two members, neither run; m2's log ends with an error.
void write_planned(const std::string& dir) {
  std::string members;
  for (const char* m : {"m1-seed-1", "m2-seed-2"}) {
    fs::create_directories(dir + "/wf/members/" + m);
    members +=
        fmt::format(R"({}{{"name": "{}", "parameters": {{"seed": "1"}}, "status": "pending", )"
                    R"("scenario": "members/{}/scenario.toml", "run": "members/{}/run.h5", )"
                    R"("surface": "members/{}/surface.h5", "log": "members/{}/log.txt", )"
                    R"("wall_time_s": 0.0, "error": ""}})",
                    members.empty() ? "" : ", ", m, m, m, m, m);
  }
  put_text(dir + "/wf/members/m2-seed-2/log.txt", "$ silosense simulate\nerror: boom\n");
  put_text(dir + "/wf/ensemble.json",
           R"({"format": "silosense-ensemble", "version": 1, "name": "t", )"
           R"("base_scenario": "tiny.toml", "source": "ens.toml", "tool_version": "x", )"
           R"("axes": ["seed"], "members": [)" +
               members + "]}");
}

std::vector<Case> plan_cases() {
  std::vector<Case> v;
  v.push_back({.name = "ok_plan_writes_workflow",
               .fixtures = {"tiny.toml"},
               .setup = write_ensemble,
               .args = "ensemble plan ens.toml -o wf --sensors 1",
               .exit_code = 0,
               .unchanged = {"ens.toml", "tiny.toml"},
               .check = [](const std::string& dir, const RunResult& r) {
                 for (const char* f : {"Snakefile", "workflow.yaml", "slurm/config.yaml",
                                       "ensemble.json", "members/m01-seed-1/scenario.toml"})
                   EXPECT_TRUE(fs::exists(dir + "/wf/" + f)) << f;
                 // 500 grains: 100 MB + 500 x 4096 B, rounded up.
                 EXPECT_NE(file_text(dir + "/wf/workflow.yaml").find("\"m02-seed-2\": 103"),
                           std::string::npos);
                 EXPECT_NE(r.out.find("cd wf && snakemake -j 2 --keep-going"), std::string::npos)
                     << r.out;
               }});
  v.push_back({.name = "strict_plan_validate_not_an_axis",
               .fixtures = {"tiny.toml"},
               .setup = write_ensemble,
               .args = "ensemble plan ens.toml -o wf --validate material",
               .message = {"ens.toml", "--validate material", "not an axis", "axes: seed",
                           "fix --validate"},
               .absent = {"wf/ensemble.json", "wf/Snakefile"}});
  v.push_back({.name = "strict_plan_sensors_malformed",
               .fixtures = {"tiny.toml"},
               .setup = write_ensemble,
               .args = "ensemble plan ens.toml -o wf --sensors 3-1",
               .message = {"--sensors '3-1'", "e.g. 2 or 1-4"},
               .absent = {"wf/ensemble.json", "wf/Snakefile"}});
  v.push_back({.name = "loss_plan_output_is_a_file",
               .fixtures = {"tiny.toml"},
               .setup = write_ensemble,
               .args = "ensemble plan ens.toml -o tiny.toml",
               .message = {"-o tiny.toml", "is a file", "give -o a new or an ensemble directory"},
               .unchanged = {"tiny.toml", "ens.toml"}});
  v.push_back({.name = "strict_plan_checkpoint_every_negative",
               .fixtures = {"tiny.toml"},
               .setup = write_ensemble,
               .args = "ensemble plan ens.toml -o wf --checkpoint-every -1",
               .message = {"--checkpoint-every", "out of range"},
               .absent = {"wf"}});
  v.push_back({.name = "strict_plan_base_missing",
               .setup = write_ensemble,
               .args = "ensemble plan ens.toml -o wf",
               .message = {"tiny.toml"},
               .absent = {"wf/Snakefile"}});
  v.push_back({.name = "strict_collect_not_an_ensemble",
               .args = "ensemble collect .",
               .message = {"holds no ensemble.json", "ensemble plan"}});
  v.push_back({.name = "silent_collect_no_member_finished",
               .setup = write_planned,
               .args = "ensemble collect wf -o wf/members.txt",
               .exit_code = 1,
               .message = {"missing member m1-seed-1: not run",
                           "missing member m2-seed-2: "
                           "error: boom (log: members/m2-seed-2/log.txt)",
                           "0/2 members finished", "no member has finished"},
               .check = [](const std::string& dir, const RunResult&) {
                 EXPECT_EQ(file_text(dir + "/wf/members.txt"),
                           "m1-seed-1 pending\nm2-seed-2 failed\n");
               }});
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Plan, plan_cases());

}  // namespace silosense::test
