// The fuzz targets: one per reader. Each builds its seed corpus from the project's own valid
// inputs (the shipped scenarios, and files written through our writers) and calls its reader
// through the library's public API; io::InputError and io::RuntimeFailure are what a reader may
// throw, everything else propagates to the driver as a failure.
#include "targets.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "silosense/inventory/readings.h"
#include "silosense/inventory/silo_file.h"
#include "silosense/io/ensemble_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/lammps_dump.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/io/toml_reader.h"
#include "silosense/optimize/error_model.h"
#include "silosense/optimize/layout_file.h"
#include "silosense/scenario/scenario.h"
#include "silosense/scenario/silo_run.h"
#include "silosense/scenario/triaxial.h"
#include "silosense/surface/surface_file.h"

namespace fs = std::filesystem;

namespace silosense::fuzz {

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error("fuzz driver: cannot write " + path);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("fuzz driver: cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

namespace {

// Runs a reader; what it throws goes to the driver, which sorts the good outcomes from failures.
template <class F>
Outcome guarded(F&& f) {
  f();
  return Outcome::kAccepted;
}

std::string deep(std::string_view open, std::string_view close, std::size_t depth,
                 std::string_view inner) {
  std::string s;
  s.reserve(depth * (open.size() + close.size()) + inner.size());
  for (std::size_t i = 0; i < depth; ++i) s += open;
  s += inner;
  for (std::size_t i = 0; i < depth; ++i) s += close;
  return s;
}

// A nesting depth far beyond any limit a reader may impose (a hostile file).
constexpr std::size_t kDeep = 60000;

// ---- TOML scenarios -------------------------------------------------------------------------

std::vector<std::string> scenario_corpus(const Context& c) {
  std::vector<std::string> paths;
  for (const auto& e : fs::directory_iterator(fs::path(c.source_dir) / "data" / "scenarios"))
    if (e.path().extension() == ".toml") paths.push_back(e.path().string());
  std::sort(paths.begin(), paths.end());
  paths.push_back(c.source_dir + "/tests/scenario/data/drop_test.toml");
  std::vector<std::string> out;
  for (const auto& p : paths) out.push_back(read_bytes(p));
  return out;
}

Outcome run_scenario(const std::string& text, std::uint64_t variant, const Context& c,
                     std::string* name) {
  *name = "fuzz.toml";
  return guarded([&] {
    if (variant % 8 == 0) {  // the file route now and then
      const std::string path = c.scratch + "/fuzz.toml";
      write_bytes(path, text);
      *name = path;
      (void)io::parse_toml_file(path);
    } else {
      (void)io::parse_toml_text(text, "fuzz.toml");
    }
    // The scenario reader its table asks for; a file without either is a generic scenario.
    if (text.find("[triaxial") != std::string::npos)
      (void)scenario::parse_triaxial_scenario(text, "fuzz.toml");
    else if (text.find("[silo") != std::string::npos)
      (void)scenario::parse_silo_scenario(text, "fuzz.toml");
    else
      (void)scenario::parse_scenario(text, "fuzz.toml");
  });
}

// Nesting by arrays, inline tables, dotted keys and table headers.
std::vector<Regression> toml_deep(const std::string& head) {
  return {{"deep-arrays", head + "x = " + deep("[", "]", kDeep, "1") + "\n"},
          {"deep-inline-tables", head + "x = " + deep("{b = ", "}", kDeep, "1") + "\n"},
          {"deep-dotted-key", head + "x" + deep(".a", "", kDeep, " = 1\n")},
          {"deep-table-header", head + "[x" + deep(".a", "", kDeep, "]\ny = 1\n")}};
}

// ---- The plant's silo file ------------------------------------------------------------------

std::vector<std::string> silo_corpus(const Context&) {
  return {R"([silo]
diameter_m = 0.6
height_m = 0.5
mount_height_m = 0.58
gate_theta_deg = 90

[material]
name = "corn"
density = "janssen"
bulk_density_kg_m3 = 700
wall_friction = 0.35
lateral_pressure_ratio = 0.45
density_uncertainty_percent = 3

[sensors]
noise_m = 0.002

[sensors.S1]
x_m = 0.1
y_m = -0.05
mount_height_m = 0.62
noise_m = 0.004

[sensors.S2]
mount_height_m = 0.6

[cleaning]
spike_half_window = 4
stuck_tolerance_m = 0.0005
)",
          R"([silo]
diameter_m = 0.3
height_m = 0.3
mount_height_m = 0.35
[material]
name = "corn"
bulk_density_kg_m3 = 700
)"};
}

Outcome run_silo(const std::string& text, std::uint64_t, const Context&, std::string* name) {
  *name = "fuzz.silo.toml";
  return guarded([&] { (void)inventory::parse_silo_file(text, "fuzz.silo.toml"); });
}

// ---- layouts.json and its error models ------------------------------------------------------

std::string layouts_v2() {
  optimize::LayoutReport r;
  r.layout.name = "optimized-k2";
  r.layout.silo_radius_m = 0.3;
  r.layout.sensor_model = "radar";
  r.layout.sensors = {{0.1, 0.0}, {0.2, 2.0}};
  r.evaluations = 120;
  r.wall_time_s = 0.5;
  r.termination = "max evaluations";
  r.held_out.push_back({"material", {0.08, 0.06, 0.11}, {}, {{"m1", 0.05}, {"m2", 0.08}}});
  r.held_out.push_back({"all", {0.09, 0.07, 0.12}, {}, {{"m1", 0.06}, {"m2", 0.09}}});
  optimize::LayoutReport pair = r;
  pair.layout.name = "1/6D-pair";
  pair.layout.sensors = {{0.1, 0.0}, {0.1, std::numbers::pi}};
  pair.held_out.clear();
  optimize::LayoutFileHeader h;
  h.tool_version = "0.1.0";
  h.estimator = "tin";
  h.objective = "max";
  h.scale = "current";
  h.frame = "gate";
  h.install_gate_theta_deg = 90.0;
  optimize::RunSettings s;
  s.train_files = {"a.surfaces.h5", "b.surfaces.h5"};
  s.estimator = "tin";
  s.sensor = "radar";
  s.beam_half_angle_deg = 7.5;
  s.noise_sigma_m = 0.002;
  s.gate_angles_deg = {0.0, 90.0};
  s.robust = "mount";
  h.settings = s;
  h.constraints.wall_clearance_m = 0.04;
  h.constraints.min_spacing_m = 0.08;
  h.constraints.forbidden = {{0.0, 0.0, 0.05}};
  h.capacity_height_m = 0.5;
  h.training_members = {"m1", "m2"};
  h.axes = {{"material", {"corn", "wheat"}}};
  h.silo_diameter_m = 0.6;
  h.validation_schemes = {"material"};
  h.validation_folds = 2;
  h.bootstrap_draws = 500;
  h.chosen_sensors = 2;
  return optimize::layouts_to_json(h, {r, pair});
}

std::vector<std::string> layouts_corpus(const Context&) {
  return {layouts_v2(),
          R"({"format": "silosense-layouts", "version": 1, "layouts": [
  {"name": "hand", "silo_radius_m": 0.8, "sensor_model": "laser",
   "sensors": [{"x_m": 0.1, "y_m": -0.2}, {"r_m": 0.4, "theta_deg": 30}]}]}
)"};
}

