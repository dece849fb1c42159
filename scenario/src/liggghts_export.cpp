// The LIGGGHTS export (liggghts_export.h): data file, deck and meshes of a silo discharge.
#include "silosense/scenario/liggghts_export.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>

#include "silosense/dem/engine.h"
#include "silosense/dem/linear_pfc.h"
#include "silosense/io/atomic_file.h"
#include "silosense/io/errors.h"

namespace silosense::scenario {

namespace {

const dem::Material& material(const SiloScenario& s, const std::string& name) {
  for (const auto& m : s.system.materials)
    if (m.name == name) return m;
  throw io::InputError(fmt::format("{}: material \"{}\" is not defined", s.name, name));
}

double max_radius(const SiloScenario& s, const io::Frame& bed) {
  double r = s.silo.fill.radius_max_m;
  for (double x : bed.radius) r = std::max(r, x);
  return r;
}

double top_z(const SiloScenario& s, const io::Frame& bed) {
  const auto& g = s.silo.geometry;
  double z = g.floor_z_m + g.height_m;
  for (std::size_t i = 0; i < bed.size(); ++i) z = std::max(z, bed.position[i][2] + bed.radius[i]);
  return z + 4.0 * max_radius(s, bed);
}

bool has_rolling(const SiloScenario& s) {
  return s.system.run.contact_model == "linear_pfc+rolling_epsd";
}

void check_exportable(const SiloScenario& s, const io::Frame& bed, const std::string& source) {
  io::Problems problems;
  const auto& model = s.system.run.contact_model;
  if (model != "linear_pfc" && model != "linear_pfc+rolling_epsd")
    problems.add(fmt::format(
        "{}: run.contact_model = \"{}\" has no LIGGGHTS counterpart that combines pairs as "
        "silosense does; the export handles {}",
        s.name, model, kLiggghtsModels));
  if (bed.size() == 0)
    problems.add(
        fmt::format("{}: the bed holds no grain; export a frame with grains "
                    "(--frame 0 is the settled bed of a silo run)",
                    source));
  const double R = s.silo.geometry.radius_m, floor = s.silo.geometry.floor_z_m;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const auto& x = bed.position[i];
    if (std::hypot(x[0], x[1]) > R + bed.radius[i] || x[2] < floor - 4.0 * max_radius(s, bed))
      ++outside;
  }
  if (outside > 0)
    problems.add(fmt::format(
        "{}: {} of its {} grains lie outside the silo of {} (radius {:g} m, floor z = {:g} m); "
        "is it a run of this scenario?",
        source, outside, bed.size(), s.name, R, floor));
  problems.throw_if_any();
}

std::string join(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += fmt::format(" {:.9g}", x);
  return out;
}

LiggghtsPairTable pair_table(const SiloScenario& s, const io::Frame& bed, int classes) {
  const dem::Material& grain = material(s, s.silo.fill.material);
  const dem::Material& wall = material(s, s.silo.wall_material);
  const auto& opt = s.system.run.model_options;
  // The pair parameters exactly as the engine combines them (series springs, smaller friction,
  // mean damping ratios: dem/linear_pfc.h, rolling_resistance.h).
  const auto pp = dem::LinearPfc::Params::combine(grain, grain, opt);
  const auto pw = dem::LinearPfc::Params::combine(grain, wall, opt);
  LiggghtsPairTable t;
  t.types = classes + 1;
  double r_lo = bed.radius[0], r_hi = r_lo;
  for (double r : bed.radius) r_lo = std::min(r_lo, r), r_hi = std::max(r_hi, r);
  std::vector<double> mass(static_cast<std::size_t>(classes), 0.0);
  std::vector<int> count(static_cast<std::size_t>(classes), 0);
  auto size_class = [&](double r) {
    if (r_hi <= r_lo) return 0;
    return std::min(classes - 1, static_cast<int>((r - r_lo) / (r_hi - r_lo) * classes));
  };
  double total = 0.0;
  for (double r : bed.radius) {
    const double m = grain.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    mass[static_cast<std::size_t>(size_class(r))] += m;
    ++count[static_cast<std::size_t>(size_class(r))];
    total += m;
  }
  for (std::size_t c = 0; c < mass.size(); ++c)  // an empty class gets the mean (no grain uses it)
    mass[c] = count[c] > 0 ? mass[c] / count[c] : total / static_cast<double>(bed.size());
  t.class_mass_kg = mass;
  // LIGGGHTS' gamma is per unit effective mass (absolute_damping off): c / m* with
  // c = 2 beta sqrt(m* k), i.e. 2 beta sqrt(k / m*), at the classes' mean masses (a wall's mass
  // is infinite: m* = m).
  auto gamma = [](double beta, double k, double m) { return 2.0 * beta * std::sqrt(k / m); };
  const bool rolling = has_rolling(s);
  const double mur_pp = std::min(grain.rolling_friction, grain.rolling_friction);
  const double mur_pw = std::min(grain.rolling_friction, wall.rolling_friction);
  const double etar_pp = dem::mean(grain.rolling_damping, grain.rolling_damping);
  const double etar_pw = dem::mean(grain.rolling_damping, wall.rolling_damping);
  for (int a = 1; a <= t.types; ++a)
    for (int b = 1; b <= t.types; ++b) {
      const bool wa = a == t.types, wb = b == t.types;
      const bool with_wall = wa || wb;
      const auto& p = with_wall ? pw : pp;
      double m_eff = 0.0;
      if (!wa || !wb) {
        const double ma = wa ? 0.0 : mass[static_cast<std::size_t>(a - 1)];
        const double mb = wb ? 0.0 : mass[static_cast<std::size_t>(b - 1)];
        m_eff = wa ? mb : wb ? ma : ma * mb / (ma + mb);
      }
      t.kn.push_back(p.kn);
      t.kt.push_back(p.ks);
      t.friction.push_back(p.friction);
      t.gamman.push_back(wa && wb ? 0.0 : gamma(p.damping_normal, p.kn, m_eff));
      t.gammat.push_back(wa && wb ? 0.0 : gamma(p.damping_shear, p.ks, m_eff));
      if (rolling) {
        t.rolling_friction.push_back(with_wall ? mur_pw : mur_pp);
        t.rolling_damping.push_back(with_wall ? etar_pw : etar_pp);
      }
    }
  return t;
}

}  // namespace

