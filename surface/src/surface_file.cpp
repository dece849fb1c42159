#include "silosense/surface/surface_file.h"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <numbers>
#include <optional>
#include <utility>

#include "silosense/io/errors.h"
#include "silosense/io/h5_util.h"
#include "silosense/io/version.h"
#include "surface_xdmf.h"

namespace silosense::surface {
namespace {

namespace h5 = io::h5;
using h5::Handle;

// Bounds of the numbers a surface file may hold: far beyond any silo, yet catching garbage.
constexpr double kMaxLength_m = 1e6;
constexpr double kMaxTime_s = 1e12;
constexpr double kMaxCells = 1e8;  // a 10000 x 10000 grid

// /silo and /silo/gates/NNN with the snapshot file's attributes (docs/formats.md).
void write_silo(hid_t root, const io::SiloGeometry& silo) {
  const Handle g = h5::create_group(root, "silo");
  const Handle gates = h5::create_group(g.get(), "gates");
  h5::write_attr(g.get(), "radius_m", silo.radius_m);
  h5::write_attr(g.get(), "height_m", silo.height_m);
  h5::write_attr(g.get(), "floor_z_m", silo.floor_z_m);
  h5::write_silo_shape(g.get(), silo);
  for (std::size_t i = 0; i < silo.gates.size(); ++i) {
    const io::Gate& gate = silo.gates[i];
    const Handle gg = h5::create_group(gates.get(), fmt::format("{:03d}", i));
    h5::write_attr(gg.get(), "name", gate.name);
    h5::write_attr(gg.get(), "shape", gate.shape);
    h5::write_attr(gg.get(), "center_x_m", gate.center_x_m);
    h5::write_attr(gg.get(), "center_y_m", gate.center_y_m);
    h5::write_attr(gg.get(), "size_x_m", gate.size_x_m);
    h5::write_attr(gg.get(), "size_y_m", gate.size_y_m);
    h5::write_attr(gg.get(), "radius_m", gate.radius_m);
    h5::write_attr(gg.get(), "open_time_s", gate.open_time_s);
  }
}

// HDF5 1.10 has no H5Fis_accessible.
bool readable_hdf5(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  std::fclose(f);
  return H5Fis_hdf5(path.c_str()) > 0;
}

}  // namespace

struct SurfaceWriter::Impl {
  std::string path;  // the surface file, renamed from `part` once complete
  std::string part;  // PATH.part, written
  Handle file;
  Handle frames;
  std::size_t count = 0;
  std::optional<io::SiloGeometry> silo;
  std::vector<SurfaceXdmfFrame> xdmf_frames;
  int exceptions_at_start = 0;
  bool failed = false;
  bool closed = false;

  // Runs one write step; on failure drops the half-written file and throws RuntimeFailure
  // "<path>: cannot <what> (<HDF5's reason>)".
  template <typename F>
  void guarded(const std::string& what, F&& step) {
    if (failed || closed)
      throw io::RuntimeFailure(fmt::format("{}: cannot {}: the file is {}", path, what,
                                           failed ? "unusable after a failed write" : "closed"));
    try {
      step();
    } catch (const io::RuntimeFailure& e) {
      discard();
      std::string reason = e.what();
      if (reason.starts_with("cannot ")) reason.erase(0, 7);
      throw io::RuntimeFailure(fmt::format(
          "{}: cannot {}: {}; free space on the disk or write the surfaces elsewhere, then run "
          "`silosense volume` again",
          path, what, reason));
    }
  }