Outcome run_layouts(const std::string& text, std::uint64_t variant, const Context&,
                    std::string* name) {
  *name = "fuzz.layouts.json";
  return guarded([&] {
    if (variant % 2 == 0)
      (void)optimize::parse_layout_document(text, "fuzz.layouts.json");
    else
      (void)optimize::parse_layouts_json(text, "fuzz.layouts.json");
  });
}

std::vector<Regression> json_deep(const std::string& head) {
  return {{"deep-arrays", head + deep("[", "]", kDeep, "1") + "}\n"},
          {"deep-objects", head + deep("{\"a\": ", "}", kDeep, "1") + "}\n"}};
}

std::vector<std::string> errors_corpus(const Context&) {
  optimize::ErrorModel m;
  m.layout = "optimized-k2";
  m.estimator = "tin";
  m.capacity_m3 = 0.1413716694115407;
  m.optimism_factor = 1.25;
  m.members = {"m1", "m2"};
  for (std::uint32_t mask : {3u, 1u, 2u}) {
    optimize::SubsetModel s;
    s.mask = mask;
    s.estimate.offset_m3 = 0.001 * mask;
    s.estimate.weights_m2 = Eigen::VectorXd::Constant(mask == 3u ? 2 : 1, 0.07);
    s.member = {0, 0, 1, 1};
    s.fill_fraction = {0.9, 0.5, 0.8, 0.2};
    s.state = {optimize::BedState::kAtRest, optimize::BedState::kDischarging,
               optimize::BedState::kFilling, optimize::BedState::kDischarging};
    s.residual = {0.01, -0.02, 0.005, 1e-17};
    m.subsets.push_back(s);
  }
  optimize::ErrorModel plain = m;
  plain.layout = "1/6D-pair";
  plain.subsets.resize(1);
  return {io::json_text(optimize::error_models_json({m, plain}))};
}

