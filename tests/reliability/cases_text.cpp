// Text inputs: TOML nested past the limit (headers, dotted keys, arrays, inline tables), deep
// JSON, files past the size limits, damaged LAMMPS dumps, and non-finite or out-of-range values
// in layouts.json and its error models are refused (exit 2) naming the file, key or line, before
// anything deep or large is built; at the limits, files still read.
#include <fmt/core.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "matrix.h"

namespace silosense::test {
namespace {

namespace fs = std::filesystem;

constexpr int kLimit = 256;  // io::kMaxTomlDepth and io::kMaxJsonDepth

std::string repeat(const std::string& s, int n) {
  std::string out;
  out.reserve(s.size() * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

// [a.a. ... .a] with `parts` keys.
std::string deep_header(int parts) { return "[" + repeat("a.", parts - 1) + "a]\n"; }
// a.a. ... .a = 1 with `parts` keys.
std::string deep_key(int parts) { return repeat("a.", parts - 1) + "a = 1\n"; }
// a = [[[ ... ]]] with `n` arrays: the key and n arrays count n + 1 levels.
std::string deep_array(int n) { return "a = " + repeat("[", n) + repeat("]", n) + "\n"; }
// a = {a = {a = ... 1}} with `n` tables: keys and tables count 2 n + 1 levels.
std::string deep_inline(int n) { return "a = " + repeat("{a = ", n) + "1" + repeat("}", n) + "\n"; }

// A TOML case through `command` (with {} for the file), the file written by `text`.
Case toml_case(const std::string& name, const std::string& command, std::string text,
               std::vector<std::string> message, int exit_code = 2) {
  return {.name = name,
          .setup = [text](const std::string& dir) { put_text(dir + "/deep.toml", text); },
          .args = fmt::format(fmt::runtime(command), "deep.toml"),
          .exit_code = exit_code,
          .message = std::move(message),
          .unchanged = {"deep.toml"},
          .timeout_s = 20};
}

// A file of `bytes` bytes that takes no disk (sparse).
void sparse_file(const std::string& path, std::uintmax_t bytes) {
  put_text(path, "");
  fs::resize_file(path, bytes);
}

// Replaces the value at `pointer` in the JSON file with the literal `literal` (which may be
// something nlohmann cannot hold, such as 1e999).
void set_json(const std::string& path, const std::string& pointer, const std::string& literal) {
  nlohmann::json doc = nlohmann::json::parse(file_text(path));
  doc[nlohmann::json::json_pointer(pointer)] = "@@VALUE@@";
  std::string text = doc.dump(2);
  text.replace(text.find("\"@@VALUE@@\""), 11, literal);
  put_text(path, text);
}

// One LIGGGHTS frame of `n` grains, with `box` lines and `atom` text for grain 1 (id type x y z
// radius); the other grains are fine.
std::string dump_frame(long n, const std::string& box, const std::string& first_atom,
                       int atoms_written = -1) {
  std::string out = fmt::format(
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n{}ITEM: ATOMS id "
      "type x y z radius\n",
      n, box);
  const int lines = atoms_written >= 0 ? atoms_written : static_cast<int>(n);
  for (int i = 0; i < lines; ++i)
    out += i == 0 ? first_atom + "\n" : fmt::format("{} 1 0.{} 0 0.1 0.02\n", i + 1, i % 10);
  return out;
}
const std::string kBox = "-0.5 0.5\n-0.5 0.5\n0 1.5\n";
const std::string kAtom = "1 1 0.1 0 0.1 0.02";

Case dump_case(const std::string& name, const std::string& text, std::vector<std::string> message,
               const std::string& extra = "") {
  return {.name = name,
          .setup = [text](const std::string& dir) { put_text(dir + "/bad.dump", text); },
          .args = "import bad.dump -o run.h5 -q" + extra,
          .exit_code = 2,
          .message = std::move(message),
          .unchanged = {"bad.dump"},
          .absent = {"run.h5"},
          .timeout_s = 20};
}

std::vector<Case> text_cases() {
  std::vector<Case> v;
  const std::string nest = fmt::format("nest more than {} levels deep", kLimit);
  const std::string simulate = "simulate {} -o out.h5 -q";

  // TOML: 60,000 levels overflowed the stack inside toml++; now the pre-scan refuses them.
  v.push_back(toml_case("crash_toml_header_60000", simulate, deep_header(60000),
                        {"deep.toml:1", nest, "flatten the nesting"}));
  v.push_back(toml_case("crash_toml_dotted_key_60000", simulate, deep_key(60000),
                        {"deep.toml:1", nest, "flatten the nesting"}));
  v.push_back(
      toml_case("crash_toml_array_60000", simulate, deep_array(60000), {"deep.toml:1", nest}));
  v.push_back(toml_case("crash_toml_inline_table_60000", simulate, deep_inline(30000),
                        {"deep.toml:1", nest}));
  v.push_back(toml_case("crash_toml_array_of_tables_60000", simulate,
                        "[[" + repeat("a.", 59999) + "a]]\n", {"deep.toml:1", nest}));
  v.push_back(toml_case(
      "crash_toml_header_then_key_60000", simulate,
      "title = \"x\"\n" + deep_header(200).substr(0, 200 * 2 + 1) + "\n" + deep_key(59800),
      {"deep.toml:3", nest}));
  v.push_back(toml_case("crash_toml_multiline_array_60000", simulate,
                        "a = [\n" + repeat("[\n", 60000) + repeat("]\n", 60000),
                        {"deep.toml:", nest}));
  // One past the limit is refused; at the limit the text reaches the scenario reader, which
  // names the unknown key.
  v.push_back(toml_case("strict_toml_header_limit_plus_1", simulate, deep_header(kLimit + 1),
                        {"deep.toml:1", nest}));
  v.push_back(toml_case("strict_toml_dotted_key_limit_plus_1", simulate, deep_key(kLimit + 1),
                        {"deep.toml:1", nest}));
  v.push_back(toml_case("strict_toml_array_limit_plus_1", simulate, deep_array(kLimit),
                        {"deep.toml:1", nest}));
  v.push_back(toml_case("strict_toml_inline_table_limit_plus_1", simulate,
                        deep_inline((kLimit + 1) / 2), {"deep.toml:1", nest}));
  const auto reaches_reader = [](const std::string&, const RunResult& r) {
    EXPECT_EQ(r.err.find("levels deep"), std::string::npos) << r.err;
  };
  for (const auto& [name, text] : std::vector<std::pair<std::string, std::string>>{
           {"header", deep_header(kLimit)},
           {"dotted_key", deep_key(kLimit)},
           {"array", deep_array(kLimit - 1)},
           {"inline_table", deep_inline((kLimit - 1) / 2)}}) {
    Case c = toml_case("ok_toml_" + name + "_at_limit_reaches_the_reader", simulate, text,
                       {"deep.toml"});
    c.check = reaches_reader;
    v.push_back(std::move(c));
  }
  // Brackets inside strings and comments are not nesting.
  {
    Case c = toml_case("ok_toml_brackets_in_strings_and_comments", simulate,
                       "# " + repeat("[{", 5000) + "\nname = \"" + repeat("[", 5000) +
                           "\"\nnote = '''\n" + repeat("{[", 5000) + "'''\n",
                       {"deep.toml"});
    c.check = reaches_reader;
    v.push_back(std::move(c));
  }
  // The other commands that read TOML files.
  v.push_back(toml_case("crash_toml_calibrate_header_60000", "calibrate {} -o cal -q",
                        deep_header(60000), {"deep.toml:1", nest}));
  v.push_back(toml_case("crash_toml_ensemble_dotted_key_60000", "ensemble expand {} -o ens",
                        deep_key(60000), {"deep.toml:1", nest}));
  v.push_back(
      {.name = "crash_toml_silo_file_array_60000",
       .fixtures = {"layouts.json", "layouts.errors.json", "readings.csv"},
       .setup = [](const std::string& dir) { put_text(dir + "/deep.toml", deep_array(60000)); },
       .args = "inventory --layout layouts.json --readings readings.csv --silo deep.toml "
               "-o inv.csv",
       .message = {"deep.toml:1", nest},
       .unchanged = {"deep.toml"},
       .absent = {"inv.csv"},
       .timeout_s = 20});
  // Oversize TOML: refused by its size before it is read.
  for (const auto& [name, command] : std::vector<std::pair<std::string, std::string>>{
           {"simulate", "simulate big.toml -o out.h5 -q"},
           {"calibrate", "calibrate big.toml -o cal -q"},
           {"ensemble", "ensemble expand big.toml -o ens"}}) {
    v.push_back({.name = "strict_toml_oversize_" + name,
                 .setup =
                     [](const std::string& dir) {
                       sparse_file(dir + "/big.toml", (std::uintmax_t{16} << 20) + 1);
                     },
                 .args = command,
                 .message = {"big.toml", "more than the 16 MiB", "is it the right file?"},
                 .timeout_s = 20});
  }

  // JSON: deep documents in place of layouts.json, errors.json and ensemble.json.
  const std::string json_nest = fmt::format("nest deeper than {} levels", kLimit);
  const auto json_file = [](const std::string& file, std::string text) {
    return [file, text](const std::string& dir) { put_text(dir + "/" + file, text); };
  };
  v.push_back({.name = "crash_layouts_json_arrays_60000",
               .fixtures = {"tiny.surfaces.h5"},
               .setup = json_file("deep.json", repeat("[", 60000) + repeat("]", 60000)),
               .args = "evaluate tiny.surfaces.h5 --layout deep.json",
               .message = {"deep.json", json_nest},
               .unchanged = {"deep.json"},
               .timeout_s = 20});
  v.push_back({.name = "crash_layouts_json_objects_60000",
               .fixtures = {"readings.csv", "silo.toml"},
               .setup = json_file("deep.json", repeat("{\"a\":", 60000) + "1" + repeat("}", 60000)),
               .args = "inventory --layout deep.json --readings readings.csv --silo silo.toml",
               .message = {"deep.json", json_nest},
               .timeout_s = 20});
  v.push_back({.name = "crash_errors_json_arrays_60000",
               .fixtures = {"layouts.json", "readings.csv", "silo.toml"},
               .setup = json_file("deep.errors.json", repeat("[", 60000) + repeat("]", 60000)),
               .args = "inventory --layout layouts.json --errors deep.errors.json --readings "
                       "readings.csv --silo silo.toml -o inv.csv",
               .message = {"deep.errors.json", json_nest},
               .absent = {"inv.csv"},
               .timeout_s = 20});
  v.push_back({.name = "crash_ensemble_json_arrays_60000",
               .setup =
                   [](const std::string& dir) {
                     fs::create_directories(dir + "/ens");
                     put_text(dir + "/ens/ensemble.json",
                              "{\"format\": " + repeat("[", 60000) + repeat("]", 60000) + "}");
                   },
               .args = "inspect ens",
               .message = {"ensemble.json", json_nest},
               .timeout_s = 20});
  v.push_back({.name = "strict_layouts_json_limit_plus_1",
               .fixtures = {"tiny.surfaces.h5"},
               .setup = json_file("deep.json", repeat("[", kLimit + 1) + repeat("]", kLimit + 1)),
               .args = "evaluate tiny.surfaces.h5 --layout deep.json",
               .message = {"deep.json", json_nest},
               .timeout_s = 20});
  v.push_back({.name = "ok_layouts_json_at_limit_reaches_the_reader",
               .fixtures = {"tiny.surfaces.h5"},
               .setup = json_file("deep.json", repeat("[", kLimit) + repeat("]", kLimit)),
               .args = "evaluate tiny.surfaces.h5 --layout deep.json",
               .message = {"deep.json", "not a layout file"},
               .timeout_s = 20});
  v.push_back({.name = "strict_layouts_json_oversize",
               .fixtures = {"tiny.surfaces.h5"},
               .setup =
                   [](const std::string& dir) {
                     sparse_file(dir + "/big.json", (std::uintmax_t{256} << 20) + 1);
                   },
               .args = "evaluate tiny.surfaces.h5 --layout big.json",
               .message = {"big.json", "more than the 256 MiB", "is it the right file?"},
               .timeout_s = 20});
  v.push_back({.name = "strict_errors_json_oversize",
               .fixtures = {"layouts.json", "readings.csv", "silo.toml"},
               .setup =
                   [](const std::string& dir) {
                     sparse_file(dir + "/big.errors.json", (std::uintmax_t{256} << 20) + 1);
                   },
               .args = "inventory --layout layouts.json --errors big.errors.json --readings "
                       "readings.csv --silo silo.toml -o inv.csv",
               .message = {"big.errors.json", "more than the 256 MiB"},
               .absent = {"inv.csv"},
               .timeout_s = 20});

  // Values in layouts.json: non-finite (1e999 parses to inf) or out of range, named by pointer.
  struct JsonValue {
    std::string name, pointer, literal;
    std::vector<std::string> message;
  };
  const std::vector<JsonValue> layout_values = {
      {"silo_radius_inf",
       "/layouts/0/silo_radius_m",
       "1e999",
       {"number overflow parsing '1e999'", "give a finite number"}},
      {"silo_radius_negative",
       "/layouts/0/silo_radius_m",
       "-1",
       {"expected a number in [0, 1000]"}},
      {"sensor_r_inf",
       "/layouts/0/sensors/0/r_m",
       "1e999",
       {"number overflow parsing '1e999'", "give a finite number"}},
      {"sensor_theta_huge",
       "/layouts/0/sensors/0/theta_deg",
       "1e300",
       {"expected a number in [-360, 360]"}},
      {"capacity_height_inf",
       "/capacity_height_m",
       "1e999",
       {"number overflow parsing '1e999'", "give a finite number"}},
      {"install_gate_huge", "/install_gate_theta_deg", "1e30", {"[-360, 360]"}},
      {"min_spacing_negative", "/constraints/min_spacing_m", "-1", {"[0, 2000]"}},
      {"bootstrap_huge",
       "/validation/bootstrap_draws",
       "1e12",
       {"expected an integer in [0, 1000000000]"}},
      {"folds_negative", "/validation/folds", "-1", {"expected an integer"}},
      {"chosen_sensors_fraction", "/validation/chosen_sensors", "1.5", {"expected an integer"}},
      {"frame_stride_zero", "/settings/frame_stride", "0", {"expected an integer in [1,"}},
      {"frame_stride_huge", "/settings/frame_stride", "1e20", {"expected an integer"}},
      {"pod_modes_fraction", "/settings/pod_modes", "2.5", {"expected an integer"}},
      {"seed_negative", "/settings/seed", "-1", {"expected a number in [0,"}},
      {"noise_sigma_inf",
       "/settings/noise_sigma_m",
       "1e999",
       {"number overflow parsing '1e999'", "give a finite number"}},
      {"gate_angle_count_huge", "/settings/gate_angle_count", "1e15", {"expected an integer"}},
  };
  // Past a double, nlohmann names the text but not the key: the message gives its line.
  const auto where = [](const JsonValue& j) {
    return j.literal == "1e999" ? std::string("at line ") : j.pointer;
  };
  for (const JsonValue& j : layout_values) {
    std::vector<std::string> message = {"layouts.json", where(j)};
    message.insert(message.end(), j.message.begin(), j.message.end());
    v.push_back(
        {.name = "silent_layouts_json_" + j.name,
         .fixtures = {"tiny.surfaces.h5", "layouts.json"},
         .setup =
             [j](const std::string& dir) { set_json(dir + "/layouts.json", j.pointer, j.literal); },
         .args = "evaluate tiny.surfaces.h5 --layout layouts.json",
         .message = message,
         .unchanged = {"layouts.json"},
         .timeout_s = 20});
  }
  const std::vector<JsonValue> error_values = {
      {"capacity_inf",
       "/models/0/capacity_m3",
       "1e999",
       {"number overflow parsing '1e999'", "give a finite number"}},
      {"optimism_below_one", "/models/0/optimism_factor", "0.5", {"[1, 1e+06]"}},
      {"offset_inf",
       "/models/0/subsets/0/offset_m3",
       "1e999",
       {"number overflow parsing '1e999'", "give a finite number"}},
      {"weight_huge", "/models/0/subsets/0/weights_m2/0", "1e200", {"[-1e+12, 1e+12]"}},
      {"version_fraction", "/version", "1.5", {"expected an integer"}},
      {"residual_inf",
       "/models/0/subsets/0/residual/0",
       "1e999",
       {"number overflow parsing '1e999'", "give a finite number"}},
  };
  for (const JsonValue& j : error_values) {
    std::vector<std::string> message = {"layouts.errors.json", where(j)};
    message.insert(message.end(), j.message.begin(), j.message.end());
    v.push_back({.name = "silent_errors_json_" + j.name,
                 .fixtures = {"layouts.json", "layouts.errors.json", "readings.csv", "silo.toml"},
                 .setup =
                     [j](const std::string& dir) {
                       set_json(dir + "/layouts.errors.json", j.pointer, j.literal);
                     },
                 .args = "inventory --layout layouts.json --readings readings.csv --silo "
                         "silo.toml -o inv.csv",
                 .message = message,
                 .unchanged = {"layouts.errors.json"},
                 .absent = {"inv.csv"},
                 .timeout_s = 20});
  }

  // LAMMPS dumps: a huge count, non-finite or huge values, damaged frames, a huge line.
  v.push_back(
      dump_case("crash_dump_atoms_1e15", dump_frame(1000000000000000L, kBox, kAtom, 3),
                {"bad.dump:4", "NUMBER OF ATOMS 1000000000000000", "more than the 50000000"}));
  v.push_back(dump_case("crash_dump_atoms_overflow",
                        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n99999999999999999999999\n",
                        {"bad.dump:4", "is not a count"}));
  v.push_back(dump_case("crash_dump_atoms_negative", dump_frame(-5, kBox, kAtom, 0),
                        {"bad.dump:4", "is not a count"}));
  v.push_back(dump_case("silent_dump_box_nan", dump_frame(3, "nan 0.5\n-0.5 0.5\n0 1.5\n", kAtom),
                        {"bad.dump:6", "BOX BOUNDS", "finite numbers lo <= hi"}));
  v.push_back(dump_case("silent_dump_box_inf", dump_frame(3, "-0.5 0.5\n-inf inf\n0 1.5\n", kAtom),
                        {"bad.dump:7", "BOX BOUNDS", "finite"}));
  v.push_back(dump_case("silent_dump_box_huge",
                        dump_frame(3, "-0.5 0.5\n-0.5 0.5\n0 1e300\n", kAtom),
                        {"bad.dump:8", "within 1e+06 m"}));
  v.push_back(dump_case("silent_dump_box_reversed",
                        dump_frame(3, "0.5 -0.5\n-0.5 0.5\n0 1.5\n", kAtom),
                        {"bad.dump:6", "lo <= hi"}));
  v.push_back(dump_case("silent_dump_position_nan", dump_frame(3, kBox, "1 1 nan 0 0.1 0.02"),
                        {"bad.dump:10", "column 'x'", "nan"}));
  v.push_back(dump_case("silent_dump_position_inf", dump_frame(3, kBox, "1 1 0.1 inf 0.1 0.02"),
                        {"bad.dump:10", "column 'y'", "inf"}));
  v.push_back(dump_case("silent_dump_position_huge", dump_frame(3, kBox, "1 1 0.1 0 1e300 0.02"),
                        {"bad.dump:10", "column 'z'", "more than 1e+06 m", "units si"}));
  v.push_back(dump_case("silent_dump_radius_huge", dump_frame(3, kBox, "1 1 0.1 0 0.1 1e12"),
                        {"bad.dump:10", "column 'radius'", "more than 1e+06 m"}));
  v.push_back(dump_case("silent_dump_radius_nan", dump_frame(3, kBox, "1 1 0.1 0 0.1 nan"),
                        {"bad.dump:10", "column 'radius'"}));
  v.push_back(dump_case("loss_dump_truncated_frame", dump_frame(5, kBox, kAtom, 2),
                        {"bad.dump:1", "ends inside the frame", "--allow-truncated"}));
  v.push_back(dump_case("strict_dump_time_nan", "ITEM: TIME\nnan\n" + dump_frame(3, kBox, kAtom),
                        {"bad.dump:2", "not a finite number"}));
  v.push_back({.name = "strict_dump_line_over_16_mib",
               .setup =
                   [](const std::string& dir) {
                     put_text(dir + "/bad.dump",
                              "ITEM: TIMESTEP\n" + std::string((std::size_t{16} << 20) + 10, '7') +
                                  "\n");
                   },
               .args = "import bad.dump -o run.h5 -q",
               .message = {"bad.dump:2", "longer than 16 MiB"},
               .absent = {"run.h5"},
               .timeout_s = 20});
  v.push_back({.name = "ok_dump_box_at_the_coordinate_limit",
               .setup =
                   [](const std::string& dir) {
                     put_text(dir + "/ok.dump",
                              dump_frame(3, "-1e6 1e6\n-0.5 0.5\n0 1.5\n", "1 1 0.1 0 0.1 0.02"));
                   },
               .args = "import ok.dump -o run.h5 -q",
               .exit_code = 0,
               .unchanged = {"ok.dump"},
               .timeout_s = 20,
               .check = [](const std::string& dir,
                           const RunResult&) { EXPECT_TRUE(fs::exists(dir + "/run.h5")); }});
  v.push_back({.name = "ok_import_dump_fixture",
               .fixtures = {"dump.lammps"},
               .args = "import dump.lammps -o run.h5 -q --silo-diameter 1000 --silo-height 1000 "
                       "--timestep-s 1000",
               .exit_code = 0,
               .unchanged = {"dump.lammps"},
               .timeout_s = 20});
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Text, text_cases());

}  // namespace silosense::test
