// silosense import: LAMMPS/LIGGGHTS text dumps -> snapshot file, so that runs from a peer
// engine (a silo too large for ours) enter the chain at surface/ like our own runs.
#include <fmt/core.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string_view>

#include "command.h"
#include "number_options.h"
#include "silo_scenario_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/lammps_dump.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/version.h"

namespace silosense::app {

namespace {

constexpr std::size_t kListedSources = 20;  // scenario text lists at most this many dumps

struct ImportArgs {
  std::vector<std::string> dumps;
  std::string output;
  double silo_diameter_m = 0.0;
  double silo_height_m = 0.0;
  std::string silo_axis;
  double floor_z_m = 0.0;
  double timestep_s = 1.0;
  std::string name;
  std::string scenario;
  bool allow_truncated = false;
  bool quiet = false;
  // Kept to tell "given" from "left at its default" after parsing.
  CLI::Option* diameter_opt = nullptr;
  CLI::Option* height_opt = nullptr;
  CLI::Option* axis_opt = nullptr;
  CLI::Option* floor_opt = nullptr;
  CLI::Option* timestep_opt = nullptr;
};

bool given(const CLI::Option* o) { return o != nullptr && o->count() > 0; }

bool parse_number(std::string_view s, double& v) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  if (s.size() > 1 && s.front() == '+') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && p == s.data() + s.size() && std::isfinite(v);
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec) &&
         std::filesystem::equivalent(a, b, ec);
}

std::string provenance(const ImportArgs& a, const io::Vec3& shift) {
  std::string text =
      fmt::format("# imported by {} from LAMMPS/LIGGGHTS dumps:\n", io::version_string());
  for (std::size_t i = 0; i < a.dumps.size() && i < kListedSources; ++i)
    text += fmt::format("#   {}\n", a.dumps[i]);
  if (a.dumps.size() > kListedSources)
    text += fmt::format("#   ... and {} more files\n", a.dumps.size() - kListedSources);
  text += given(a.timestep_opt)
              ? fmt::format("# time = timestep x {:g} s\n", a.timestep_s)
              : "# time = the dump's ITEM: TIME where present, else timestep x 1 s\n";
  if (shift != io::Vec3{0.0, 0.0, 0.0})
    text += fmt::format(
        "# positions shifted by ({:g}, {:g}, {:g}) m: silo axis at x = y = 0, "
        "floor at z = 0\n",
        shift[0], shift[1], shift[2]);
  return text;
}

int run_import(const ImportArgs& a) {
  io::Problems problems;
  const bool has_diameter = given(a.diameter_opt), has_height = given(a.height_opt);
  if (has_diameter != has_height)
    problems.add("--silo-diameter and --silo-height go together: give both (metres) or neither");
  if (has_diameter && !(a.silo_diameter_m > 0.0 && std::isfinite(a.silo_diameter_m)))
    problems.add(
        fmt::format("--silo-diameter {} must be a positive length in metres", a.silo_diameter_m));
  if (has_height && !(a.silo_height_m > 0.0 && std::isfinite(a.silo_height_m)))
    problems.add(
        fmt::format("--silo-height {} must be a positive length in metres", a.silo_height_m));
  io::Vec3 shift{0.0, 0.0, 0.0};
  if (given(a.axis_opt)) {
    const auto comma = a.silo_axis.find(',');
    double x = 0.0, y = 0.0;
    if (comma == std::string::npos ||
        !parse_number(std::string_view(a.silo_axis).substr(0, comma), x) ||
        !parse_number(std::string_view(a.silo_axis).substr(comma + 1), y))
      problems.add(
          fmt::format("--silo-axis '{}' should be two numbers X,Y: where the silo axis "
                      "is in the dump's frame, in metres (e.g. --silo-axis 0.5,0.5)",
                      a.silo_axis));
    shift[0] = -x;
    shift[1] = -y;
  }
  if (given(a.floor_opt)) {
    if (!std::isfinite(a.floor_z_m)) problems.add("--floor-z must be a finite height in metres");
    shift[2] = -a.floor_z_m;
  }
  if (given(a.timestep_opt) && !(a.timestep_s > 0.0 && std::isfinite(a.timestep_s)))
    problems.add(fmt::format("--timestep-s {} must be positive: the dump's time step in seconds",
                             a.timestep_s));
  const auto out_dir = std::filesystem::path(a.output).parent_path();
  if (!out_dir.empty() && !std::filesystem::is_directory(out_dir))
    problems.add(fmt::format("-o {}: the folder {} does not exist; create it first", a.output,
                             out_dir.string()));
  for (const auto& d : a.dumps)
    if (same_file(d, a.output))
      problems.add(
          fmt::format("-o {} is one of the input dumps; choose another output name", a.output));
  if (!a.scenario.empty() && has_diameter)
    problems.add(
        "--scenario gives the silo and its gates; leave out --silo-diameter and --silo-height");
  problems.throw_if_any();

  io::RunInfo info;
  info.scenario_name = a.name.empty() ? std::filesystem::path(a.output).stem().string() : a.name;
  info.scenario_text = provenance(a, shift);
  info.tool_version = io::version_string();
  io::DumpImportOptions options;
  if (!a.scenario.empty()) {
    // The run as if our engine had made it: the scenario's name, text, silo with its gates and
    // materials; masses from the fill material where the dump has none. A deck written by
    // silosense export keeps the silo frame, so no shift is needed.
    const auto s = read_silo_scenario(a.scenario, "--scenario");
    io::RunInfo own = scenario::silo_run_info(s);
    own.scenario_text = info.scenario_text + own.scenario_text;
    if (!a.name.empty()) own.scenario_name = a.name;
    info = own;
    for (const auto& m : s.system.materials)
      if (m.name == s.silo.fill.material) options.density_kg_m3 = m.density;
    if (!given(a.timestep_opt)) {
      if (!s.system.run.time_step_s)
        throw io::InputError(fmt::format(
            "--scenario {}: its run.time_step_s is \"auto\", so the dump's time step is not "
            "known; give --timestep-s (the deck's timestep line; silosense export prints it)",
            a.scenario));
      options.timestep_s = *s.system.run.time_step_s;
    }
  }
  if (has_diameter) {
    io::SiloGeometry silo;
    silo.radius_m = 0.5 * a.silo_diameter_m;
    silo.height_m = a.silo_height_m;
    silo.floor_z_m = 0.0;  // dump z = 0, or --floor-z moved there
    info.silo = silo;
  }

  if (given(a.timestep_opt)) options.timestep_s = a.timestep_s;
  options.shift_m = shift;
  options.read.allow_truncated = a.allow_truncated;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_report = start;
  if (!a.quiet)
    options.progress = [&](std::size_t done, std::size_t total) {
      const auto now = Clock::now();
      if (done == total || now - last_report < std::chrono::seconds(2)) return;
      last_report = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double rate = static_cast<double>(done) / elapsed;
      fmt::print(stderr, "import: {}/{} frames, {:.1f} frames/s, ETA {:.0f} s\n", done, total, rate,
                 static_cast<double>(total - done) / rate);
    };

  const auto s = io::import_lammps_dumps(a.dumps, a.output, info, options);
  for (const auto& note : s.notes) fmt::print(stderr, "note: {}\n", note);
  if (info.silo && s.first_frame_outside_wall > 0)
    fmt::print(stderr,
               "warning: {} of the {} particles of the first frame lie outside the wall "
               "(r > {:g} m from the axis); is the axis where --silo-axis says, and the "
               "diameter right?\n",
               s.first_frame_outside_wall, s.first_particle_count, info.silo->radius_m);
  if (!a.quiet)
    fmt::print("wrote {} and {}: {} frames, timesteps {}..{}, {} -> {} particles{}\n", a.output,
               io::xdmf_path_for(a.output), s.frame_count, s.first_timestep, s.last_timestep,
               s.first_particle_count, s.last_particle_count,
               s.has_mass ? "" : " (no mass or density column: discharged mass left at 0)");
  return kExitOk;
}

}  // namespace

