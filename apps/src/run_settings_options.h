#pragma once
// The option blocks that several commands share, bound directly to the library's option structs
// (optimize::RunSettings, optimize::SearchOptions, optimize::MountConstraints), so that every
// default lives in one place: the struct's default member initialisers. `--help` shows them.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "number_options.h"
#include "silosense/optimize/run_settings.h"
#include "silosense/optimize/search.h"

namespace silosense::app {

// Which RunSettings options a command takes beyond the estimator and sensor-model ones
// (--estimator, --objective, --silo-height, --repose-deg, --ridge, --pod-modes, --tin-wall,
// --sensor, --footprint, --beam-deg, --mount-height, --noise-sigma, --noise-bias, --seed,
// --frame-stride, --threads), which every command given a RunSettings takes.
struct RunSettingsOptionSet {
  bool scale = true;        // --scale
  bool gate_angles = true;  // --gate-angles, --gate-angle-count
  bool mount = false;       // --clearance, --spacing (RunSettings::clearance, spacing)
  bool robust = false;      // --robust, --mount-tolerance
  std::string seed_help = "Seed of the sensor noise";
};

void add_run_settings_options(CLI::App& cmd, optimize::RunSettings& settings,
                              const RunSettingsOptionSet& which = {});
// Each "x,y,r" of --forbid as a zone; throws io::InputError naming a bad one.
std::vector<optimize::ForbiddenZone> forbidden_zones(const std::vector<std::string>& texts);

// --sensors "3" or "1-4": a count beyond kMaxSensors is refused (a malformed text is left to
// optimize::parse_sensor_range, whose message shows the form).
CLI::Validator sensor_count_limit();
// --layout NAME: random:N with N beyond kMaxRandomLayouts is refused.
CLI::Validator random_layout_limit();

// Search sizes: each bounds how long a command runs. The search has two dimensions per sensor and
// its budget grows with them; a roof rarely carries more than a dozen sensors.
inline constexpr int kMaxSensors = 32;
inline constexpr int kMaxGateAngleCount = 360;  // one per degree
inline constexpr int kMaxBootstrapDraws = 100000;
inline constexpr int kMaxRandomLayouts = 100000;  // random:N of evaluate
inline constexpr std::int64_t kMaxFrameStride = 1000000;

// The search options of `optimize`. The ones given as text (sensor range, algorithm names,
// forbidden zones) start as the text of SearchOptions' defaults and are parsed by
// search_options(), so that bad input is an io::InputError (exit 2) naming the option.
struct SearchArgs {
  optimize::SearchOptions options;
  std::string sensors = sensor_range_text(options);
  std::string global = optimize::algorithm_name(options.global);
  std::string local = optimize::algorithm_name(options.local);
  std::vector<std::string> forbidden;

  // "1-4", or "3" when min and max agree.
  static std::string sensor_range_text(const optimize::SearchOptions& o);
};

// --sensors, --global, --local, --global-restarts, --global-evaluations, --local-evaluations,
// --random-starts, --symmetry and --forbid (clearance and spacing are RunSettings': they need the
// silo, resolved by prepare_run into PreparedRun::constraints).
void add_search_options(CLI::App& cmd, SearchArgs& args);
// The options with the text ones parsed in; throws io::InputError.
optimize::SearchOptions search_options(const SearchArgs& args);

// The settings a layouts file was made with, taken over into `settings` so that a layout is
// judged as it was optimised: an option given on the command line that differs from the file's
// is an io::InputError naming both values (drop the option, or re-optimise).
void apply_layout_file_settings(const CLI::App& cmd, const optimize::RunSettings& file,
                                const std::string& file_name, optimize::RunSettings& settings);

// --threads of the commands that run the DEM (simulate, calibrate, demo): 0 keeps the scenario's
// run.threads (whose own default, 0, is all cores).
void add_dem_threads_option(CLI::App& cmd, int& threads,
                            const std::string& what = "OpenMP threads");

}  // namespace silosense::app