double silo_exit_z(const SiloScenario& s) {
  return s.silo.geometry.floor_z_m - 4.0 * s.silo.fill.radius_max_m;
}

dem::SystemSpec silo_discharge_system(const SiloScenario& s, const io::Frame& bed,
                                      double time_step_s) {
  dem::SystemSpec spec;
  spec.materials = s.system.materials;
  spec.run = s.system.run;
  spec.run.local_damping = 0.0;
  if (time_step_s > 0.0) spec.run.time_step_s = time_step_s;
  spec.walls = silo_walls(s, top_z(s, bed));
  spec.particles.reserve(bed.size());
  for (std::size_t i = 0; i < bed.size(); ++i) {
    dem::ParticleSpec p;
    p.id = bed.id[i];
    p.position = dem::Vec3(bed.position[i][0], bed.position[i][1], bed.position[i][2]);
    p.velocity = dem::Vec3(bed.velocity[i][0], bed.velocity[i][1], bed.velocity[i][2]);
    if (i < bed.angular_velocity.size())
      p.angular_velocity = dem::Vec3(bed.angular_velocity[i][0], bed.angular_velocity[i][1],
                                     bed.angular_velocity[i][2]);
    p.radius = bed.radius[i];
    p.material = s.silo.fill.material;
    spec.particles.push_back(p);
  }
  return spec;
}

