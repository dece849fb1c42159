#include "silosense/inventory/silo_file.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "silosense/io/silo_shape.h"
#include "silosense/io/toml_reader.h"

namespace silosense::inventory {

using io::Range;

namespace {

void read_silo(io::TableReader& root, SiloFile& f) {
  auto silo = root.table("silo");
  if (!silo) {
    if (!root.has("silo"))
      root.problem("silo", "missing table [silo] with diameter_m and height_m (metres); add it");
    return;
  }
  f.diameter_m = silo->required_number("diameter_m", Range::positive(), "m", 1.0);
  f.diameter_where = silo->where("diameter_m");
  f.height_m = silo->required_number("height_m", Range::positive(), "m", 1.0);
  f.mount_height_m = silo->optional_number("mount_height_m", Range::positive(), "m");
  f.gate_theta_deg = silo->number("gate_theta_deg", 0.0, Range::closed(-360.0, 360.0), "deg");
  f.roof_angle_deg = silo->number("roof_angle_deg", 0.0, Range::half_open(0.0, 80.0), "deg");
  silo->finish();
}

void read_material(io::TableReader& root, SiloFile& f, io::Problems& problems) {
  const std::string names = fmt::format("{}", fmt::join(bulk_solid_names(), ", "));
  auto m = root.table("material");
  if (!m) {
    if (!root.has("material"))
      root.problem("material",
                   fmt::format("missing table [material] with name = one of {}; add it", names));
    return;
  }
  const std::optional<std::string> name = m->optional_choice("name", bulk_solid_names());
  if (!m->has("name")) m->problem("name", fmt::format("missing; name the grain, one of {}", names));
  const std::string density = m->choice("density", "constant", {"constant", "janssen"});
  f.density = density == "janssen" ? DensityModel::kJanssen : DensityModel::kConstant;
  const auto rho = m->optional_number("bulk_density_kg_m3", Range::positive(), "kg/m3");
  const auto mu = m->optional_number("wall_friction", Range::non_negative());
  const auto k = m->optional_number("lateral_pressure_ratio", Range::open(0.0, 1.0));
  f.density_uncertainty =
      0.01 * m->number("density_uncertainty_percent", 0.0, Range::half_open(0.0, 100.0), "%");
  m->finish();
  if (!name) return;
  f.solid = bulk_solid(*name);
  if (rho) f.solid.bulk_density_kg_m3 = *rho;
  if (mu) f.solid.wall_friction = *mu;
  if (k) f.solid.lateral_pressure_ratio = *k;
  problems.append(f.solid.check(fmt::format("{}: [material] {}", m->where(), *name)));
}

void read_sensors(io::TableReader& root, const toml::table& raw, SiloFile& f) {
  auto sensors = root.table("sensors");
  if (!sensors) return;
  f.default_noise_m = sensors->number("noise_m", 0.0, Range::non_negative(), "m");
  const toml::table* table = raw["sensors"].as_table();
  std::vector<std::optional<double>> own_noise;
  for (const auto& [key, node] : *table) {
    if (!node.is_table()) continue;  // finish() names it
    const std::string name(key.str());
    auto t = sensors->table(name);
    SensorMount s;
    s.name = name;
    s.where = t->where();
    s.x_m = t->optional_number("x_m", Range::any(), "m");
    s.y_m = t->optional_number("y_m", Range::any(), "m");
    if (t->has("x_m") != t->has("y_m")) {
      const char* given = t->has("x_m") ? "x_m" : "y_m";
      t->problem(given, fmt::format("given without {}; give both x_m and y_m (silo frame, "
                                    "metres) or neither (the layout's position)",
                                    t->has("x_m") ? "y_m" : "x_m"));
    }
    s.mount_height_m = t->optional_number("mount_height_m", Range::positive(), "m");
    own_noise.push_back(t->optional_number("noise_m", Range::non_negative(), "m"));
    t->finish();
    f.sensors.push_back(std::move(s));
  }
  sensors->finish();
  for (std::size_t i = 0; i < f.sensors.size(); ++i)
    f.sensors[i].noise_m = own_noise[i].value_or(f.default_noise_m);
}

void read_cleaning(io::TableReader& root, SiloFile& f, io::Problems& problems) {
  auto c = root.table("cleaning");
  if (!c) return;
  CleaningRules& r = f.cleaning;
  r.outside_tolerance_m =
      c->number("outside_tolerance_m", r.outside_tolerance_m, Range::non_negative(), "m");
  r.spike_half_window =
      static_cast<int>(c->integer("spike_half_window", r.spike_half_window, 1, 100000));
  r.spike_mad_factor = c->number("spike_mad_factor", r.spike_mad_factor, Range::positive());
  r.spike_min_m = c->number("spike_min_m", r.spike_min_m, Range::non_negative(), "m");
  r.stuck_count = static_cast<int>(c->integer("stuck_count", r.stuck_count, 2, 100000000));
  r.stuck_tolerance_m =
      c->number("stuck_tolerance_m", r.stuck_tolerance_m, Range::non_negative(), "m");
  r.stuck_motion_m = c->number("stuck_motion_m", r.stuck_motion_m, Range::non_negative(), "m");
  c->finish();
  problems.append(r.check(fmt::format("{}: [cleaning]", c->where())));
}

}  // namespace

double SiloFile::mount_height_of(const std::string& name) const {
  if (const SensorMount* s = sensor(name); s && s->mount_height_m) return *s->mount_height_m;
  return mount_height_m.value_or(height_m);
}

double SiloFile::mount_height_of(const std::string& name, double x_m, double y_m) const {
  if (const SensorMount* s = sensor(name); s && s->mount_height_m) return *s->mount_height_m;
  if (mount_height_m) return *mount_height_m;
  io::SiloGeometry roof;
  roof.radius_m = radius_m();
  roof.height_m = height_m;
  roof.roof_angle_deg = roof_angle_deg;
  return io::mount_height_at(roof, x_m, y_m);
}

const SensorMount* SiloFile::sensor(const std::string& name) const {
  for (const SensorMount& s : sensors)
    if (s.name == name) return &s;
  return nullptr;
}

SiloFile parse_silo_file(const std::string& text, const std::string& where) {
  if (text.size() > kMaxSiloFileBytes) {
    throw io::InputError(fmt::format(
        "{}: {} bytes; a silo file is a few dozen lines, at most {} bytes: is it the right file?",
        where, text.size(), kMaxSiloFileBytes));
  }
  const io::TomlDocument doc = io::parse_toml_text(text, where);
  io::Problems problems;
  io::TableReader root(doc.root, doc.path, "", problems);
  SiloFile f;
  f.path = where;
  read_silo(root, f);
  read_material(root, f, problems);
  read_sensors(root, doc.root, f);
  read_cleaning(root, f, problems);
  root.finish();
  problems.throw_if_any();
  return f;
}

SiloFile read_silo_file(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw io::InputError(fmt::format("{}: cannot open the silo file; check the path", path));
  if (size > kMaxSiloFileBytes) {
    throw io::InputError(fmt::format(
        "{}: {} bytes; a silo file is a few dozen lines, at most {} bytes: is it the right file?",
        path, size, kMaxSiloFileBytes));
  }
  std::ifstream is(path, std::ios::binary);
  if (!is) throw io::InputError(fmt::format("{}: cannot open the silo file; check the path", path));
  std::stringstream ss;
  ss << is.rdbuf();
  return parse_silo_file(ss.str(), path);
}

}  // namespace silosense::inventory
