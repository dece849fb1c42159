#pragma once
// The surface file (HDF5; layout in docs/surface.md): per frame the height grid with its origin
// and spacing, NaN outside the wall, the reference volume, the silo radius and the scenario name;
// and the silo geometry of the run (/silo, as in the snapshot file). Written by `silosense volume
// -o`, read by optimize/ and `silosense sensors`.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "silosense/io/height_field.h"
#include "silosense/io/snapshot.h"
#include "silosense/surface/frame_volume.h"

namespace silosense::surface {

inline constexpr const char* kSurfaceFormat = "silosense-surfaces";
inline constexpr int kSurfaceVersion = 1;

class SurfaceWriter {
 public:
  // Writes PATH.part and renames it to `path` once complete (close(), or the destructor when no
  // exception is unwinding), so a failed run never leaves half a file where a good one was.
  // Throws io::RuntimeFailure "<path>: cannot <what> (<reason>)" when the file cannot be
  // written; the .part file is removed then. `silo`, the geometry of the source run, goes to
  // /silo and /silo/gates/NNN (omitted when absent).
  SurfaceWriter(const std::string& path, const std::string& scenario_name,
                const std::string& source_run,
                const std::optional<io::SiloGeometry>& silo = std::nullopt);
  ~SurfaceWriter();
  SurfaceWriter(const SurfaceWriter&) = delete;
  SurfaceWriter& operator=(const SurfaceWriter&) = delete;

  // Appends /frames/NNNNNN and flushes, so a killed run leaves every written frame readable.
  void write_frame(const io::HeightField& field, const FrameVolume& volume);
  std::size_t frame_count() const;
  // Closes the file and puts it in place; throws io::RuntimeFailure when it cannot.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every frame of a surface file, in order. Throws io::InputError naming the file, the frame and
// the attribute or dataset when it is not a surface file of a version this build reads, or when
// a number is not finite or out of range: times, the grid (origin, spacing, node counts, that
// it covers the wall), heights (finite inside the wall), the reference volume, and a
// silo_radius_m that differs from /silo.
std::vector<io::HeightField> read_surface_file(const std::string& path);

// The silo geometry of the run the surface file came from (wall, floor, gates), or nullopt for
// a file without /silo (written before the group existed, or from a run without a silo).
// Throws io::InputError naming the file when it is not a surface file or /silo lacks an
// attribute.
std::optional<io::SiloGeometry> read_surface_silo(const std::string& path);

// True when `path` is an HDF5 file whose root says format = kSurfaceFormat (so commands can take
// either a run file or a surface file).
bool is_surface_file(const std::string& path);

}  // namespace silosense::surface
