#pragma once
// Filling, settling and discharge of a flat-bottom silo: the scenario the toolkit exists for.
// Writes frames and history through io::SnapshotWriter; times in frames count from the moment
// the gates open (the settled bed is frame 0 at t = 0).
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "silosense/dem/system_spec.h"
#include "silosense/io/snapshot.h"
#include "silosense/scenario/silo_spec.h"

namespace silosense::io {
class SnapshotWriter;
struct Checkpoint;
}  // namespace silosense::io

namespace silosense::scenario {

// A silo scenario file: the engine's settings and materials plus the silo part.
struct SiloScenario {
  std::string name;
  std::string text;        // the scenario file as written, stored in the run file
  dem::SystemSpec system;  // materials and run settings; particles and walls come from the silo
  SiloSpec silo;
};

enum class SiloPhase { kFill, kSettle, kDischarge, kDone };

struct SiloProgress {
  SiloPhase phase = SiloPhase::kFill;
  double phase_time_s = 0.0;   // simulated time in this phase
  double phase_limit_s = 0.0;  // the phase's maximum simulated time
  std::size_t particles = 0;
  double discharged_fraction = 0.0;
  double mechanical_ratio = 0.0;
  double particle_steps_per_s = 0.0;  // throughput so far
  double wall_time_s = 0.0;           // since the run started
  double eta_s = -1.0;                // wall seconds to the phase's limit; < 0 when unknown
};

// Wall seconds to a phase's limit at the rate this process has made: `wall_s` spent on
// `simulated_s` of the phase since the process started it (a resumed run counts only its own
// part, not the phase time it inherited). < 0 when there is no rate yet or nothing is left.
double phase_eta_s(double wall_s, double simulated_s, double phase_time, double limit);

struct SiloRunOptions {
  int threads = 0;  // 0: the scenario's run.threads
  std::function<void(const SiloProgress&)> progress;
  double progress_every_s = 2.0;  // wall-clock seconds between progress calls
  // Checkpoints: with a path and a period, the whole run state is written there (atomically)
  // when the fill ends and then every `checkpoint_every_s` wall-clock seconds of settling and
  // discharge; `checkpoint_texts` are stored with it (the caller's own notes, e.g. file paths).
  std::string checkpoint_path;
  double checkpoint_every_s = 0.0;
  std::map<std::string, std::string> checkpoint_texts;
  // Continue the run held by this checkpoint instead of starting one: `writer` must be the run
  // file it belongs to, opened with SnapshotWriter::Mode::kAppend. The result is the same, bit
  // for bit, as that of an uninterrupted run.
  const io::Checkpoint* resume = nullptr;
};

enum class DischargeEnd { kEmptied, kStopFraction, kMaxTime, kJammed, kStalled };
const char* to_string(DischargeEnd end);

struct SiloRunSummary {
  std::size_t particles_generated = 0;
  double radius_scale = 1.0;  // final radii / the scenario's radii (radius expansion)
  double fill_time_s = 0.0;   // simulated
  double fill_wall_s = 0.0;   // wall-clock seconds the fill took (0: from a checkpoint without it)
  double fill_particle_steps = 0.0;  // grain steps of the fill, summed over its engines
  double settle_time_s = 0.0;        // simulated, to the settling criterion
  std::int64_t settle_steps = 0;
  bool settled = false;  // the criterion was met within settle.max_time_s
  double settled_mechanical_ratio = 0.0;
  double bed_height_m = 0.0;  // top of the settled bed (highest grain top)
  double bed_porosity = 0.0;  // bulk porosity under the settled bed's mean height
  double initial_mass_kg = 0.0;
  double discharged_mass_kg = 0.0;
  double discharge_time_s = 0.0;
  DischargeEnd end = DischargeEnd::kMaxTime;
  double mean_flow_rate_kg_s = 0.0;  // over the steady middle of the discharge
  std::size_t frames = 0;
  std::int64_t total_steps = 0;
  double wall_time_s = 0.0;
  std::string message;  // one line a user can read
};

// Parses a silo scenario from TOML text (the generic [run] and [material.NAME] keys plus
// [silo], [[gate]], [fill], [settle], [discharge]); throws io::InputError with every problem.
SiloScenario parse_silo_scenario(const std::string& text, const std::string& path);

// The silo's walls: the cylinder "wall" up to `top_z` and the "floor" with one hole per gate,
// named as the gate (closed until the gate opens).
std::vector<dem::WallSpec> silo_walls(const SiloScenario& scenario, double top_z);

// The run file's self-description: scenario name and text, silo geometry, materials.
io::RunInfo silo_run_info(const SiloScenario& scenario);

// Runs fill, settle and discharge, writing frames and history into `writer`.
// With options.resume, continues a checkpointed run.
SiloRunSummary run_silo(const SiloScenario& scenario, io::SnapshotWriter& writer,
                        const SiloRunOptions& options = {});

}  // namespace silosense::scenario