Outcome run_errors(const std::string& text, std::uint64_t, const Context&, std::string* name) {
  *name = "fuzz.errors.json";
  return guarded([&] { (void)optimize::parse_error_models(text, "fuzz.errors.json"); });
}

// ---- ensemble.json --------------------------------------------------------------------------

std::vector<std::string> ensemble_corpus(const Context& c) {
  io::Ensemble e;
  e.name = "gates";
  e.base_scenario = "base.toml";
  e.source = "ensemble.toml";
  e.tool_version = "0.1.0";
  e.axes = {"gate", "seed"};
  for (int i = 0; i < 3; ++i) {
    io::EnsembleMember m;
    m.name = "m0" + std::to_string(i) + "-gate-side-seed-" + std::to_string(i);
    m.parameters = {{"gate", "side"}, {"seed", std::to_string(i)}};
    m.status = i == 2 ? io::MemberStatus::kFailed : io::MemberStatus::kDone;
    m.scenario = "members/" + m.name + "/scenario.toml";
    m.run = "members/" + m.name + "/run.h5";
    m.surface = "members/" + m.name + "/surface.h5";
    m.log = "members/" + m.name + "/log.txt";
    m.wall_time_s = 1.5 * i;
    if (i == 2) m.error = "jammed";
    e.members.push_back(m);
  }
  const std::string dir = c.scratch + "/ensemble_seed";
  fs::create_directories(dir);
  io::write_ensemble_file(dir, e);
  return {read_bytes(dir + "/" + io::kEnsembleFileName)};
}

Outcome run_ensemble(const std::string& text, std::uint64_t, const Context& c, std::string* name) {
  const std::string path = c.scratch + "/ensemble.json";
  write_bytes(path, text);
  *name = path;
  return guarded([&] { (void)io::read_ensemble_file(path); });
}

// ---- LAMMPS / LIGGGHTS dumps ----------------------------------------------------------------

// A LIGGGHTS "dump custom" frame, as tests/apps/cli_run.h writes it.
std::string liggghts_frame(long timestep, int n) {
  std::ostringstream out;
  out.precision(6);
  out << "ITEM: TIMESTEP\n"
      << timestep << "\nITEM: NUMBER OF ATOMS\n"
      << n << "\nITEM: BOX BOUNDS ff ff ff\n-0.5 0.5\n-0.5 0.5\n0 1.5\n"
      << "ITEM: ATOMS id type type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius "
         "mass \n";
  const double r = 0.02, mass = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  for (int i = 0; i < n; ++i) {
    const int layer = i / 12;
    const double a = 2.0 * std::numbers::pi * (i % 12) / 12.0 + 0.1 * layer;
    const double rr = 0.3 + 0.1 * (layer % 2);
    out << i + 1 << " 1 1 " << rr * std::cos(a) << " " << rr * std::sin(a) << " "
        << r + 0.04 * layer << " 0 0 0 0 0 " << -0.1 * layer << " 0 0 -0.5 " << 0.1 * (i % 3)
        << " 0 0 " << r << " " << mass << " \n";
  }
  return out.str();
}

