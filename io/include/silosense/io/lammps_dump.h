#pragma once
// LAMMPS / LIGGGHTS text dumps ("dump custom" and "dump atom", plain or gzip) read as snapshot
// frames, so that runs too large for our engine enter the chain at surface/ (DESIGN.md, "Scale
// beyond one machine"). Sections understood: ITEM: TIMESTEP, TIME, UNITS, NUMBER OF ATOMS,
// BOX BOUNDS (orthogonal or triclinic), ATOMS with its columns in any order.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "silosense/io/snapshot.h"

namespace silosense::io {

// What a dump may hold, checked as it is read so that a damaged file is refused, naming its file
// and line, before anything is allocated for it. 50 million grains (some 5 GB a frame) is past
// the largest LIGGGHTS silo runs; coordinates and box bounds stay within 1000 km of the origin
// (SI units; a dump in mm of a 100 m silo is still inside), and a line within 16 MiB (an atom
// line with some 100,000 columns).
inline constexpr std::size_t kMaxDumpAtoms = 50'000'000;
inline constexpr double kMaxDumpCoordinateM = 1e6;
inline constexpr std::size_t kMaxDumpLineBytes = std::size_t{16} << 20;

// Where one timestep sits in a dump; found by LammpsDumpReader's first pass over the files.
struct DumpFrameInfo {
  std::size_t file_index = 0;  // into LammpsDumpReader::paths()
  std::size_t line = 0;        // 1-based line of its first ITEM: header line
  std::int64_t timestep = 0;
  std::optional<double> time_s;  // from "ITEM: TIME" (dump_modify time yes), when present
  std::size_t atom_count = 0;
  std::array<double, 6> box{};  // xlo xhi ylo yhi zlo zhi (for a triclinic box, its bounds)
  bool has_box = false;
  bool triclinic = false;
  std::vector<std::string> columns;  // names after "ITEM: ATOMS"
  std::int64_t data_offset = 0;      // uncompressed byte offset of the first atom line
  std::size_t data_line = 0;         // its 1-based line number
};

// One timestep as the dump has it: positions in the dump's own frame and units.
struct DumpFrame {
  DumpFrameInfo info;
  std::vector<std::int64_t> id;
  std::vector<Vec3> position;          // x y z, else xu yu zu, else scaled xs ys zs × box
  std::vector<double> radius;          // radius, or diameter / 2
  std::vector<Vec3> velocity;          // zero when the dump has no vx vy vz
  std::vector<Vec3> angular_velocity;  // zero when the dump has no omegax omegay omegaz
  std::vector<double> mass;            // 'mass', or 'density' × sphere volume; else empty
  std::size_t size() const { return id.size(); }
};

struct DumpReadOptions {
  // A dump cut off inside a frame (a killed run) is an input error unless this is set, in
  // which case the incomplete frame is dropped with a note.
  bool allow_truncated = false;
};

// Reads a set of dump files as one run. The constructor scans every file once (headers, atom
// counts, structure) and throws InputError listing the problems of all files together, each
// naming file:line and the fix. Frames are ordered by timestep across files; a timestep that
// occurs twice (a restarted run, a file given twice) keeps its first occurrence, with a note.
class LammpsDumpReader {
 public:
  explicit LammpsDumpReader(std::vector<std::string> paths, DumpReadOptions options = {});
  ~LammpsDumpReader();
  LammpsDumpReader(const LammpsDumpReader&) = delete;
  LammpsDumpReader& operator=(const LammpsDumpReader&) = delete;

  const std::vector<std::string>& paths() const;
  const std::vector<DumpFrameInfo>& frames() const;
  std::size_t frame_count() const { return frames().size(); }
  // What the scan skipped or dropped (duplicate timesteps, truncated frames), for the user.
  const std::vector<std::string>& notes() const;
  // Parses frame `index` (in timestep order). InputError naming file:line for a non-numeric or
  // non-finite value, a short line, a non-positive radius or a repeated id.
  DumpFrame read(std::size_t index);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct DumpImportOptions {
  // Time of a frame = timestep × timestep_s. Unset: the dump's ITEM: TIME when it has one,
  // else timestep × 1 s.
  std::optional<double> timestep_s;
  // Added to every position, e.g. to bring the silo axis to x = y = 0 and the floor to z = 0.
  Vec3 shift_m{0.0, 0.0, 0.0};
  // Grain density [kg/m^3] for dumps without a mass or density column (a LIGGGHTS deck written
  // by silosense export dumps radii only): mass = density x sphere volume. A dump's own column
  // wins. Unset: such a dump has no masses.
  std::optional<double> density_kg_m3;
  DumpReadOptions read;
  // Called after each frame written: (frames done, frames total).
  std::function<void(std::size_t, std::size_t)> progress;
};

struct DumpImportSummary {
  std::size_t frame_count = 0;
  std::int64_t first_timestep = 0;
  std::int64_t last_timestep = 0;
  std::size_t first_particle_count = 0;
  std::size_t last_particle_count = 0;
  bool has_mass = false;
  // Particles of the first frame whose centre lies outside the wall (when info.silo is set):
  // a hint that the axis or the diameter is wrong.
  std::size_t first_frame_outside_wall = 0;
  std::vector<std::string> notes;
};

// Converts dumps into the snapshot file `out_path` described by `info` (its silo, if any, in
// the shifted frame). Each frame gets a history sample: time, step, particles inside and, when
// the dump has masses, mass inside and kinetic energy (translational + rotational, solid
// spheres); quantities a dump does not carry are NaN (contacts: -1). discharged_mass_kg is the
// drop of the total particle mass below its running peak (LIGGGHTS deletes discharged grains),
// 0 without masses. On failure the partial output file and its sidecar are removed.
DumpImportSummary import_lammps_dumps(const std::vector<std::string>& dump_paths,
                                      const std::string& out_path, const RunInfo& info,
                                      const DumpImportOptions& options);

}  // namespace silosense::io
