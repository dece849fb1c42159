#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>
#include <tuple>
#include <utility>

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

// Bounds of the numbers a run file may hold: far beyond any silo, yet catching garbage.
constexpr double kMaxLength_m = 1e6;   // positions, silo sizes
constexpr double kMaxSpeed_m_s = 1e6;  // velocities, angular velocities (rad/s)
constexpr double kMaxTime_s = 1e12;    // frame and history times
constexpr double kMaxRadius_m = 1e3;   // a grain
constexpr double kMaxForce_N = 1e15;   // a wall contact force

// A number attribute that must be present (or has a default) and lie in [lo, hi].
double number(hid_t obj, const char* key, const std::string& where, double lo, double hi,
              std::optional<double> fallback = std::nullopt) {
  const auto v = h5::read_attr_double(obj, key, where);
  if (!v) {
    if (fallback) return *fallback;
    throw InputError(fmt::format(
        "{}: attribute '{}' is missing; the file is damaged or was not written by silosense", where,
        key));
  }
  if (!std::isfinite(*v) || *v < lo || *v > hi)
    throw InputError(fmt::format(
        "{}: attribute '{}' is {}, outside [{:g}, {:g}]; the file is damaged or was not written "
        "by silosense: restore it or write it again",
        where, key, *v, lo, hi));
  return *v;
}