  void discard() {
    failed = true;
    frames.reset();
    file.reset();
    std::error_code ignored;
    std::filesystem::remove(part, ignored);
  }
};

SurfaceWriter::SurfaceWriter(const std::string& path, const std::string& scenario_name,
                             const std::string& source_run,
                             const std::optional<io::SiloGeometry>& silo)
    : impl_(std::make_unique<Impl>()) {
  h5::silence_errors();
  impl_->path = path;
  impl_->part = path + ".part";
  impl_->silo = silo;
  impl_->exceptions_at_start = std::uncaught_exceptions();
  impl_->file = h5::create_file(impl_->part);
  if (!impl_->file.valid())
    throw io::RuntimeFailure(
        fmt::format("{}: cannot create the surface file ({}); check that the folder "
                    "exists and is writable",
                    path, h5::error_text()));
  impl_->guarded("write the file's header", [&] {
    const hid_t root = impl_->file.get();
    h5::write_attr(root, "format", std::string(kSurfaceFormat));
    h5::write_attr(root, "version", std::int64_t{kSurfaceVersion});
    h5::write_attr(root, "tool_version", io::version_string());
    h5::write_attr(root, "scenario_name", scenario_name);
    h5::write_attr(root, "source_run", source_run);
    if (silo) write_silo(root, *silo);
    impl_->frames = h5::create_group(root, "frames");
  });
}

SurfaceWriter::~SurfaceWriter() {
  if (impl_->failed || impl_->closed) return;
  // Destroyed while an exception unwinds (the command failed part-way): the file is incomplete,
  // and is not put where a good one may be.
  if (std::uncaught_exceptions() > impl_->exceptions_at_start) {
    impl_->discard();
    return;
  }
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() removed the half-written file.
  }
}

std::size_t SurfaceWriter::frame_count() const { return impl_->count; }

void SurfaceWriter::close() {
  if (impl_->closed) return;
  impl_->guarded("finish the surface file", [&] {
    impl_->frames.reset();
    h5::close_file(impl_->file, "close the file");
    std::error_code ec;
    std::filesystem::rename(impl_->part, impl_->path, ec);
    if (ec)
      throw io::RuntimeFailure(fmt::format("cannot rename {}: {}", impl_->part, ec.message()));
  });
  impl_->closed = true;
  write_surface_xdmf(surface_xdmf_path_for(impl_->path), impl_->path, impl_->xdmf_frames,
                     impl_->silo);
}

void SurfaceWriter::write_frame(const io::HeightField& f, const FrameVolume& v) {
  const std::string name = fmt::format("{:06d}", impl_->count);
  impl_->guarded("write frame " + name, [&] {
    const Handle g = h5::create_group(impl_->frames.get(), name);
    h5::write_attr(g.get(), "time_s", f.time_s);
    h5::write_attr(g.get(), "frame_name", f.frame_name);
    if (!f.stage.empty()) h5::write_attr(g.get(), "stage", f.stage);
    h5::write_attr(g.get(), "scenario_name", f.scenario_name);
    h5::write_attr(g.get(), "silo_radius_m", f.silo_radius_m);
    h5::write_attr(g.get(), "reference_volume_m3", f.reference_volume_m3);
    h5::write_attr(g.get(), "origin_x_m", f.origin_x_m);
    h5::write_attr(g.get(), "origin_y_m", f.origin_y_m);
    h5::write_attr(g.get(), "spacing_m", f.spacing_m);
    h5::write_attr(g.get(), "envelope_volume_m3", v.envelope_volume_m3);
    h5::write_attr(g.get(), "smoothed_volume_m3", v.smoothed_volume_m3);
    h5::write_attr(g.get(), "smoothing_scale_m", v.smoothing_scale_m);
    h5::write_attr(g.get(), "particle_volume_m3", v.particle_volume_m3);
    h5::write_attr(g.get(), "porosity", v.porosity);
    const hsize_t dims[2] = {f.ny, f.nx};
    const Handle space(H5Screate_simple(2, dims, nullptr));
    const Handle props(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_obj_track_times(props.get(), false);  // the same surfaces give the same bytes
    if (f.nx > 0 && f.ny > 0) {
      H5Pset_chunk(props.get(), 2, dims);
      H5Pset_deflate(props.get(), 4);
    }
    const Handle ds(H5Dcreate2(g.get(), "height_m", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                               props.get(), H5P_DEFAULT));
    if (!ds.valid() ||
        H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, f.height_m.data()) < 0)
      throw io::RuntimeFailure("cannot write height_m: " + h5::error_text());
    if (H5Fflush(impl_->file.get(), H5F_SCOPE_GLOBAL) < 0)
      throw io::RuntimeFailure("cannot flush: " + h5::error_text());
  });
  impl_->xdmf_frames.push_back(
      {name, f.time_s, f.stage, f.origin_x_m, f.origin_y_m, f.spacing_m, f.nx, f.ny});
  ++impl_->count;
}