// Scaled coordinates in an orthogonal box with ITEM: TIME and UNITS; a triclinic box with x y z.
std::string atom_dumps() {
  std::string s =
      "ITEM: UNITS\nsi\nITEM: TIME\n0.25\nITEM: TIMESTEP\n2500\nITEM: NUMBER OF ATOMS\n4\n"
      "ITEM: BOX BOUNDS pp pp ff\n-0.5 0.5\n-0.5 0.5\n0 1\n"
      "ITEM: ATOMS id type xs ys zs diameter density vx vy vz\n";
  for (int i = 0; i < 4; ++i)
    s += std::to_string(i + 1) + " 1 0." + std::to_string(2 + i) + " 0.5 0." +
         std::to_string(1 + i) + " 0.04 2500 0 0 -0.1\n";
  s += "ITEM: TIMESTEP\n3000\nITEM: NUMBER OF ATOMS\n3\n"
       "ITEM: BOX BOUNDS xy xz yz pp pp ff\n-0.5 0.5 0.0\n-0.5 0.5 0.0\n0 1 0.0\n"
       "ITEM: ATOMS id type x y z radius mass omegax omegay omegaz\n";
  for (int i = 0; i < 3; ++i)
    s += std::to_string(i + 7) + " 1 0.1 -0." + std::to_string(i + 1) + " 0.3 0.02 0.08 0 1 0\n";
  return s;
}

std::string gzip(const std::string& text) {
  z_stream z{};
  deflateInit2(&z, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, text.size()) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

std::vector<std::string> dump_corpus(const Context&) {
  const std::string two = liggghts_frame(0, 30) + liggghts_frame(1000, 30);
  return {two, liggghts_frame(500, 13), atom_dumps(), gzip(liggghts_frame(2000, 12))};
}

Outcome run_dump(const std::string& bytes, std::uint64_t variant, const Context& c,
                 std::string* name) {
  // Now and then the mutated text goes in gzipped (the reader inflates), or with a second,
  // intact file (frames ordered across files, duplicate timesteps).
  const std::string path = c.scratch + "/fuzz.dump";
  write_bytes(path, variant % 8 == 1 ? gzip(bytes) : bytes);
  *name = "fuzz.dump";
  std::vector<std::string> paths{path};
  if (variant % 8 == 2) {
    const std::string other = c.scratch + "/intact.dump";
    write_bytes(other, liggghts_frame(1000, 12));
    paths.push_back(other);
  }
  io::DumpReadOptions options;
  options.allow_truncated = (variant / 8) % 2 == 1;
  return guarded([&] {
    io::LammpsDumpReader reader(paths, options);
    for (std::size_t i = 0; i < reader.frame_count(); ++i) (void)reader.read(i);
  });
}

// ---- HDF5: snapshot and surface files -------------------------------------------------------

template <class Write>
std::string written_file(const std::string& path, Write&& write) {
  // The writers record no object times, so the seeds are the same bits on every run.
  write(path);
  return read_bytes(path);
}

io::SiloGeometry seed_silo() {
  io::SiloGeometry silo{0.3, 0.5, 0.0, {}};
  io::Gate centre;
  centre.name = "centre";
  centre.size_x_m = 0.06;
  centre.size_y_m = 0.04;
  centre.open_time_s = 0.25;
  io::Gate round;
  round.name = "round";
  round.shape = "circle";
  round.center_x_m = 0.1;
  round.radius_m = 0.02;
  silo.gates = {centre, round};
  return silo;
}

io::Frame seed_frame(std::size_t n, double t) {
  io::Frame f;
  f.time_s = t;
  f.step = static_cast<std::int64_t>(t * 1000);
  f.discharged_mass_kg = 0.5 * t;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(i);
    f.id.push_back(static_cast<std::int64_t>(100 + i));
    f.position.push_back({0.01 * d, -0.02 * d, 0.3 + t});
    f.radius.push_back(0.01 + 1e-4 * d);
    f.velocity.push_back({d, 2 * d, -t});
    f.angular_velocity.push_back({-d, 0.5, 3.0});
  }
  // Wall contacts (version 3): one on the cylinder per grain, one on the floor.
  io::WallContacts c;
  c.walls = {{"wall", "cylinder", "steel"}, {"floor", "floor", "steel"}};
  for (std::size_t i = 0; i < n; ++i) {
    const double d = static_cast<double>(i);
    c.wall.push_back(i % 2 == 0 ? 0 : 1);
    c.particle_id.push_back(static_cast<std::int64_t>(100 + i));
    c.point.push_back({0.3, 0.0, 0.01 * d});
    c.force.push_back({1.0 + d, 0.0, -0.5});
    c.split.push_back({1.0 + d, -0.5, 0.0});
  }
  f.wall_contacts = c;
  return f;
}

