// export liggghts and import --scenario: a wrong frame, a run of another silo, a scenario that
// is not a silo or whose contact law LIGGGHTS cannot run as silosense does, and an import whose
// time step is unknown are refused (exit 2) naming the option, the file and the fix, with
// nothing half-written left; a good export writes every file.
#include <fmt/core.h>

#include <filesystem>

#include "matrix.h"

namespace silosense::test {
namespace {

namespace fs = std::filesystem;

std::vector<Case> export_cases() {
  std::vector<Case> v;
  v.push_back({.name = "ok_export_liggghts_writes_deck_data_and_floor",
               .fixtures = {"tiny.toml", "tiny.h5"},
               .args = "export liggghts tiny.toml --from tiny.h5 -o lig --time-s 0.2",
               .exit_code = 0,
               .unchanged = {"tiny.toml", "tiny.h5"},
               .timeout_s = 20,
               .check = [](const std::string& dir, const RunResult& r) {
                 for (const char* f : {"data.silo", "in.silo", "floor.stl"})
                   EXPECT_TRUE(fs::exists(dir + "/lig/" + f)) << f;
                 EXPECT_TRUE(fs::is_directory(dir + "/lig/dump"));
                 EXPECT_NE(r.out.find("silosense import lig/dump/silo.*.dump --scenario tiny.toml"),
                           std::string::npos)
                     << r.out;
               }});
  v.push_back({.name = "strict_export_frame_past_the_run",
               .fixtures = {"tiny.toml", "tiny.h5"},
               .args = "export liggghts tiny.toml --from tiny.h5 --frame 999 -o lig",
               .message = {"--frame 999", "tiny.h5", "frame(s)", "settled bed"},
               .unchanged = {"tiny.toml", "tiny.h5"},
               .absent = {"lig"},
               .timeout_s = 20});
  v.push_back({.name = "strict_export_run_of_another_silo",
               .fixtures = {"tiny.toml", "tiny.h5"},
               .setup =
                   [](const std::string& dir) {
                     fs::copy_file(dir + "/tiny.toml", dir + "/wide.toml");
                     edit_file(dir + "/wide.toml", "diameter = 0.3", "diameter = 0.6");
                   },
               .args = "export liggghts wide.toml --from tiny.h5 -o lig",
               .message = {"--from tiny.h5", "is not the silo of wide.toml", "radius 0.3 m",
                           "export a run of this scenario"},
               .unchanged = {"wide.toml", "tiny.h5"},
               .absent = {"lig"},
               .timeout_s = 20});
  v.push_back({.name = "strict_export_not_a_silo_scenario",
               .fixtures = {"tiny.h5"},
               .setup =
                   [](const std::string& dir) {
                     put_text(dir + "/drop.toml", "[run]\nduration_s = 0.1\n");
                   },
               .args = "export liggghts drop.toml --from tiny.h5 -o lig",
               .message = {"drop.toml", "not a silo scenario", "[silo]"},
               .unchanged = {"drop.toml", "tiny.h5"},
               .absent = {"lig"},
               .timeout_s = 20});
  v.push_back({.name = "strict_export_contact_model_without_liggghts_counterpart",
               .fixtures = {"tiny.toml", "tiny.h5"},
               .setup =
                   [](const std::string& dir) {
                     edit_file(dir + "/tiny.toml", "[run]\n",
                               "[run]\ncontact_model = \"linear_pfc+bond\"\n");
                   },
               .args = "export liggghts tiny.toml --from tiny.h5 -o lig",
               .message = {"run.contact_model", "linear_pfc+bond", "linear_pfc+rolling_epsd"},
               .unchanged = {"tiny.h5"},
               .absent = {"lig"},
               .timeout_s = 20});
  v.push_back({.name = "strict_export_missing_run_file",
               .fixtures = {"tiny.toml"},
               .args = "export liggghts tiny.toml --from nothere.h5 -o lig",
               .message = {"nothere.h5"},
               .unchanged = {"tiny.toml"},
               .absent = {"lig"},
               .timeout_s = 20});
  v.push_back({.name = "strict_export_negative_time",
               .fixtures = {"tiny.toml", "tiny.h5"},
               .args = "export liggghts tiny.toml --from tiny.h5 -o lig --time-s -1",
               .message = {"--time-s -1", "positive"},
               .absent = {"lig"},
               .timeout_s = 20});
  v.push_back({.name = "strict_import_scenario_auto_step_needs_timestep",
               .fixtures = {"tiny.toml", "dump.lammps"},
               .args = "import dump.lammps --scenario tiny.toml -o imported.h5",
               .message = {"--scenario tiny.toml", "\"auto\"", "--timestep-s"},
               .unchanged = {"tiny.toml", "dump.lammps"},
               .absent = {"imported.h5"},
               .timeout_s = 20});
  v.push_back({.name = "strict_import_scenario_and_silo_diameter",
               .fixtures = {"tiny.toml", "dump.lammps"},
               .args = "import dump.lammps --scenario tiny.toml --silo-diameter 0.3 --silo-height "
                       "0.3 --timestep-s 1e-5 -o imported.h5",
               .message = {"--scenario gives the silo", "leave out --silo-diameter"},
               .absent = {"imported.h5"},
               .timeout_s = 20});
  v.push_back({.name = "ok_import_scenario_gives_silo_gates_and_masses",
               .fixtures = {"tiny.toml", "dump.lammps"},
               .args = "import dump.lammps --scenario tiny.toml --timestep-s 1e-5 -o imported.h5",
               .exit_code = 0,
               .unchanged = {"tiny.toml", "dump.lammps"},
               .timeout_s = 20,
               .check = [](const std::string&, const RunResult& r) {
                 EXPECT_EQ(r.out.find("no mass"), std::string::npos) << r.out;
               }});
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Export, export_cases());

}  // namespace silosense::test