bool is_surface_file(const std::string& path) {
  h5::silence_errors();
  if (!readable_hdf5(path)) return false;
  const Handle file = h5::open_file_readonly(path);
  if (!file.valid()) return false;
  try {
    return h5::read_attr_string(file.get(), "format", path + ": /") == std::string(kSurfaceFormat);
  } catch (const io::InputError&) {
    return false;  // damaged: the reader of the other kind says what is wrong
  }
}

namespace {

// The file, opened read-only, once it is known to be a surface file of a version this build
// reads.
Handle open_surface_file(const std::string& path) {
  h5::silence_errors();
  if (!readable_hdf5(path))
    throw io::InputError(
        fmt::format("{}: not a readable HDF5 file; give a surface file written "
                    "by `silosense volume -o`",
                    path));
  Handle file = h5::open_file_readonly(path);
  if (!file.valid())
    throw io::InputError(
        fmt::format("{}: not a readable HDF5 file ({}; truncated or damaged?); write it again with "
                    "`silosense volume -o`",
                    path, h5::error_text()));
  const std::string root = path + ": /";
  const auto format = h5::read_attr_string(file.get(), "format", root);
  if (format != std::string(kSurfaceFormat))
    throw io::InputError(
        fmt::format("{}: root attribute format is '{}', not '{}'; this is not a "
                    "surface file (write one with `silosense volume -o`)",
                    path, format.value_or("(missing)"), kSurfaceFormat));
  const auto version = h5::read_attr_int(file.get(), "version", root);
  if (!version || *version < 1 || *version > kSurfaceVersion)
    throw io::InputError(fmt::format(
        "{}: surface format version {} is not supported (this build reads 1 to {}); upgrade "
        "silosense or write the file again with `silosense volume -o`",
        path, version ? std::to_string(*version) : "missing", kSurfaceVersion));
  return file;
}

// A number attribute that must be present and lie in [lo, hi]; the problem is collected.
double number(io::Problems& problems, hid_t obj, const char* key, const std::string& where,
              double lo, double hi, std::optional<double> fallback = std::nullopt) {
  std::optional<double> v;
  try {
    v = h5::read_attr_double(obj, key, where);
  } catch (const io::InputError& e) {
    problems.add(e.what());
    return fallback.value_or(0.0);
  }
  if (!v) {
    if (!fallback)
      problems.add(
          fmt::format("{}: attribute {} is missing; write the file again with "
                      "`silosense volume -o`",
                      where, key));
    return fallback.value_or(0.0);
  }
  if (!std::isfinite(*v) || *v < lo || *v > hi)
    problems.add(fmt::format(
        "{}: attribute {} is {}, outside [{:g}, {:g}]; the file is damaged: write it again with "
        "`silosense volume -o`",
        where, key, *v, lo, hi));
  return *v;
}

std::optional<io::SiloGeometry> read_silo(hid_t file, const std::string& path) {
  if (H5Lexists(file, "silo", H5P_DEFAULT) <= 0) return std::nullopt;
  const Handle g = h5::open_group(file, "silo");
  io::Problems problems;
  const std::string where = path + ": /silo";
  if (!g.valid()) throw io::InputError(where + ": the group cannot be opened; the file is damaged");
  io::SiloGeometry silo;
  silo.radius_m = number(problems, g.get(), "radius_m", where, 1e-6, kMaxLength_m);
  silo.height_m = number(problems, g.get(), "height_m", where, 1e-6, kMaxLength_m);
  silo.floor_z_m = number(problems, g.get(), "floor_z_m", where, -kMaxLength_m, kMaxLength_m);
  if (problems.empty()) h5::read_silo_shape(g.get(), where, silo);
  if (H5Lexists(g.get(), "gates", H5P_DEFAULT) > 0) {
    const Handle gates = h5::open_group(g.get(), "gates");
    for (const std::string& name : h5::member_names(gates.get())) {
      const std::string at = where + "/gates/" + name;
      const Handle gg = h5::open_group(gates.get(), name);
      if (!gg.valid()) {
        problems.add(at + ": the group cannot be opened; the file is damaged");
        continue;
      }
      io::Gate gate;
      try {
        gate.name = h5::read_attr_string(gg.get(), "name", at).value_or(name);
        gate.shape = h5::read_attr_string(gg.get(), "shape", at).value_or("rectangle");
      } catch (const io::InputError& e) {
        problems.add(e.what());
      }
      if (gate.shape != "rectangle" && gate.shape != "circle")
        problems.add(fmt::format("{}: attribute shape is '{}', not 'rectangle' or 'circle'", at,
                                 gate.shape));
      gate.center_x_m = number(problems, gg.get(), "center_x_m", at, -kMaxLength_m, kMaxLength_m);
      gate.center_y_m = number(problems, gg.get(), "center_y_m", at, -kMaxLength_m, kMaxLength_m);
      gate.size_x_m = number(problems, gg.get(), "size_x_m", at, 0.0, kMaxLength_m);
      gate.size_y_m = number(problems, gg.get(), "size_y_m", at, 0.0, kMaxLength_m);
      gate.radius_m = number(problems, gg.get(), "radius_m", at, 0.0, kMaxLength_m);
      gate.open_time_s = number(problems, gg.get(), "open_time_s", at, -kMaxTime_s, kMaxTime_s);
      silo.gates.push_back(std::move(gate));
    }
  }
  problems.throw_if_any();
  return silo;
}

// Checks one frame's grid and heights against each other and the wall; problems collected.
void check_grid(io::Problems& problems, const io::HeightField& f, const std::string& where) {
  const double r = f.silo_radius_m, h = f.spacing_m;
  if (!(r > 0.0) || !(h > 0.0)) return;  // already reported
  if (h < 1e-5 * r || h > 2.0 * r) {
    problems.add(
        fmt::format("{}: spacing_m = {:g} does not fit a silo of radius {:g} m (between "
                    "1e-5 and 2 radii); the file is damaged",
                    where, h, r));
    return;
  }
  // The grid covers the wall circle (the writer's grid reaches past the wall by a node or so).
  const double x1 = f.origin_x_m + static_cast<double>(f.nx - 1) * h;
  const double y1 = f.origin_y_m + static_cast<double>(f.ny - 1) * h;
  if (f.origin_x_m > -r + h || f.origin_y_m > -r + h || x1 < r - h || y1 < r - h) {
    problems.add(fmt::format(
        "{}: the grid of dataset height_m ({} x {} nodes from origin_x_m, origin_y_m = ({:g}, "
        "{:g}) m every spacing_m = {:g} m) does not cover the wall of radius {:g} m; the file is "
        "damaged or silo_radius_m is wrong",
        where, f.nx, f.ny, f.origin_x_m, f.origin_y_m, h, r));
    return;
  }
  for (std::size_t j = 0; j < f.ny; ++j)
    for (std::size_t i = 0; i < f.nx; ++i) {
      const double v = f.at(i, j), x = f.x(i), y = f.y(j);
      const bool inside = x * x + y * y <= r * r * (1.0 - 1e-9);
      if ((inside && !std::isfinite(v)) || (std::isfinite(v) && std::abs(v) > kMaxLength_m) ||
          std::isinf(v)) {
        problems.add(fmt::format(
            "{}: dataset height_m, node ({}, {}) at ({:g}, {:g}) m is {}; heights inside the "
            "wall must be finite (NaN only outside it): the file is damaged",
            where, i, j, x, y, v));
        return;
      }
    }
}

}  // namespace