SiloGeometry read_silo(hid_t file, const std::string& path) {
  const std::string where = path + ": /silo";
  auto g = h5::open_group(file, "silo");
  if (!g.valid())
    throw InputError(fmt::format("{}: group cannot be opened; the file is damaged", where));
  SiloGeometry silo;
  // Strictly positive sizes: a radius or height of 0 would make every volume 0 or divide by 0.
  silo.radius_m = number(g.get(), "radius_m", where, 1e-6, kMaxLength_m);
  silo.height_m = number(g.get(), "height_m", where, 1e-6, kMaxLength_m);
  silo.floor_z_m = number(g.get(), "floor_z_m", where, -kMaxLength_m, kMaxLength_m);
  h5::read_silo_shape(g.get(), where, silo);
  if (h5::exists(g.get(), "gates")) {
    auto gates = h5::open_group(g.get(), "gates");
    for (const auto& name : h5::member_names(gates.get())) {
      const std::string at = fmt::format("{}: /silo/gates/{}", path, name);
      auto gg = h5::open_group(gates.get(), name);
      if (!gg.valid())
        throw InputError(fmt::format("{}: group cannot be opened; the file is damaged", at));
      Gate gate;
      gate.name = h5::read_attr_string(gg.get(), "name", at).value_or(name);
      gate.shape = h5::read_attr_string(gg.get(), "shape", at).value_or("rectangle");
      if (gate.shape != "rectangle" && gate.shape != "circle")
        throw InputError(fmt::format(
            "{}: attribute 'shape' is '{}', not 'rectangle' or 'circle'; the file is damaged", at,
            gate.shape));
      gate.center_x_m = number(gg.get(), "center_x_m", at, -kMaxLength_m, kMaxLength_m, 0.0);
      gate.center_y_m = number(gg.get(), "center_y_m", at, -kMaxLength_m, kMaxLength_m, 0.0);
      gate.size_x_m = number(gg.get(), "size_x_m", at, 0.0, kMaxLength_m, 0.0);
      gate.size_y_m = number(gg.get(), "size_y_m", at, 0.0, kMaxLength_m, 0.0);
      gate.radius_m = number(gg.get(), "radius_m", at, 0.0, kMaxLength_m, 0.0);
      gate.open_time_s = number(gg.get(), "open_time_s", at, -kMaxTime_s, kMaxTime_s, 0.0);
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

// The datasets of a frame and their columns.
constexpr struct {
  const char* name;
  int cols;
} kFrameDatasets[] = {{"position", 3}, {"radius", 1}, {"velocity", 3}, {"angular_velocity", 3}};

// True when the frame's datasets are a strict prefix of what the writer writes, in its order
// (id, position, radius, velocity, angular_velocity; the optional wall_contacts group comes
// before them, so a frame cut off inside it lacks 'id'): a frame cut off while being written.
bool cut_off(hid_t g) {
  bool missing = false;
  for (const char* name : {"id", "position", "radius", "velocity", "angular_velocity"}) {
    const bool there = h5::exists(g, name);
    if (there && missing) return false;
    missing = missing || !there;
  }
  return missing;
}

// Why the frame's datasets do not fit together ("" when they do), for `n` = rows of id.
std::string frame_shape_problem(hid_t g, hsize_t n) {
  for (const auto& e : kFrameDatasets) {
    const auto s = h5::shape(g, e.name);
    const bool ok = e.cols == 1 ? (s.size() == 1 && s[0] == n)
                                : (s.size() == 2 && s[0] == n && s[1] == hsize_t(e.cols));
    if (!ok)
      return fmt::format("dataset '{}' is {} (expected {}{})", e.name, shape_text(s), n,
                         e.cols == 1 ? "" : fmt::format("x{}", e.cols));
  }
  return "";
}

// /frames/NNNNNN/wall_contacts: shapes, wall indices and finite values checked.
WallContacts read_wall_contacts(hid_t frame, const std::string& frame_where) {
  const std::string where = frame_where + ": wall_contacts";
  auto g = h5::open_group(frame, "wall_contacts");
  if (!g.valid())
    throw InputError(fmt::format("{}: the group cannot be opened; the file is damaged", where));
  WallContacts c;
  if (h5::exists(g.get(), "walls")) {
    auto walls = h5::open_group(g.get(), "walls");
    if (!walls.valid())
      throw InputError(
          fmt::format("{}/walls: the group cannot be opened; the file is damaged", where));
    for (const auto& name : h5::member_names(walls.get())) {
      const std::string at = fmt::format("{}/walls/{}", where, name);
      auto w = h5::open_group(walls.get(), name);
      if (!w.valid())
        throw InputError(fmt::format("{}: the group cannot be opened; the file is damaged", at));
      WallContacts::Wall wall;
      wall.name = h5::read_attr_string(w.get(), "name", at).value_or(name);
      wall.kind = h5::read_attr_string(w.get(), "kind", at).value_or("");
      wall.material = h5::read_attr_string(w.get(), "material", at).value_or("");
      c.walls.push_back(std::move(wall));
    }
  }
  const auto ws = h5::shape(g.get(), "wall");
  if (ws.size() != 1)
    throw InputError(fmt::format(
        "{}: dataset 'wall' is {} (expected M); the file is damaged or was not written by "
        "silosense",
        where, shape_text(ws)));
  const hsize_t m = ws[0];
  for (const auto& [name, cols] : {std::pair{"particle_id", 1}, std::pair{"point", 3},
                                   std::pair{"force", 3}, std::pair{"split", 3}}) {
    const auto sh = h5::shape(g.get(), name);
    const bool ok = cols == 1 ? (sh.size() == 1 && sh[0] == m)
                              : (sh.size() == 2 && sh[0] == m && sh[1] == hsize_t(cols));
    if (!ok)
      throw InputError(fmt::format(
          "{}: dataset '{}' is {} (expected {}{}); the file is damaged or was not written by "
          "silosense",
          where, name, shape_text(sh), m, cols == 1 ? "" : "x3"));
  }
  c.wall = h5::read_ints(g.get(), "wall", where);
  c.particle_id = h5::read_ints(g.get(), "particle_id", where);
  c.point = to_vec3(h5::read_doubles(g.get(), "point", where));
  c.force = to_vec3(h5::read_doubles(g.get(), "force", where));
  c.split = to_vec3(h5::read_doubles(g.get(), "split", where));
  if (c.wall.size() != m || c.particle_id.size() != m || c.point.size() != m ||
      c.force.size() != m || c.split.size() != m)
    throw InputError(
        fmt::format("{}: datasets changed size while read; the file is damaged", where));
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (c.wall[k] < 0 || static_cast<std::size_t>(c.wall[k]) >= c.walls.size())
      throw InputError(fmt::format(
          "{}: contact {} names wall {} (dataset 'wall'), but the frame lists {} walls; the file "
          "is damaged",
          where, k, c.wall[k], c.walls.size()));
    for (const auto& [v, dataset, limit] : {std::tuple{&c.point[k], "point", kMaxLength_m},
                                            std::tuple{&c.force[k], "force", kMaxForce_N},
                                            std::tuple{&c.split[k], "split", kMaxForce_N}})
      for (double x : *v)
        if (!std::isfinite(x) || std::abs(x) > limit)
          throw InputError(fmt::format(
              "{}: contact {} has a non-finite value or one beyond {:g} ({}, {}, {} in dataset "
              "'{}'); the file is damaged",
              where, k, limit, (*v)[0], (*v)[1], (*v)[2], dataset));
  }
  return c;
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
  // A run that `simulate` is still writing is read at its last flushed frame. While the writer
  // is between two flushes the file on disk can be briefly inconsistent: then the whole scan is
  // tried again (for up to 10 s: the writer flushes at every frame, and a loaded machine can
  // stretch the time between two) before the file is called damaged.
  const bool live = h5::being_written(path);
  const int attempts = live ? 100 : 1;
  for (int attempt = 1;; ++attempt) {
    try {
      open(path);
      return;
    } catch (const InputError&) {
      if (attempt >= attempts) throw;
    }
    impl_->file.reset();
    impl_->frames.clear();
    impl_->info = RunInfo{};
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

void SnapshotReader::open(const std::string& path) {
  impl_->file = h5::open_file_readonly(path);
  if (!impl_->file.valid())
    throw InputError(
        fmt::format("{}: not a readable HDF5 file ({}; truncated or damaged?); rerun "
                    "the simulation or restore the file",
                    path, h5::error_text()));
  const hid_t f = impl_->file.get();
  const std::string root = path + ": /";
  const auto format = h5::read_attr_string(f, "format", root);
  if (!format || *format != kSnapshotFormat)
    throw InputError(
        fmt::format("{}: root attribute 'format' is '{}', expected '{}'; this is "
                    "not a silosense snapshot file (a surface file? use it where "
                    "surfaces are expected)",
                    path, format.value_or("missing"), kSnapshotFormat));
  const auto version = h5::read_attr_int(f, "version", root);
  if (!version || *version < 1 || *version > kSnapshotVersion)
    throw InputError(
        fmt::format("{}: snapshot format version {} is not supported (this build "
                    "reads 1 to {}); upgrade silosense",
                    path, version ? std::to_string(*version) : "missing", kSnapshotVersion));
  impl_->info.format_version = static_cast<int>(*version);
  impl_->info.scenario_name = h5::read_attr_string(f, "scenario_name", root).value_or("");
  impl_->info.scenario_text = h5::read_attr_string(f, "scenario", root).value_or("");
  impl_->info.tool_version = h5::read_attr_string(f, "tool_version", root).value_or("");
  if (h5::exists(f, "silo")) impl_->info.silo = read_silo(f, path);
  if (h5::exists(f, "material")) {
    auto g = h5::open_group(f, "material");
    for (const auto& name : h5::member_names(g.get())) {
      const std::string where = fmt::format("{}: /material/{}", path, name);
      auto mg = h5::open_group(g.get(), name);
      if (!mg.valid())
        throw InputError(fmt::format("{}: group cannot be opened; the file is damaged", where));
      MaterialRecord m{name, {}};
      for (const auto& key : h5::attr_names(mg.get())) {
        const auto v = h5::read_attr_double(mg.get(), key, where);
        // An infinite stiffness is a rigid wall; NaN is damage.
        if (v && std::isnan(*v))
          throw InputError(fmt::format(
              "{}: attribute '{}' is NaN; material properties must be numbers: the file is "
              "damaged",
              where, key));
        if (v) m.properties.emplace_back(key, *v);
      }
      impl_->info.materials.push_back(std::move(m));
    }
  }
  if (!h5::exists(f, "frames"))
    throw InputError(fmt::format("{}: group /frames is missing; the file is damaged", path));
  auto frames = h5::open_group(f, "frames");
  if (!frames.valid())
    throw InputError(fmt::format("{}: group /frames cannot be opened; the file is damaged", path));
  const auto names = h5::member_names(frames.get());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string& name = names[k];
    const std::string where = fmt::format("{}: frame {}", path, name);
    auto g = h5::open_group(frames.get(), name);
    if (!g.valid()) continue;
    FrameMeta m;
    m.name = name;
    // A frame without its attributes was cut off while being written: skip it, keep the rest.
    if (!h5::read_attr_double(g.get(), "time_s", where)) continue;
    m.time_s = number(g.get(), "time_s", where, -kMaxTime_s, kMaxTime_s);
    const auto step = h5::read_attr_int(g.get(), "step", where).value_or(0);
    if (step < 0)
      throw InputError(fmt::format(
          "{}: attribute 'step' is {}; a step count cannot be negative: the file is damaged", where,
          step));
    m.step = step;
    m.discharged_mass_kg = number(g.get(), "discharged_mass_kg", where, 0.0, 1e15, 0.0);
    m.stage = h5::read_attr_string(g.get(), "stage", where).value_or("");
    if (!m.stage.empty() && m.stage != kStageFill && m.stage != kStageSettle &&
        m.stage != kStageDischarge)
      throw InputError(fmt::format(
          "{}: attribute 'stage' is '{:.40}', not 'fill', 'settle' or 'discharge'; the file is "
          "damaged or was not written by silosense",
          where, m.stage));
    const auto s = h5::shape(g.get(), "id");
    // The last frame of a run killed (or still being written) mid-frame lacks the datasets
    // after the one being written: skipped like a frame without attributes. Any other gap is
    // damage, which reading the frame reports.
    if (k + 1 == names.size() && cut_off(g.get())) continue;
    m.particle_count = s.size() == 1 ? s[0] : 0;
    m.has_wall_contacts = h5::exists(g.get(), "wall_contacts");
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
  if (!g.valid())
    throw InputError(fmt::format("{}: the group cannot be opened; the file is damaged", where));
  const auto id_shape = h5::shape(g.get(), "id");
  if (id_shape.size() != 1)
    throw InputError(fmt::format("{}: dataset 'id' is {} (expected N); the file is damaged", where,
                                 shape_text(id_shape)));
  const hsize_t n = id_shape[0];
  if (const std::string problem = frame_shape_problem(g.get(), n); !problem.empty())
    throw InputError(
        fmt::format("{}: {}; the file is damaged or was not written by silosense", where, problem));
  Frame fr;
  fr.time_s = m.time_s;
  fr.step = m.step;
  fr.discharged_mass_kg = m.discharged_mass_kg;
  fr.stage = m.stage;
  fr.id = h5::read_ints(g.get(), "id", where);
  fr.position = to_vec3(h5::read_doubles(g.get(), "position", where));
  fr.radius = h5::read_doubles(g.get(), "radius", where);
  fr.velocity = to_vec3(h5::read_doubles(g.get(), "velocity", where));
  fr.angular_velocity = to_vec3(h5::read_doubles(g.get(), "angular_velocity", where));
  if (fr.position.size() != n || fr.radius.size() != n || fr.velocity.size() != n ||
      fr.angular_velocity.size() != n || fr.id.size() != n)
    throw InputError(
        fmt::format("{}: datasets changed size while read; the file is damaged", where));
  // A grain larger than the silo is garbage too.
  const double max_radius =
      impl_->info.silo ? std::min(kMaxRadius_m, impl_->info.silo->radius_m) : kMaxRadius_m;
  const auto bad_vector = [](const Vec3& v, double limit) {
    for (double c : v)
      if (!std::isfinite(c) || std::abs(c) > limit) return true;
    return false;
  };
  for (std::size_t i = 0; i < fr.size(); ++i) {
    const auto& p = fr.position[i];
    if (bad_vector(p, kMaxLength_m))
      throw InputError(fmt::format(
          "{}: particle {} (id {}) has a non-finite position or one beyond {:g} m ({}, {}, {} in "
          "dataset 'position'); the run diverged before this frame was written, or the file is "
          "damaged",
          where, i, fr.id[i], kMaxLength_m, p[0], p[1], p[2]));
    if (!(fr.radius[i] > 0.0) || !(fr.radius[i] <= max_radius))
      throw InputError(
          fmt::format("{}: particle {} (id {}) has radius {} (dataset 'radius'); radii must be "
                      "positive and at most {:g} m{}; the file is damaged",
                      where, i, fr.id[i], fr.radius[i], max_radius,
                      impl_->info.silo ? " (the silo radius)" : ""));
    for (const auto& [v, dataset] : {std::pair{&fr.velocity[i], "velocity"},
                                     std::pair{&fr.angular_velocity[i], "angular_velocity"}})
      if (bad_vector(*v, kMaxSpeed_m_s))
        throw InputError(fmt::format(
            "{}: particle {} (id {}) has a non-finite velocity or one beyond {:g} ({}, {}, {} in "
            "dataset '{}'); the file is damaged",
            where, i, fr.id[i], kMaxSpeed_m_s, (*v)[0], (*v)[1], (*v)[2], dataset));
  }
  if (m.has_wall_contacts) fr.wall_contacts = read_wall_contacts(g.get(), where);
  return fr;
}

std::vector<HistorySample> SnapshotReader::history() const {
  std::vector<HistorySample> out;
  if (!h5::exists(impl_->file.get(), "history")) return out;
  const std::string where = impl_->path + ": /history";
  auto g = h5::open_group(impl_->file.get(), "history");
  if (!g.valid())
    throw InputError(fmt::format("{}: the group cannot be opened; the file is damaged", where));
  auto d = [&](const char* k) {
    return h5::exists(g.get(), k) ? h5::read_doubles(g.get(), k, where) : std::vector<double>{};
  };
  auto i = [&](const char* k) {
    return h5::exists(g.get(), k) ? h5::read_ints(g.get(), k, where) : std::vector<std::int64_t>{};
  };
  const auto t = d("time_s"), mass = d("mass_inside_kg"), ke = d("kinetic_energy_j"),
             mr = d("mechanical_ratio"), ov = d("max_overlap_ratio");
  const auto step = i("step"), inside = i("particles_inside"), contacts = i("contacts");
  const auto bad = [&](const char* column, std::size_t k, const std::string& value,
                       const char* rule) {
    throw InputError(fmt::format("{}: dataset '{}', row {} is {}; {}: the file is damaged", where,
                                 column, k, value, rule));
  };
  for (std::size_t k = 0; k < t.size(); ++k)
    if (!std::isfinite(t[k]) || std::abs(t[k]) > kMaxTime_s)
      bad("time_s", k, fmt::format("{}", t[k]), "times must be finite");
  // Imported runs store NaN where the dump gives no mass ("unknown"); an infinite mass or
  // energy is damage. The two ratios are left alone: the engine writes an infinite mechanical
  // ratio while no force acts (the bed at rest, or empty).
  for (const auto& [column, v] :
       {std::pair{"mass_inside_kg", &mass}, std::pair{"kinetic_energy_j", &ke}})
    for (std::size_t k = 0; k < v->size(); ++k)
      if (std::isinf((*v)[k]))
        bad(column, k, fmt::format("{}", (*v)[k]), "values must be finite (or NaN: unknown)");
  for (std::size_t k = 0; k < step.size(); ++k)
    if (step[k] < 0) bad("step", k, std::to_string(step[k]), "steps cannot be negative");
  for (std::size_t k = 0; k < inside.size(); ++k)
    if (inside[k] < 0)
      bad("particles_inside", k, std::to_string(inside[k]), "counts cannot be negative");
  auto at = [](const auto& v, std::size_t k) {
    return k < v.size() ? v[k] : typename std::decay_t<decltype(v)>::value_type{};
  };
  for (std::size_t k = 0; k < t.size(); ++k)
    out.push_back({t[k], at(step, k), at(mass, k), at(inside, k), at(ke, k), at(mr, k), at(ov, k),
                   at(contacts, k)});
  return out;
}

}  // namespace silosense::io