std::vector<std::string> snapshot_corpus(const Context& c) {
  io::RunInfo info;
  info.scenario_name = "fuzz";
  info.scenario_text = "[run]\nduration_s = 1.0\n";
  info.silo = seed_silo();
  info.materials.push_back({"corn", {{"density_kg_m3", 820.0}, {"kn_n_m", 4.5e5}}});
  const std::string a = written_file(c.scratch + "/seed_a.h5", [&](const std::string& p) {
    io::SnapshotWriter w(p, info);
    for (int k = 0; k < 3; ++k) {
      w.append_history({0.1 * k, k, 10.0 - k, 5 - k, 0.25 * k, 1e-3, 0.01, 7});
      w.write_frame(seed_frame(4 + static_cast<std::size_t>(k), 0.1 * k));
    }
  });
  io::RunInfo bare;
  bare.scenario_name = "bare";
  const std::string b = written_file(c.scratch + "/seed_b.h5", [&](const std::string& p) {
    io::SnapshotWriter w(p, bare);
    w.write_frame(seed_frame(3, 0.0));
  });
  return {a, b};
}

Outcome run_snapshot(const std::string& bytes, std::uint64_t, const Context& c, std::string* name) {
  const std::string path = c.scratch + "/fuzz.h5";
  write_bytes(path, bytes);
  *name = path;
  return guarded([&] {
    io::SnapshotReader reader(path);
    (void)reader.info();
    for (std::size_t i = 0; i < reader.frame_count(); ++i) (void)reader.frame(i);
    (void)reader.history();
  });
}

io::HeightField seed_field(double t) {
  io::HeightField f;
  f.nx = 6;
  f.ny = 5;
  f.spacing_m = 0.1;
  f.origin_x_m = -0.25;
  f.origin_y_m = -0.2;
  f.silo_radius_m = 0.3;
  f.time_s = t;
  f.reference_volume_m3 = 0.05;
  f.scenario_name = "fuzz";
  f.frame_name = "000001";
  for (std::size_t j = 0; j < f.ny; ++j)
    for (std::size_t i = 0; i < f.nx; ++i)
      f.height_m.push_back(std::hypot(f.x(i), f.y(j)) > f.silo_radius_m
                               ? io::HeightField::kOutside
                               : 0.2 + 0.01 * static_cast<double>(i + j));
  return f;
}

std::vector<std::string> surface_corpus(const Context& c) {
  surface::FrameVolume v;
  v.tin_volume_m3 = 0.05;
  const std::string a = written_file(c.scratch + "/seed_a.surfaces.h5", [&](const std::string& p) {
    surface::SurfaceWriter w(p, "fuzz", "run.h5", seed_silo());
    w.write_frame(seed_field(0.0), v);
    w.write_frame(seed_field(0.5), v);
  });
  const std::string b = written_file(c.scratch + "/seed_b.surfaces.h5", [&](const std::string& p) {
    surface::SurfaceWriter w(p, "bare", "run.h5");
    w.write_frame(seed_field(1.0), v);
  });
  return {a, b};
}