std::optional<io::SiloGeometry> read_surface_silo(const std::string& path) {
  const Handle file = open_surface_file(path);
  return read_silo(file.get(), path);
}

std::vector<io::HeightField> read_surface_file(const std::string& path) {
  const Handle file = open_surface_file(path);
  const std::optional<io::SiloGeometry> silo = read_silo(file.get(), path);
  const Handle frames = h5::open_group(file.get(), "frames");
  if (!frames.valid())
    throw io::InputError(fmt::format("{}: no /frames group; the file is damaged", path));
  std::vector<io::HeightField> out;
  io::Problems problems;
  for (const std::string& name : h5::member_names(frames.get())) {
    const std::string where = fmt::format("{}: /frames/{}", path, name);
    const std::size_t before = problems.size();
    const Handle g = h5::open_group(frames.get(), name);
    if (!g.valid()) {
      problems.add(where + ": the group cannot be opened; the file is damaged");
      continue;
    }
    io::HeightField f;
    f.time_s = number(problems, g.get(), "time_s", where, -kMaxTime_s, kMaxTime_s);
    f.silo_radius_m = number(problems, g.get(), "silo_radius_m", where, 1e-6, kMaxLength_m);
    f.origin_x_m = number(problems, g.get(), "origin_x_m", where, -kMaxLength_m, kMaxLength_m);
    f.origin_y_m = number(problems, g.get(), "origin_y_m", where, -kMaxLength_m, kMaxLength_m);
    f.spacing_m = number(problems, g.get(), "spacing_m", where, 1e-9, kMaxLength_m);
    const double wall_area = std::numbers::pi * f.silo_radius_m * f.silo_radius_m;
    f.reference_volume_m3 = number(problems, g.get(), "reference_volume_m3", where, 0.0,
                                   std::max(1.0, wall_area * kMaxLength_m));
    if (silo && std::isfinite(f.silo_radius_m) &&
        std::abs(f.silo_radius_m - silo->radius_m) > 1e-6 * silo->radius_m)
      problems.add(fmt::format(
          "{}: silo_radius_m = {:g} differs from /silo radius_m = {:g}; the file is damaged: "
          "write it again with `silosense volume -o`",
          where, f.silo_radius_m, silo->radius_m));
    try {
      f.scenario_name = h5::read_attr_string(g.get(), "scenario_name", where).value_or("");
      f.frame_name = h5::read_attr_string(g.get(), "frame_name", where).value_or(name);
      f.stage = h5::read_attr_string(g.get(), "stage", where).value_or("");
    } catch (const io::InputError& e) {
      problems.add(e.what());
    }
    const auto dims = h5::shape(g.get(), "height_m");
    if (dims.size() != 2) {
      problems.add(fmt::format("{}: dataset height_m (ny x nx) is missing or not 2D", where));
      continue;
    }
    if (dims[0] < 2 || dims[1] < 2 ||
        static_cast<double>(dims[0]) * static_cast<double>(dims[1]) > kMaxCells) {
      problems.add(fmt::format(
          "{}: dataset height_m is {} x {} nodes; a grid has 2 to {:g} nodes: the file is "
          "damaged",
          where, dims[0], dims[1], kMaxCells));
      continue;
    }
    f.ny = dims[0];
    f.nx = dims[1];
    try {
      f.height_m = h5::read_doubles(g.get(), "height_m", where);
    } catch (const io::InputError& e) {
      problems.add(e.what());
      continue;
    }
    if (problems.size() == before) check_grid(problems, f, where);
    out.push_back(std::move(f));
  }
  problems.throw_if_any();
  return out;
}

}  // namespace silosense::surface
