#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "h5_util.h"
#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"

namespace silosense::io {

namespace {
std::string shape_text(const std::vector<hsize_t>& s) {
  if (s.empty()) return "missing";
  std::string out = std::to_string(s[0]);
  for (std::size_t k = 1; k < s.size(); ++k) out += fmt::format("x{}", s[k]);
  return out;
}

SiloGeometry read_silo(hid_t file, const std::string& path) {
  auto g = h5::open_group(file, "silo");
  SiloGeometry silo;
  auto need = [&](const char* key) {
    auto v = h5::read_attr_double(g.get(), key);
    if (!v || !std::isfinite(*v))
      throw InputError(
          fmt::format("{}: /silo lacks a finite attribute '{}'; the file is damaged "
                      "or was not written by silosense",
                      path, key));
    return *v;
  };
  silo.radius_m = need("radius_m");
  silo.height_m = need("height_m");
  silo.floor_z_m = need("floor_z_m");
  if (h5::exists(g.get(), "gates")) {
    auto gates = h5::open_group(g.get(), "gates");
    for (const auto& name : h5::member_names(gates.get())) {
      auto gg = h5::open_group(gates.get(), name);
      Gate gate;
      gate.name = h5::read_attr_string(gg.get(), "name").value_or(name);
      gate.shape = h5::read_attr_string(gg.get(), "shape").value_or("rectangle");
      gate.center_x_m = h5::read_attr_double(gg.get(), "center_x_m").value_or(0.0);
      gate.center_y_m = h5::read_attr_double(gg.get(), "center_y_m").value_or(0.0);
      gate.size_x_m = h5::read_attr_double(gg.get(), "size_x_m").value_or(0.0);
      gate.size_y_m = h5::read_attr_double(gg.get(), "size_y_m").value_or(0.0);
      gate.radius_m = h5::read_attr_double(gg.get(), "radius_m").value_or(0.0);
      gate.open_time_s = h5::read_attr_double(gg.get(), "open_time_s").value_or(0.0);
      silo.gates.push_back(gate);
    }
  }
  return silo;
}

std::vector<Vec3> to_vec3(const std::vector<double>& flat) {
  std::vector<Vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return out;
}
}  // namespace

struct SnapshotReader::Impl {
  std::string path;
  h5::Handle file;
  RunInfo info;
  std::vector<FrameMeta> frames;
};

SnapshotReader::SnapshotReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  h5::silence_errors();
  impl_->path = path;
  if (!std::filesystem::exists(path))
    throw InputError(
        fmt::format("{}: no such file; give the path of a run file written by "
                    "'silosense simulate' or 'silosense import'",
                    path));
  impl_->file = h5::Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!impl_->file.valid())
    throw InputError(
        fmt::format("{}: not a readable HDF5 file (truncated or damaged?); rerun "
                    "the simulation or restore the file",
                    path));
  const hid_t f = impl_->file.get();
  const auto format = h5::read_attr_string(f, "format");
  if (!format || *format != kSnapshotFormat)
    throw InputError(
        fmt::format("{}: root attribute 'format' is '{}', expected '{}'; this is "
                    "not a silosense snapshot file (a surface file? use it where "
                    "surfaces are expected)",
                    path, format.value_or("missing"), kSnapshotFormat));
  const auto version = h5::read_attr_int(f, "version");
  if (!version || *version < 1 || *version > kSnapshotVersion)
    throw InputError(
        fmt::format("{}: snapshot format version {} is not supported (this build "
                    "reads up to {}); upgrade silosense",
                    path, version ? std::to_string(*version) : "missing", kSnapshotVersion));
  impl_->info.format_version = static_cast<int>(*version);
  impl_->info.scenario_name = h5::read_attr_string(f, "scenario_name").value_or("");
  impl_->info.scenario_text = h5::read_attr_string(f, "scenario").value_or("");
  impl_->info.tool_version = h5::read_attr_string(f, "tool_version").value_or("");
  if (h5::exists(f, "silo")) impl_->info.silo = read_silo(f, path);
  if (h5::exists(f, "material")) {
    auto g = h5::open_group(f, "material");
    for (const auto& name : h5::member_names(g.get())) {
      auto mg = h5::open_group(g.get(), name);
      MaterialRecord m{name, {}};
      for (const auto& key : h5::attr_names(mg.get()))
        if (auto v = h5::read_attr_double(mg.get(), key)) m.properties.emplace_back(key, *v);
      impl_->info.materials.push_back(std::move(m));
    }
  }
  if (!h5::exists(f, "frames"))
    throw InputError(fmt::format("{}: group /frames is missing; the file is damaged", path));
  auto frames = h5::open_group(f, "frames");
  for (const auto& name : h5::member_names(frames.get())) {
    auto g = h5::open_group(frames.get(), name);
    if (!g.valid()) continue;
    FrameMeta m;
    m.name = name;
    auto t = h5::read_attr_double(g.get(), "time_s");
    // A frame without its attributes was cut off while being written: skip it, keep the rest.
    if (!t) continue;
    m.time_s = *t;
    m.step = h5::read_attr_int(g.get(), "step").value_or(0);
    m.discharged_mass_kg = h5::read_attr_double(g.get(), "discharged_mass_kg").value_or(0.0);
    const auto s = h5::shape(g.get(), "id");
    m.particle_count = s.size() == 1 ? s[0] : 0;
    impl_->frames.push_back(m);
  }
}

