// Outputs: an output path that is one of the inputs is refused (exit 2) and the input is kept.
#include "matrix.h"

namespace silosense::test {
namespace {

std::vector<Case> output_cases() {
  std::vector<Case> v;
  v.push_back({.name = "loss_optimize_output_is_input",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "optimize tiny.surfaces.h5 --validate none --sensors 1 -o tiny.surfaces.h5",
               .exit_code = 2,
               .message = {"tiny.surfaces.h5", "is also an input", "write the output elsewhere"},
               .unchanged = {"tiny.surfaces.h5"}});
  v.push_back({.name = "loss_inventory_output_is_readings",
               .fixtures = {"layouts.json", "layouts.errors.json", "silo.toml", "readings.csv"},
               .args = "inventory --layout layouts.json --readings readings.csv --silo silo.toml "
                       "-o readings.csv",
               .exit_code = 2,
               .message = {"readings.csv", "is also an input"},
               .unchanged = {"readings.csv"}});
  v.push_back({.name = "ok_inventory_runs",
               .fixtures = {"layouts.json", "layouts.errors.json", "silo.toml", "readings.csv"},
               .args = "inventory --layout layouts.json --readings readings.csv --silo silo.toml "
                       "-o inv.csv",
               .exit_code = 0,
               .unchanged = {"readings.csv", "layouts.json"},
               .check = [](const std::string& dir, const RunResult&) {
                 EXPECT_TRUE(std::filesystem::exists(dir + "/inv.csv"));
               }});
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Outputs, output_cases());

}  // namespace silosense::test