void add_import_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand(
      "import", "Convert LAMMPS/LIGGGHTS text dumps (plain or .gz) into a snapshot file");
  cmd->footer(
      "Reads ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS blocks; the ATOMS columns may "
      "come in any order and need id, x y z (or xu yu zu, xs ys zs) and radius (or diameter); vx "
      "vy vz and omegax omegay omegaz are optional (zero when absent); mass or density give "
      "masses, and then discharged mass = the drop of the total mass below its peak (LIGGGHTS "
      "deletes discharged grains; 0 without masses). Frames of all files are sorted by timestep; a "
      "repeated timestep keeps its first "
      "occurrence. Units are taken as SI (LIGGGHTS 'units si').");
  auto args = std::make_shared<ImportArgs>();
  cmd->add_option("dumps", args->dumps, "Dump files (text or gzip), in any order")->required();
  cmd->add_option("-o,--output", args->output, "Snapshot file to write (RUN.h5; RUN.xmf beside)")
      ->required();
  args->diameter_opt = cmd->add_option("--silo-diameter", args->silo_diameter_m,
                                       "Silo inner diameter in m (with --silo-height: writes "
                                       "/silo)")
                           ->check(number_in(length_rule(true)));
  args->height_opt = cmd->add_option("--silo-height", args->silo_height_m, "Silo wall height in m")
                         ->check(number_in(length_rule(true)));
  args->axis_opt = cmd->add_option("--silo-axis", args->silo_axis,
                                   "X,Y of the silo axis in the dump's frame (m); positions are "
                                   "shifted so that the axis is at x = y = 0");
  args->floor_opt = cmd->add_option("--floor-z", args->floor_z_m,
                                    "z of the silo floor in the dump's frame (m); positions are "
                                    "shifted so that the floor is at z = 0")
                        ->check(number_in(kDumpCoordinateRule));
  args->timestep_opt =
      cmd->add_option(
             "--timestep-s", args->timestep_s,
             "Time step of the dumped run in s: frame time = timestep x this (default 1; when not "
             "given, a dump's ITEM: TIME is used where present)")
          ->check(number_in({0.0, 1e3, true, "s", "a DEM time step"}));
  cmd->add_option("--scenario", args->scenario,
                  "Silo scenario of the run (e.g. exported by silosense export liggghts): the "
                  "silo, gates and materials are stored as for our own runs, masses come from "
                  "the fill material, and the time step from run.time_step_s unless "
                  "--timestep-s is given");
  cmd->add_option("--name", args->name, "Scenario name stored in the file (default: -o's stem)");
  cmd->add_flag("--allow-truncated", args->allow_truncated,
                "Drop a frame cut off at the end of a dump (a killed run) instead of failing");
  cmd->add_flag("-q,--quiet", args->quiet, "No progress or summary (warnings still shown)");
  cmd->callback([&action, args] { action = [args] { return run_import(*args); }; });
}

}  // namespace silosense::app