SnapshotReader::~SnapshotReader() = default;
const RunInfo& SnapshotReader::info() const { return impl_->info; }
const std::vector<FrameMeta>& SnapshotReader::frames() const { return impl_->frames; }
const std::string& SnapshotReader::path() const { return impl_->path; }

Frame SnapshotReader::frame(std::size_t index) const {
  if (index >= impl_->frames.size())
    throw InputError(fmt::format("{}: frame index {} out of range (the file has {} frames)",
                                 impl_->path, index, impl_->frames.size()));
  const FrameMeta& m = impl_->frames[index];
  const std::string where = fmt::format("{}: frame {}", impl_->path, m.name);
  auto frames = h5::open_group(impl_->file.get(), "frames");
  auto g = h5::open_group(frames.get(), m.name);
  const auto id_shape = h5::shape(g.get(), "id");
  if (id_shape.size() != 1)
    throw InputError(fmt::format("{}: dataset 'id' is {} (expected N); the file is damaged", where,
                                 shape_text(id_shape)));
  const hsize_t n = id_shape[0];
  const struct {
    const char* name;
    int cols;
  } expected[] = {{"position", 3}, {"radius", 1}, {"velocity", 3}, {"angular_velocity", 3}};
  for (const auto& e : expected) {
    const auto s = h5::shape(g.get(), e.name);
    const bool ok = e.cols == 1 ? (s.size() == 1 && s[0] == n)
                                : (s.size() == 2 && s[0] == n && s[1] == hsize_t(e.cols));
    if (!ok)
      throw InputError(fmt::format(
          "{}: dataset '{}' is {} (expected {}{}); the file is damaged "
          "or was not written by silosense",
          where, e.name, shape_text(s), n, e.cols == 1 ? "" : fmt::format("x{}", e.cols)));
  }
  Frame fr;
  fr.time_s = m.time_s;
  fr.step = m.step;
  fr.discharged_mass_kg = m.discharged_mass_kg;
  fr.id = h5::read_ints(g.get(), "id");
  fr.position = to_vec3(h5::read_doubles(g.get(), "position"));
  fr.radius = h5::read_doubles(g.get(), "radius");
  fr.velocity = to_vec3(h5::read_doubles(g.get(), "velocity"));
  fr.angular_velocity = to_vec3(h5::read_doubles(g.get(), "angular_velocity"));
  for (std::size_t i = 0; i < fr.size(); ++i) {
    const auto& p = fr.position[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(
          fmt::format("{}: particle {} (id {}) has a non-finite position; the run "
                      "diverged before this frame was written",
                      where, i, fr.id[i]));
    if (!(fr.radius[i] > 0.0) || !std::isfinite(fr.radius[i]))
      throw InputError(
          fmt::format("{}: particle {} (id {}) has radius {}; radii must be "
                      "positive and finite",
                      where, i, fr.id[i], fr.radius[i]));
    for (const auto* v : {&fr.velocity[i], &fr.angular_velocity[i]})
      if (!std::isfinite((*v)[0]) || !std::isfinite((*v)[1]) || !std::isfinite((*v)[2]))
        throw InputError(
            fmt::format("{}: particle {} (id {}) has a non-finite velocity", where, i, fr.id[i]));
  }
  return fr;
}

std::vector<HistorySample> SnapshotReader::history() const {
  std::vector<HistorySample> out;
  if (!h5::exists(impl_->file.get(), "history")) return out;
  auto g = h5::open_group(impl_->file.get(), "history");
  auto d = [&](const char* k) {
    return h5::exists(g.get(), k) ? h5::read_doubles(g.get(), k) : std::vector<double>{};
  };
  auto i = [&](const char* k) {
    return h5::exists(g.get(), k) ? h5::read_ints(g.get(), k) : std::vector<std::int64_t>{};
  };
  const auto t = d("time_s"), mass = d("mass_inside_kg"), ke = d("kinetic_energy_j"),
             mr = d("mechanical_ratio"), ov = d("max_overlap_ratio");
  const auto step = i("step"), inside = i("particles_inside"), contacts = i("contacts");
  auto at = [](const auto& v, std::size_t k) {
    return k < v.size() ? v[k] : typename std::decay_t<decltype(v)>::value_type{};
  };
  for (std::size_t k = 0; k < t.size(); ++k)
    out.push_back({t[k], at(step, k), at(mass, k), at(inside, k), at(ke, k), at(mr, k), at(ov, k),
                   at(contacts, k)});
  return out;
}

}  // namespace silosense::io