Outcome run_surface(const std::string& bytes, std::uint64_t variant, const Context& c,
                    std::string* name) {
  const std::string path = c.scratch + "/fuzz.surfaces.h5";
  write_bytes(path, bytes);
  *name = path;
  // Each call opens the file anew, which is most of a case's time under ASan: every case reads
  // the frames, every other one the silo, one in eight asks is_surface_file first.
  return guarded([&] {
    if (variant % 8 == 0) (void)surface::is_surface_file(path);
    if (variant % 2 == 1) (void)surface::read_surface_silo(path);
    (void)surface::read_surface_file(path);
  });
}

// ---- Plant readings (CSV) -------------------------------------------------------------------

std::vector<std::string> readings_corpus(const Context&) {
  return {
      "timestamp,sensor,distance_m\n"
      "2026-03-01T06:00:00Z,S1,2.314\n2026-03-01T06:00:00Z,S2,2.101\n"
      "2026-03-01T06:10:00Z,S1,2.320\n2026-03-01T06:10:00Z,S2,2.2\n"
      "2026-03-01T06:20:00.250Z,S1,2.331\n2026-03-01T06:20:00.250Z,S3,1.9\n",
      "# plant log\ntimestamp,sensor,level_mm\n\n"
      "2026-03-01 06:00:00,S1,1200\n2026-03-01 06:00:00,S2,1180.5\n"
      "2026-03-01 06:05:00,S1,1190\n2026-03-01 06:05:00,S1,1190\n",
      "timestamp,sensor,distance_ft\n"
      "2026-06-30T23:59:60+02:00,S1,7.5\n2026-07-01T00:00:00.5-05:30,S2,7.25\n"
      "2026-07-01T00:10:00+00:00,S3,7\n"};
}

Outcome run_readings(const std::string& text, std::uint64_t, const Context&, std::string* name) {
  *name = "fuzz.csv";
  return guarded([&] {
    const auto file = inventory::parse_readings(text, "fuzz.csv", {"S1", "S2", "S3"});
    (void)inventory::values_by_sensor(file);
  });
}

std::vector<Target> make_targets() {
  const auto none = [] { return std::vector<Regression>{}; };
  std::vector<Target> t;
  t.push_back({"toml", ".toml", InputKind::kText, scenario_corpus,
               [] { return toml_deep("[run]\nduration_s = 1\n"); }, run_scenario});
  t.push_back({"silo", ".toml", InputKind::kText, silo_corpus,
               [] { return toml_deep("[silo]\ndiameter_m = 0.6\n"); }, run_silo});
  t.push_back({"layouts", ".json", InputKind::kText, layouts_corpus,
               [] { return json_deep(R"({"format": "silosense-layouts", "version": 2, "x": )"); },
               run_layouts});
  t.push_back({"errors", ".json", InputKind::kText, errors_corpus,
               [] { return json_deep(R"({"format": "silosense-error-models", "x": )"); },
               run_errors});
  t.push_back({"ensemble", ".json", InputKind::kText, ensemble_corpus,
               [] { return json_deep(R"({"format": "silosense-ensemble", "x": )"); },
               run_ensemble});
  t.push_back({"dump", ".dump", InputKind::kText, dump_corpus, none, run_dump});
  t.push_back({"snapshot", ".h5", InputKind::kBinary, snapshot_corpus, none, run_snapshot});
  t.push_back({"surface", ".h5", InputKind::kBinary, surface_corpus, none, run_surface});
  t.push_back({"readings", ".csv", InputKind::kText, readings_corpus, none, run_readings});
  return t;
}

}  // namespace

const std::vector<Target>& all_targets() {
  static const std::vector<Target> targets = make_targets();
  return targets;
}

const Target* find_target(const std::string& name) {
  for (const auto& t : all_targets())
    if (t.name == name) return &t;
  return nullptr;
}

}  // namespace silosense::fuzz
