// Command-line numbers: NaN, inf, a negative value where none makes sense and an absurdly large
// one are refused by every command (exit 2), naming the option and the accepted range; search
// sizes are bounded so that every command ends; a sensor outside the silo is refused.
#include <fmt/core.h>

#include "matrix.h"

namespace silosense::test {
namespace {

// One command's base arguments and the fixtures they need.
struct Command {
  std::string name;  // for the case name
  std::string args;
  std::vector<std::string> fixtures;
};

// A numeric option and what its error must say.
struct Option {
  std::string flag;                 // --spacing
  std::string range;                // a fragment of the accepted range, e.g. "[0, 1000]"
  std::vector<std::string> values;  // bad values
};

// "--gate-angles" and "nan" -> "gate_angles_nan".
std::string case_word(std::string s) {
  std::string out;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += c;
    else if (c == '-' && !out.empty() && out.back() != '_')
      out += out.size() <= 1 ? "" : "_";
    else if (c == '.')
      out += "p";
    else if (c == '+')
      out += "plus";
  }
  while (!out.empty() && out.front() == '_') out.erase(0, 1);
  return out;
}

std::string value_word(const std::string& v) {
  if (v == "nan") return "nan";
  if (v == "inf") return "inf";
  if (v == "-1e999") return "minus_inf";  // "-inf" would read as a short option
  if (v.find("nan") != std::string::npos) return "list_nan";
  if (!v.empty() && v[0] == '-') return "negative";
  if (v == "0") return "zero";
  return "over_" + case_word(v);
}

void add_option_cases(std::vector<Case>& v, const Command& c, const std::vector<Option>& options) {
  for (const Option& o : options) {
    for (const std::string& value : o.values) {
      std::vector<std::string> message = {o.flag + ":", "give a"};
      if (!o.range.empty()) message.push_back(o.range);
      v.push_back(
          {.name = fmt::format("silent_{}_{}_{}", c.name, case_word(o.flag), value_word(value)),
           .fixtures = c.fixtures,
           .args = fmt::format("{} {} {}", c.args, o.flag, value),
           .exit_code = 2,
           .message = message,
           .unchanged = c.fixtures,
           .timeout_s = 20});
    }
  }
}

const std::vector<std::string> kNanInfNegHuge = {"nan", "inf", "-1", "1e300"};
const std::vector<std::string> kIntBad = {"nan", "-1", "99999999999"};

std::vector<Case> cli_cases() {
  std::vector<Case> v;
  const std::string length = "[0, 1000] m";
  const std::string positive_length = "(0, 1000] m";

  const Command simulate{"simulate", "simulate tiny.toml -o out.h5 -q", {"tiny.toml"}};
  add_option_cases(v, simulate,
                   {{"--checkpoint-every", "(0, 3.2e+07] s", {"nan", "inf", "-1", "0"}},
                    {"--threads", "[0, 1024]", kIntBad}});

  const Command volume{"volume", "volume tiny.h5 -o out.surfaces.h5", {"tiny.h5", "tiny.xmf"}};
  add_option_cases(v, volume,
                   {{"--spacing", positive_length, kNanInfNegHuge},
                    {"--spacing-fraction", "[0.01, 10]", {"nan", "inf", "-1"}},
                    {"--smoothing", positive_length, {"nan", "inf", "1e300"}}});

  const Command sensors{"sensors", "sensors tiny.surfaces.h5 --at 0.05,0", {"tiny.surfaces.h5"}};
  add_option_cases(v, sensors,
                   {{"--footprint", positive_length, {"nan", "inf", "0"}},
                    {"--mount-height", positive_length, {"nan", "1e300"}},
                    {"--max-polar-angle", "[0, 89] deg", {"nan", "90"}},
                    {"--azimuths", "[1, 1440]", {"nan", "0", "1000000"}},
                    {"--rings", "[0, 360]", {"-1", "1000000"}},
                    {"--half-angle", "[0, 89] deg", {"nan", "inf"}},
                    {"--sigma", length, {"nan", "-1", "inf"}},
                    {"--bias", "[-1000, 1000] m", {"nan", "-1e999"}}});
  v.push_back({.name = "silent_sensors_seed_negative",
               .fixtures = sensors.fixtures,
               .args = sensors.args + " --seed -3",
               .message = {"--seed", "non-negative integer"},
               .timeout_s = 20});

  const Command optimize{
      "optimize", "optimize tiny.surfaces.h5 --validate none --sensors 1 -q", {"tiny.surfaces.h5"}};
  add_option_cases(v, optimize,
                   {{"--spacing", "auto", {"nan", "inf", "-1"}},
                    {"--clearance", "auto", {"nan", "1e300"}},
                    {"--mount-tolerance", "auto", {"nan"}},
                    {"--gate-angles", "[-360, 360] deg", {"nan", "inf", "0,nan", "1e300"}},
                    {"--gate-angle-count", "[0, 360]", {"nan", "-1", "1000000"}},
                    {"--silo-height", length, {"nan", "-1"}},
                    {"--repose-deg", "[0, 89] deg", {"nan", "90"}},
                    {"--ridge", "[0, 1e+06]", {"nan", "-1"}},
                    {"--pod-modes", "[1, 1000]", {"0", "nan"}},
                    {"--beam-deg", "[0, 89] deg", {"inf"}},
                    {"--noise-sigma", length, {"nan", "-1"}},
                    {"--noise-bias", "[-1000, 1000] m", {"inf"}},
                    {"--frame-stride", "[1, 1000000]", {"0", "-1", "99999999999"}},
                    {"--threads", "[1, 1024]", {"0", "100000"}},
                    {"--jobs", "[0, 1024]", {"-1", "100000"}},
                    {"--bootstrap", "[0, 100000]", {"-1", "1000000"}},
                    {"--global-restarts", "[1, 1000]", {"0", "1000000"}},
                    {"--global-evaluations", "[1, 1000000]", {"nan", "1000000000"}},
                    {"--local-evaluations", "[1, 1000000]", {"-1"}},
                    {"--random-starts", "[0, 10000]", {"1000000000"}},
                    {"--symmetry", "[0, 360]", {"-1"}}});
  v.push_back({.name = "silent_optimize_seed_negative",
               .fixtures = optimize.fixtures,
               .args = optimize.args + " --seed -1",
               .message = {"--seed", "non-negative integer"},
               .timeout_s = 20});
  v.push_back({.name = "hang_optimize_sensors_1000",
               .fixtures = optimize.fixtures,
               .args = "optimize tiny.surfaces.h5 --validate none --sensors 1000 -q",
               .message = {"--sensors", "more than 32 sensors", "give at most 32"},
               .timeout_s = 20});
  v.push_back({.name = "hang_optimize_sensors_range_to_33",
               .fixtures = optimize.fixtures,
               .args = "optimize tiny.surfaces.h5 --validate none --sensors 1-33 -q",
               .message = {"--sensors", "more than 32 sensors"},
               .timeout_s = 20});
  v.push_back(
      {.name = "hang_optimize_sensors_overflow",
       .fixtures = optimize.fixtures,
       .args = "optimize tiny.surfaces.h5 --validate none --sensors 99999999999999999999 -q",
       .message = {"--sensors", "more than 32 sensors"},
       .timeout_s = 20});

  const Command evaluate{
      "evaluate", "evaluate tiny.surfaces.h5 --layout center", {"tiny.surfaces.h5"}};
  add_option_cases(v, evaluate,
                   {{"--spacing", "auto", {"nan"}},
                    {"--gate-angles", "[-360, 360] deg", {"nan"}},
                    {"--noise-sigma", length, {"inf"}},
                    {"--frame-stride", "[1, 1000000]", {"0"}}});
  v.push_back({.name = "hang_evaluate_sensors_1000",
               .fixtures = evaluate.fixtures,
               .args = "evaluate tiny.surfaces.h5 --layout random:10 --sensors 1000",
               .message = {"--sensors", "more than 32 sensors"},
               .timeout_s = 20});
  v.push_back({.name = "hang_evaluate_random_layouts_2e9",
               .fixtures = evaluate.fixtures,
               .args = "evaluate tiny.surfaces.h5 --layout random:2000000000",
               .message = {"--layout", "random:2000000000", "at most 100000"},
               .timeout_s = 20});

  const Command report{"report", "report tiny.surfaces.h5 -o rep -q", {"tiny.surfaces.h5"}};
  add_option_cases(v, report,
                   {{"--random-draws", "[0, 100000]", {"-1", "1000000000"}},
                    {"--maps", "[0, 100]", {"1000000"}},
                    {"--sections", "[0, 100]", {"-1"}},
                    {"--beverloo-c", "(0, 10]", {"nan", "0"}},
                    {"--beverloo-k", "[0, 10]", {"inf"}},
                    {"--noise-sigma", length, {"nan"}}});

  const Command ensemble{"ensemble", "ensemble run tiny.toml -o ens", {"tiny.toml"}};
  add_option_cases(v, ensemble,
                   {{"--jobs", "[1, 1024]", {"0", "nan", "100000"}},
                    {"--checkpoint-every", "(0, 3.2e+07] s", {"nan", "-1"}},
                    {"--progress-every", "(0, 3.2e+07] s", {"inf"}}});

  const Command readings{"readings",
                         "readings --layout layouts.json --surfaces tiny.surfaces.h5 --silo "
                         "silo.toml -o r.csv",
                         {"layouts.json", "layouts.errors.json", "tiny.surfaces.h5", "silo.toml"}};
  add_option_cases(v, readings,
                   {{"--noise", length, {"nan", "-1"}},
                    {"--resolution", length, {"inf"}},
                    {"--time-scale", "(0, 1e+09]", {"nan", "0"}},
                    {"--spikes", "[0, 1000000]", {"-1", "99999999999"}},
                    {"--drop-rows", "[0, 1]", {"nan", "2"}}});

  const Command inventory{"inventory",
                          "inventory --layout layouts.json --readings readings.csv --silo "
                          "silo.toml -o inv.csv",
                          {"layouts.json", "layouts.errors.json", "silo.toml", "readings.csv"}};
  add_option_cases(v, inventory,
                   {{"--band", "(0, 1]", {"nan", "0", "inf"}},
                    {"--rest-rate", "[0, 10000] %/h", {"nan", "-1"}}});

  const Command import{"import", "import dump.lammps -o run.h5 -q", {"dump.lammps"}};
  add_option_cases(v, import,
                   {{"--silo-diameter", positive_length, {"nan", "-1"}},
                    {"--silo-height", positive_length, {"inf"}},
                    {"--floor-z", "[-1e+06, 1e+06] m", {"nan", "1e300"}},
                    {"--timestep-s", "(0, 1000] s", {"nan", "0"}}});

  // Sensors outside the silo (radius 0.15 m) read the floor outside, or nothing, as if valid.
  for (const auto& [input, fix] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"tiny.surfaces.h5", {"tiny.surfaces.h5"}}, {"tiny.h5", {"tiny.h5", "tiny.xmf"}}}) {
    const std::string kind = input == "tiny.h5" ? "run" : "surface";
    v.push_back({.name = "silent_sensors_at_outside_silo_" + kind,
                 .fixtures = fix,
                 .args = "sensors " + input + " --at 0.5,0",
                 .message = {"--at '0.5,0'", "outside the silo wall", "give r in [0, 0.15] m"},
                 .timeout_s = 20});
    v.push_back({.name = "silent_sensors_scanner_at_outside_silo_" + kind,
                 .fixtures = fix,
                 .args = "sensors " + input + " --type scanner --at 3,90",
                 .message = {"--at '3,90'", "outside the silo wall"},
                 .timeout_s = 20});
  }
  v.push_back({.name = "silent_sensors_at_nan",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "sensors tiny.surfaces.h5 --at nan,0",
               .message = {"--at 'nan,0'", "must be finite"},
               .timeout_s = 20});
  v.push_back({.name = "silent_sensors_at_theta_inf",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "sensors tiny.surfaces.h5 --at 0.05,inf",
               .message = {"--at '0.05,inf'", "must be finite"},
               .timeout_s = 20});
  v.push_back({.name = "silent_sensors_at_negative_r",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "sensors tiny.surfaces.h5 --at -0.05,0",
               .message = {"--at '-0.05,0'", "r >= 0"},
               .timeout_s = 20});

  // At the limits, the commands still run.
  v.push_back({.name = "ok_sensors_at_the_wall",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "sensors tiny.surfaces.h5 --at 0.15,0 --at 0,0 --sigma 0 --bias -1000 "
                       "--seed 18446744073709551615",
               .exit_code = 0,
               .unchanged = {"tiny.surfaces.h5"},
               .timeout_s = 20});
  v.push_back({.name = "ok_sensors_scanner_at_limits",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "sensors tiny.surfaces.h5 --type scanner --at 0,0 --max-polar-angle 89 "
                       "--azimuths 8 --rings 2",
               .exit_code = 0,
               .timeout_s = 20});
  v.push_back({.name = "ok_evaluate_with_bounded_options",
               .fixtures = {"tiny.surfaces.h5"},
               .args = "evaluate tiny.surfaces.h5 --layout center --layout random:20 --sensors 2 "
                       "--gate-angles 0,360 --noise-sigma 0 --spacing auto --frame-stride 1",
               .exit_code = 0,
               .timeout_s = 30});
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Cli, cli_cases());

}  // namespace silosense::test