LiggghtsExport export_liggghts(const SiloScenario& s, const io::Frame& bed,
                               const std::string& source, const LiggghtsExportOptions& o) {
  check_exportable(s, bed, source);
  const auto& g = s.silo.geometry;
  const auto& ds = s.silo.discharge;
  LiggghtsExport ex;
  ex.grains = bed.size();
  {
    const dem::Engine e(silo_discharge_system(s, bed, o.time_step_s));
    ex.time_step_s = e.time_step_s();
  }
  const double dt = ex.time_step_s;
  const double t0 = bed.time_s;
  const double run_s = o.run_time_s > 0.0 ? o.run_time_s : ds.max_time_s - t0;
  if (!(run_s > 0.0))
    throw io::InputError(fmt::format(
        "{}: the bed is at t = {:g} s, at or past discharge.max_time_s = {:g} s; give --time-s "
        "for the simulated time to run",
        source, t0, ds.max_time_s));
  double every = o.frame_every_s > 0.0 ? o.frame_every_s : ds.snapshot_every_s;
  if (!(every > 0.0)) {
    every = kDefaultFrameEveryS;
    ex.notes.push_back(fmt::format(
        "discharge.snapshot_every_s is not set: frames every {:g} s (--frame-every-s sets it; "
        "snapshot_times_s and snapshot_mass_fractions have no LIGGGHTS counterpart)",
        every));
  }
  ex.first_step = std::llround(t0 / dt);
  ex.last_step = ex.first_step + std::max<std::int64_t>(1, std::llround(run_s / dt));
  ex.dump_every_steps = std::max<std::int64_t>(1, std::llround(every / dt));
  ex.pairs = pair_table(s, bed, std::max(1, o.size_classes));
  const LiggghtsPairTable& t = ex.pairs;
  const int wall_type = t.types;

  const double R = g.radius_m;
  const double rmax = max_radius(s, bed);
  const double half = R + 2.0 * rmax;
  const double zlo = silo_exit_z(s), zhi = top_z(s, bed);

  // Data file: atom_style granular, "id type diameter density x y z"; velocities and spins.
  const dem::Material& grain = material(s, s.silo.fill.material);
  double r_lo = bed.radius[0], r_hi = r_lo;
  for (double r : bed.radius) r_lo = std::min(r_lo, r), r_hi = std::max(r_hi, r);
  const int classes = t.types - 1;
  auto size_class = [&](double r) {
    if (r_hi <= r_lo) return 0;
    return std::min(classes - 1, static_cast<int>((r - r_lo) / (r_hi - r_lo) * classes));
  };
  std::string data = fmt::format(
      "LIGGGHTS data file: the bed of {} at t = {:g} s from {} (silosense export liggghts)\n\n"
      "{} atoms\n{} atom types\n\n"
      "{:.12g} {:.12g} xlo xhi\n{:.12g} {:.12g} ylo yhi\n{:.12g} {:.12g} zlo zhi\n\nAtoms\n\n",
      s.name, t0, source, bed.size(), wall_type, -half, half, -half, half, zlo, zhi);
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const auto& x = bed.position[i];
    data += fmt::format("{} {} {} {} {} {} {}\n", bed.id[i] + 1, size_class(bed.radius[i]) + 1,
                        2.0 * bed.radius[i], grain.density, x[0], x[1], x[2]);
  }
  data += "\nVelocities\n\n";
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const auto& v = bed.velocity[i];
    const io::Vec3 w =
        i < bed.angular_velocity.size() ? bed.angular_velocity[i] : io::Vec3{0.0, 0.0, 0.0};
    data +=
        fmt::format("{} {} {} {} {} {} {}\n", bed.id[i] + 1, v[0], v[1], v[2], w[0], w[1], w[2]);
  }
  ex.files.push_back({"data.silo", std::move(data)});

  // Meshes: the floor with every gate cut out; a gate still closed at t0 gets its own piece,
  // removed (unfix) at its open step.
  std::vector<std::vector<std::array<double, 2>>> holes;
  struct Closed {
    std::string fix;
    std::string file;
    std::int64_t step;
    std::string name;
  };
  std::vector<Closed> closed;
  for (std::size_t k = 0; k < g.gates.size(); ++k) {
    const auto& gate = g.gates[k];
    auto outline = gate_outline(gate);
    if (gate.shape == "circle") {
      // The 48-gon of the same area as the circle (an inscribed one is 0.3 % smaller).
      const double n = static_cast<double>(outline.size());
      const double scale =
          std::sqrt(2.0 * std::numbers::pi / (n * std::sin(2.0 * std::numbers::pi / n)));
      for (auto& v : outline) {
        v[0] = gate.center_x_m + scale * (v[0] - gate.center_x_m);
        v[1] = gate.center_y_m + scale * (v[1] - gate.center_y_m);
      }
    }
    holes.push_back(outline);
    if (gate.open_time_s > t0) {
      Closed c{fmt::format("gate{}", k), fmt::format("gate{}.stl", k),
               std::llround(gate.open_time_s / dt), gate.name};
      ex.files.push_back({c.file, polygon_stl(c.fix, g.floor_z_m, outline)});
      closed.push_back(c);
      ex.notes.push_back(
          fmt::format("gate \"{}\" is closed at t = {:g} s: its piece {} is "
                      "removed at step {} (t = {:g} s)",
                      gate.name, t0, c.file, c.step, gate.open_time_s));
    }
  }
  std::sort(closed.begin(), closed.end(),
            [](const Closed& a, const Closed& b) { return a.step < b.step; });
  ex.files.push_back({"floor.stl", floor_stl("floor", half, g.floor_z_m, holes)});

  const bool rolling = has_rolling(s);
  const std::string model = fmt::format("model hooke/stiffness tangential history{}",
                                        rolling ? " rolling_friction epsd" : "");
  const std::string limit =
      s.system.run.model_options.normal_tension ? "limitForce off" : "limitForce on";
  const auto& gv = s.system.run.gravity;
  const double gmag = gv.norm();
  const double skin = s.system.run.neighbor_skin_ratio * rmax;

  std::string deck = fmt::format(
      R"(# Discharge of the bed of {name} at t = {t0:g} s ({source}), written by silosense export
# liggghts. Same grains, walls, contact law ({cm}: LIGGGHTS {model}), pair parameters
# combined as silosense combines them (springs in series, the smaller friction, mean damping
# ratios), time step, gate opening and frame interval. Grains are typed by radius class so that
# the per-type-pair damping gamma = 2 beta sqrt(k / m*) follows silosense's per-contact
# c = 2 beta sqrt(m* k). Time = step x {dt:.12g} s as in silosense (step {first} = t {t0:g} s).
# Run:    mpirun -np N liggghts -in in.silo     (writes dump/silo.STEP.dump)
# Import: silosense import dump/silo.*.dump --scenario SCENARIO.toml --timestep-s {dt:.12g} -o RUN.h5
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
processors      * * 1
read_data       data.silo
reset_timestep  {first}
neighbor        {skin:.9g} bin
neigh_modify    delay 0

fix m1 all property/global kn peratomtypepair {nt}{kn}
fix m2 all property/global kt peratomtypepair {nt}{kt}
fix m3 all property/global gamman peratomtypepair {nt}{gn}
fix m4 all property/global gammat peratomtypepair {nt}{gt}
fix m5 all property/global coefficientFriction peratomtypepair {nt}{mu}
)",
      fmt::arg("name", s.name), fmt::arg("t0", t0), fmt::arg("source", source),
      fmt::arg("cm", s.system.run.contact_model), fmt::arg("model", model), fmt::arg("dt", dt),
      fmt::arg("first", ex.first_step), fmt::arg("skin", skin), fmt::arg("nt", wall_type),
      fmt::arg("kn", join(t.kn)), fmt::arg("kt", join(t.kt)), fmt::arg("gn", join(t.gamman)),
      fmt::arg("gt", join(t.gammat)), fmt::arg("mu", join(t.friction)));
  if (rolling)
    deck += fmt::format(
        "fix m6 all property/global coefficientRollingFriction peratomtypepair {}{}\n"
        "fix m7 all property/global coefficientRollingViscousDamping peratomtypepair {}{}\n",
        wall_type, join(t.rolling_friction), wall_type, join(t.rolling_damping));
  deck += fmt::format(
      R"(
pair_style      gran {model} {limit}
pair_coeff      * *
timestep        {dt:.12g}

fix gravi all gravity {g:.12g} vector {gx:.12g} {gy:.12g} {gz:.12g}
fix floor all mesh/surface file floor.stl type {nt}
fix floorwall all wall/gran {model} mesh n_meshes 1 meshes floor {limit}
fix cyl all wall/gran {model} primitive type {nt} zcylinder {R:.12g} 0.0 0.0 {limit}
)",
      fmt::arg("model", model), fmt::arg("limit", limit), fmt::arg("dt", dt), fmt::arg("g", gmag),
      fmt::arg("gx", gmag > 0 ? gv[0] / gmag : 0.0), fmt::arg("gy", gmag > 0 ? gv[1] / gmag : 0.0),
      fmt::arg("gz", gmag > 0 ? gv[2] / gmag : -1.0), fmt::arg("nt", wall_type), fmt::arg("R", R));
  for (const auto& c : closed)
    deck += fmt::format(
        "fix {f} all mesh/surface file {file} type {nt}\n"
        "fix {f}wall all wall/gran {model} mesh n_meshes 1 meshes {f} {limit}\n",
        fmt::arg("f", c.fix), fmt::arg("file", c.file), fmt::arg("nt", wall_type),
        fmt::arg("model", model), fmt::arg("limit", limit));
  deck += fmt::format(
      R"(fix integr all nve/sphere

# Grains that fall through a gate leave the box through its bottom (4 r_max below the floor) at
# the next re-neighbouring, as silosense removes them below the same height.
variable        m equal mass(all)
thermo_style    custom step atoms v_m
thermo_modify   lost ignore norm no
thermo          {thermo}
dump            frames all custom {every} dump/silo.*.dump id type x y z vx vy vz omegax omegay omegaz radius
dump_modify     frames sort id
run             0
print           "MASS_START ${{m}}"
)",
      fmt::arg("thermo", ex.dump_every_steps), fmt::arg("every", ex.dump_every_steps));
  for (const auto& c : closed) {
    if (c.step >= ex.last_step) break;
    if (c.step > ex.first_step) deck += fmt::format("run             {} upto\n", c.step);
    deck += fmt::format("unfix           {f}wall\nunfix           {f}\n", fmt::arg("f", c.fix));
  }
  deck +=
      fmt::format("run             {} upto\nprint           \"MASS_END ${{m}}\"\n", ex.last_step);
  ex.files.push_back({"in.silo", std::move(deck)});
  return ex;
}

void write_liggghts_export(const LiggghtsExport& ex, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "dump", ec);
  if (ec)
    throw io::RuntimeFailure(
        fmt::format("{}: cannot create the export folder: {}", dir, ec.message()));
  for (const auto& f : ex.files)
    io::write_file_atomically((fs::path(dir) / f.name).string(), f.text, "the LIGGGHTS export");
}

}  // namespace silosense::scenario
