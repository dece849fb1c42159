#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "h5_util.h"
#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/version.h"
#include "xdmf_writer.h"

namespace silosense::io {

namespace {
// History columns, in file order. Integer columns are stored as int64.
struct HistoryColumns {
  std::vector<double> time_s, mass_inside_kg, kinetic_energy_j, mechanical_ratio, max_overlap_ratio;
  std::vector<std::int64_t> step, particles_inside, contacts;
  void clear() { *this = HistoryColumns{}; }
  std::size_t size() const { return time_s.size(); }
};

void write_silo(hid_t file, const SiloGeometry& silo) {
  auto g = h5::create_group(file, "silo");
  h5::write_attr(g.get(), "radius_m", silo.radius_m);
  h5::write_attr(g.get(), "height_m", silo.height_m);
  h5::write_attr(g.get(), "floor_z_m", silo.floor_z_m);
  h5::write_silo_shape(g.get(), silo);
  auto gates = h5::create_group(g.get(), "gates");
  for (std::size_t i = 0; i < silo.gates.size(); ++i) {
    const Gate& gate = silo.gates[i];
    auto gg = h5::create_group(gates.get(), fmt::format("{:03d}", i));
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

void write_materials(hid_t file, const std::vector<MaterialRecord>& materials) {
  auto g = h5::create_group(file, "material");
  for (const auto& m : materials) {
    auto mg = h5::create_group(g.get(), m.name);
    for (const auto& [key, value] : m.properties) h5::write_attr(mg.get(), key, value);
  }
}

const double* flat(const std::vector<Vec3>& v) {
  // std::array<double, 3> is three contiguous doubles; an empty frame (the end of a discharge)
  // passes a null pointer with zero rows.
  return v.empty() ? nullptr : reinterpret_cast<const double*>(v.data());
}

// /frames/NNNNNN/wall_contacts. Written before the frame's particle datasets, so that a frame
// cut off while it is written lacks at least 'id' and is skipped as cut off by the reader.
void write_wall_contacts(hid_t frame, const WallContacts& c) {
  const std::size_t m = c.size();
  if (c.particle_id.size() != m || c.point.size() != m || c.force.size() != m ||
      c.split.size() != m)
    throw RuntimeFailure("internal: wall contact arrays of unequal length");
  auto g = h5::create_group(frame, "wall_contacts");
  auto walls = h5::create_group(g.get(), "walls");
  for (std::size_t k = 0; k < c.walls.size(); ++k) {
    auto w = h5::create_group(walls.get(), fmt::format("{:03d}", k));
    h5::write_attr(w.get(), "name", c.walls[k].name);
    h5::write_attr(w.get(), "kind", c.walls[k].kind);
    h5::write_attr(w.get(), "material", c.walls[k].material);
  }
  h5::write_ints(g.get(), "wall", c.wall.data(), m);
  h5::write_ints(g.get(), "particle_id", c.particle_id.data(), m);
  h5::write_doubles(g.get(), "point", flat(c.point), m, 3);
  h5::write_doubles(g.get(), "force", flat(c.force), m, 3);
  h5::write_doubles(g.get(), "split", flat(c.split), m, 3);
}

void create_history(hid_t file) {
  auto g = h5::create_group(file, "history");
  for (const char* name :
       {"time_s", "mass_inside_kg", "kinetic_energy_j", "mechanical_ratio", "max_overlap_ratio"})
    h5::create_series(g.get(), name, H5T_IEEE_F64LE);
  for (const char* name : {"step", "particles_inside", "contacts"})
    h5::create_series(g.get(), name, H5T_STD_I64LE);
}
}  // namespace

struct SnapshotWriter::Impl {
  std::string path;
  h5::Handle file;
  HistoryColumns pending;
  std::size_t history_written = 0;
  std::vector<XdmfFrame> xdmf_frames;
  std::optional<SiloGeometry> silo;  // the walls the sidecar shows
  bool failed = false;  // a write failed: the file is closed and every later call refused

  // Appends the pending history and flushes; throws RuntimeFailure with HDF5's reason.
  void flush_now() {
    auto& p = pending;
    if (p.size() > 0) {
      auto g = h5::open_group(file.get(), "history");
      const auto n = p.size();
      h5::append_series(g.get(), "time_s", H5T_NATIVE_DOUBLE, p.time_s.data(), n);
      h5::append_series(g.get(), "step", H5T_NATIVE_INT64, p.step.data(), n);
      h5::append_series(g.get(), "mass_inside_kg", H5T_NATIVE_DOUBLE, p.mass_inside_kg.data(), n);
      h5::append_series(g.get(), "particles_inside", H5T_NATIVE_INT64, p.particles_inside.data(),
                        n);
      h5::append_series(g.get(), "kinetic_energy_j", H5T_NATIVE_DOUBLE, p.kinetic_energy_j.data(),
                        n);
      h5::append_series(g.get(), "mechanical_ratio", H5T_NATIVE_DOUBLE, p.mechanical_ratio.data(),
                        n);
      h5::append_series(g.get(), "max_overlap_ratio", H5T_NATIVE_DOUBLE, p.max_overlap_ratio.data(),
                        n);
      h5::append_series(g.get(), "contacts", H5T_NATIVE_INT64, p.contacts.data(), n);
      history_written += n;
      p.clear();
    }
    if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0)
      throw RuntimeFailure("cannot flush: " + h5::error_text());
  }

  // Runs one write step; on failure closes the file (so that nothing is left for HDF5 to flush
  // at exit) and throws RuntimeFailure "<path>: cannot <what>: <HDF5's reason>".
  template <typename F>
  void guarded(const std::string& what, F&& step) {
    if (failed)
      throw RuntimeFailure(
          fmt::format("{}: cannot {}: an earlier write to the file failed", path, what));
    try {
      step();
    } catch (const RuntimeFailure& e) {
      failed = true;
      file.reset();
      std::string reason = e.what();
      if (reason.starts_with("cannot ")) reason.erase(0, 7);
      throw RuntimeFailure(fmt::format(
          "{}: cannot {}: {}; free space on the disk or write the run elsewhere, then run it "
          "again",
          path, what, reason));
    }
  }
};

SnapshotWriter::SnapshotWriter(const std::string& path, const RunInfo& info, Mode mode)
    : impl_(std::make_unique<Impl>()) {
  h5::silence_errors();
  impl_->path = path;
  impl_->silo = info.silo;
  if (mode == Mode::kAppend) {
    {
      // Read (and closed) before the file is opened for writing.
      SnapshotReader existing(path);
      if (existing.info().scenario_text != info.scenario_text)
        throw InputError(fmt::format(
            "{}: holds a run of scenario \"{}\", not of \"{}\" as given; it is not the run file "
            "this checkpoint belongs to (or it was replaced); rerun the scenario",
            path, existing.info().scenario_name, info.scenario_name));
      for (const auto& m : existing.frames())
        impl_->xdmf_frames.push_back({m.name, m.time_s, m.particle_count, m.stage});
    }
    impl_->file = h5::open_file_readwrite(path);
    if (!impl_->file.valid())
      throw RuntimeFailure(
          fmt::format("{}: cannot reopen the run file to continue it: {}", path, h5::error_text()));
    auto history = h5::open_group(impl_->file.get(), "history");
    const auto dims = h5::shape(history.get(), "time_s");
    impl_->history_written = dims.empty() ? 0 : static_cast<std::size_t>(dims[0]);
    return;
  }
  impl_->file = h5::create_file(path);
  if (!impl_->file.valid())
    throw RuntimeFailure(fmt::format(
        "{}: cannot create the snapshot file ({}); check that the folder exists and is writable",
        path, h5::error_text()));
  impl_->guarded("write the run's header", [&] {
    const hid_t f = impl_->file.get();
    h5::write_attr(f, "format", std::string(kSnapshotFormat));
    h5::write_attr(f, "version", static_cast<std::int64_t>(kSnapshotVersion));
    h5::write_attr(f, "scenario_name", info.scenario_name);
    h5::write_attr(f, "scenario", info.scenario_text);
    h5::write_attr(f, "tool_version",
                   info.tool_version.empty() ? version_string() : info.tool_version);
    if (info.silo) write_silo(f, *info.silo);
    write_materials(f, info.materials);
    create_history(f);
    h5::create_group(f, "frames");
  });
  flush();
}

SnapshotWriter::~SnapshotWriter() {
  if (impl_->failed) return;
  try {
    flush();
    h5::close_file(impl_->file, "close " + impl_->path);
  } catch (...) {
    // A destructor must not throw; a failed write was already reported to the caller.
  }
}

void SnapshotWriter::append_history(const HistorySample& s) {
  auto& p = impl_->pending;
  p.time_s.push_back(s.time_s);
  p.step.push_back(s.step);
  p.mass_inside_kg.push_back(s.mass_inside_kg);
  p.particles_inside.push_back(s.particles_inside);
  p.kinetic_energy_j.push_back(s.kinetic_energy_j);
  p.mechanical_ratio.push_back(s.mechanical_ratio);
  p.max_overlap_ratio.push_back(s.max_overlap_ratio);
  p.contacts.push_back(s.contacts);
}

void SnapshotWriter::flush() {
  if (!impl_->file.valid() && !impl_->failed) return;
  impl_->guarded("write the history and flush the file", [&] { impl_->flush_now(); });
}

void SnapshotWriter::write_frame(const Frame& frame) {
  const std::size_t n = frame.size();
  if (frame.position.size() != n || frame.radius.size() != n || frame.velocity.size() != n ||
      frame.angular_velocity.size() != n)
    throw RuntimeFailure("internal: frame arrays of unequal length");
  const std::string name = fmt::format("{:06d}", impl_->xdmf_frames.size());
  impl_->guarded("write frame " + name, [&] {
    auto frames = h5::open_group(impl_->file.get(), "frames");
    auto g = h5::create_group(frames.get(), name);
    h5::write_attr(g.get(), "time_s", frame.time_s);
    h5::write_attr(g.get(), "step", frame.step);
    h5::write_attr(g.get(), "discharged_mass_kg", frame.discharged_mass_kg);
    if (frame.wall_contacts) write_wall_contacts(g.get(), *frame.wall_contacts);
    if (!frame.stage.empty()) h5::write_attr(g.get(), "stage", frame.stage);
    h5::write_ints(g.get(), "id", frame.id.data(), n);
    h5::write_doubles(g.get(), "position", flat(frame.position), n, 3);
    h5::write_doubles(g.get(), "radius", frame.radius.data(), n, 0);
    h5::write_doubles(g.get(), "velocity", flat(frame.velocity), n, 3);
    h5::write_doubles(g.get(), "angular_velocity", flat(frame.angular_velocity), n, 3);
    g.reset();
    frames.reset();
    impl_->flush_now();
  });
  impl_->xdmf_frames.push_back({name, frame.time_s, n, frame.stage});
  write_xdmf(xdmf_path_for(impl_->path), impl_->path, impl_->xdmf_frames, impl_->silo);
}

std::size_t SnapshotWriter::frame_count() const { return impl_->xdmf_frames.size(); }
std::size_t SnapshotWriter::history_count() const {
  return impl_->history_written + impl_->pending.size();
}

void SnapshotWriter::truncate(std::size_t frames, std::size_t history) {
  flush();
  auto& x = impl_->xdmf_frames;
  if (frames > x.size() || history > impl_->history_written)
    throw InputError(fmt::format(
        "{}: holds {} frames and {} history samples, fewer than the checkpoint's {} and {}; it is "
        "not the run file this checkpoint belongs to (or it was replaced); rerun the scenario",
        impl_->path, x.size(), impl_->history_written, frames, history));
  impl_->guarded("cut the run back to its checkpoint", [&] {
    auto g = h5::open_group(impl_->file.get(), "frames");
    for (std::size_t k = frames; k < x.size(); ++k)
      if (H5Ldelete(g.get(), x[k].name.c_str(), H5P_DEFAULT) < 0)
        throw RuntimeFailure(fmt::format("cannot drop frame {}: {}", x[k].name, h5::error_text()));
    x.resize(frames);
    g.reset();
    auto hist = h5::open_group(impl_->file.get(), "history");
    for (const auto& name : h5::member_names(hist.get())) {
      h5::Handle ds(H5Dopen2(hist.get(), name.c_str(), H5P_DEFAULT));
      hsize_t size = history;
      if (!ds.valid() || H5Dset_extent(ds.get(), &size) < 0)
        throw RuntimeFailure(fmt::format("cannot cut history/{}: {}", name, h5::error_text()));
    }
    impl_->history_written = history;
  });
  flush();
  write_xdmf(xdmf_path_for(impl_->path), impl_->path, x, impl_->silo);
}
const std::string& SnapshotWriter::path() const { return impl_->path; }

std::string xdmf_path_for(const std::string& h5_path) {
  std::filesystem::path p(h5_path);
  p.replace_extension(".xmf");
  return p.string();
}

}  // namespace silosense::io
