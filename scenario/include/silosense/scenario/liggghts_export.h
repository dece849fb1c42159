#pragma once
// A silo discharge handed to LIGGGHTS-PUBLIC 3.8 (docs/scale-out.md, "LIGGGHTS"): a settled bed
// (a frame of a run file) becomes a LIGGGHTS data file, the floor with its gates cut out an STL
// mesh (each gate still closed at the bed's time its own mesh, removed when the gate opens), and
// an input deck with silosense's contact law, pair parameters combined as dem/ combines them,
// the same time step, gate opening times and frame interval. `silo_discharge_system` is the same
// discharge in our own engine, so that the two codes start from one state.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "silosense/dem/system_spec.h"
#include "silosense/io/snapshot.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::scenario {

// The contact models LIGGGHTS can run as silosense does (hooke/stiffness with tangential history,
// optionally rolling_friction epsd; the same Ai et al. 2011 law).
inline constexpr const char* kLiggghtsModels = "linear_pfc, linear_pfc+rolling_epsd";

struct LiggghtsExportOptions {
  double time_step_s = 0.0;    // 0: the engine's step for the discharge system (run.time_step_s)
  double run_time_s = 0.0;     // simulated time from the bed; 0: to discharge.max_time_s
  double frame_every_s = 0.0;  // 0: discharge.snapshot_every_s (kDefaultFrameEveryS when unset)
  // Grains are typed by radius class so that LIGGGHTS' per-type-pair damping (gamma per unit
  // effective mass) follows silosense's per-contact c = 2 beta sqrt(m* k): with 16 classes over
  // radii spanning 1.5x a contact's damping is within about 2 % of ours.
  int size_classes = 16;
};
inline constexpr double kDefaultFrameEveryS = 0.1;

// Per atom-type-pair parameters, row-major over types 1..types (the last type is the walls);
// the wall-wall entries are unused by LIGGGHTS (stiffness: the grain-wall value, damping 0).
struct LiggghtsPairTable {
  int types = 0;
  std::vector<double> kn, kt, gamman, gammat, friction;   // N/m, N/m, 1/s, 1/s, -
  std::vector<double> rolling_friction, rolling_damping;  // empty without rolling_epsd
  std::vector<double> class_mass_kg;  // mean grain mass of each radius class (types 1..types-1)
  double at(const std::vector<double>& m, int type_a, int type_b) const {
    return m[static_cast<std::size_t>((type_a - 1) * types + (type_b - 1))];
  }
};

struct LiggghtsFile {
  std::string name;  // relative to the export folder
  std::string text;
};

struct LiggghtsExport {
  std::vector<LiggghtsFile> files;  // data.silo, in.silo, floor.stl, gate_NAME.stl
  LiggghtsPairTable pairs;
  double time_step_s = 0.0;
  std::int64_t first_step = 0;  // the bed's time / dt: LIGGGHTS' time = step x dt as ours
  std::int64_t last_step = 0;
  std::int64_t dump_every_steps = 0;
  std::size_t grains = 0;
  std::vector<std::string> notes;  // what the user should know (closed gates, defaults taken)
};

// The discharge of `bed` in our engine: its grains (fill material, spins kept, no contact
// history), the silo walls, no local damping, the gates open whose open_time_s <= bed.time_s
// (the others closed; the caller opens them at their times), time step `time_step_s` (0: the
// scenario's). Throws io::InputError for a bed that does not fit the scenario.
dem::SystemSpec silo_discharge_system(const SiloScenario& scenario, const io::Frame& bed,
                                      double time_step_s = 0.0);
// z below which a discharged grain leaves (ours and LIGGGHTS' box bottom): floor - 4 r_max.
double silo_exit_z(const SiloScenario& scenario);

// Builds the files. `source` names where the bed came from (for the headers). Throws
// io::InputError naming the key and the fix for what LIGGGHTS cannot run as silosense does.
LiggghtsExport export_liggghts(const SiloScenario& scenario, const io::Frame& bed,
                               const std::string& source, const LiggghtsExportOptions& options);

// Writes the files into `dir` (created; each file written whole) and an empty dump/ folder.
void write_liggghts_export(const LiggghtsExport& files, const std::string& dir);

// The floor as STL text: the square [-half, half]^2 at height z with the convex CCW `holes` cut
// out, triangulated conformally (vertical slabs through every hole vertex, each free trapezoid
// fanned from its centre), normals up. Throws io::InputError when holes overlap or leave the
// square.
std::string floor_stl(const std::string& solid, double half, double z,
                      const std::vector<std::vector<std::array<double, 2>>>& holes);
// A convex CCW polygon at height z as STL text, fanned from its centroid.
std::string polygon_stl(const std::string& solid, double z,
                        const std::vector<std::array<double, 2>>& outline);

}  // namespace silosense::scenario
