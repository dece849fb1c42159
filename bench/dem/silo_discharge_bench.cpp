// silo_discharge_bench: the silosense half of bench/vs_liggghts.
//
//   silo_discharge_bench settle SCENARIO.toml DIR [THREADS]
//       fills and settles the silo scenario (run_silo with discharge.max_time_s = 0), keeps the
//       settled bed as DIR/settled.h5 (frame 0) and exports the same grains, walls and time step
//       to LIGGGHTS: DIR/liggghts/{data.silo, floor.stl, in.discharge}.
//   silo_discharge_bench export SCENARIO.toml DIR [DT]
//       the export alone, from DIR/settled.h5, with time step DT (default: the engine's "auto"
//       step for the discharge system).
//   silo_discharge_bench discharge SCENARIO.toml DIR STEPS THREADS [DT]
//       opens the gates of the settled bed and runs STEPS steps, removing grains that fall
//       4 r_max below the floor at every list rebuild (as LIGGGHTS loses them through the
//       bottom of its box when it re-neighbours); prints one "result" line the script parses.
//
// Both codes start from the same positions and velocities, with zero spin and no contact
// history (a LIGGGHTS data file carries no history either).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "silosense/dem/engine.h"
#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/scenario/silo_run.h"
#include "silosense/scenario/silo_spec.h"

using namespace silosense;
using namespace silosense::dem;
using namespace silosense::scenario;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io::InputError(fmt::format("cannot read {}", path));
  return {std::istreambuf_iterator<char>(in), {}};
}

const Material& material(const SiloScenario& s, const std::string& name) {
  for (const auto& m : s.system.materials)
    if (m.name == name) return m;
  throw io::InputError(fmt::format("material \"{}\" is not defined", name));
}

double exit_z(const SiloScenario& s) {
  return s.silo.geometry.floor_z_m - 4.0 * s.silo.fill.radius_max_m;
}
double top_z(const SiloScenario& s) {
  const auto& g = s.silo.geometry;
  return g.floor_z_m + g.height_m + 4.0 * s.silo.fill.radius_max_m;
}

// The discharge system: the settled grains, the cylinder and the floor with every gate open.
SystemSpec discharge_spec(const SiloScenario& s, const io::Frame& bed, int threads, double dt) {
  SystemSpec spec;
  spec.materials = s.system.materials;
  spec.run = s.system.run;
  spec.run.threads = threads;
  spec.run.local_damping = 0.0;
  if (dt > 0.0) spec.run.time_step_s = dt;
  spec.walls = silo_walls(s, top_z(s));
  for (std::size_t i = 0; i < bed.size(); ++i) {
    ParticleSpec p;
    p.id = bed.id[i];
    p.position = Vec3(bed.position[i][0], bed.position[i][1], bed.position[i][2]);
    p.velocity = Vec3(bed.velocity[i][0], bed.velocity[i][1], bed.velocity[i][2]);
    p.radius = bed.radius[i];
    p.material = s.silo.fill.material;
    spec.particles.push_back(p);
  }
  return spec;
}

Engine discharge_engine(const SiloScenario& s, const io::Frame& bed, int threads, double dt) {
  Engine e(discharge_spec(s, bed, threads, dt));
  for (const auto& gate : s.silo.geometry.gates) e.set_hole_open(e.wall("floor"), gate.name, true);
  return e;
}

io::Frame settled_bed(const std::string& dir) {
  return io::SnapshotReader(dir + "/settled.h5").frame(0);
}

double series(double a, double b) {
  if (std::isinf(a)) return b;
  if (std::isinf(b)) return a;
  return a * b / (a + b);
}

// The LIGGGHTS floor: the square [-L, L]^2 at z with the gate outlines cut out, triangulated as a
// fan between the outer square and each (convex) hole. One rectangular or polygonal gate only.
void write_floor_stl(const std::string& path, double L, double z,
                     const std::vector<std::array<double, 2>>& hole) {
  std::ofstream out(path);
  out << "solid floor\n";
  auto tri = [&](std::array<double, 2> a, std::array<double, 2> b, std::array<double, 2> c) {
    out << "facet normal 0 0 1\nouter loop\n";
    for (const auto& v : {a, b, c})
      out << fmt::format("vertex {:.9g} {:.9g} {:.9g}\n", v[0], v[1], z);
    out << "endloop\nendfacet\n";
  };
  // Each hole edge (a, b) is joined to the outer corners whose sectors lie between a and b: a fan
  // from a over those corners, closed by (a, corner of b, b). Covers the annulus once for a hole
  // around the origin.
  const std::size_t n = hole.size();
  // Outer corners counter-clockwise, from angle -3pi/4.
  const std::array<std::array<double, 2>, 4> corner{{{-L, -L}, {L, -L}, {L, L}, {-L, L}}};
  auto angle = [](const std::array<double, 2>& v) { return std::atan2(v[1], v[0]); };
  auto corner_index = [&](const std::array<double, 2>& v) {
    // Corner k spans the angular sector whose bisector is the corner direction.
    double a = angle(v) + 3.0 * std::numbers::pi / 4.0;  // 0 at corner 0
    if (a < 0) a += 2.0 * std::numbers::pi;
    return static_cast<std::size_t>(std::floor(a / (std::numbers::pi / 2.0) + 0.5)) % 4;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const auto& a = hole[k];
    const auto& b = hole[(k + 1) % n];
    std::size_t ca = corner_index(a);
    const std::size_t cb = corner_index(b);
    // Walk the outer corners from a's to b's, fanning from a, then close with (a, corner, b).
    while (ca != cb) {
      const std::size_t next = (ca + 1) % 4;
      tri(a, corner[ca], corner[next]);
      ca = next;
    }
    tri(a, corner[cb], b);
  }
  out << "endsolid floor\n";
}

void export_liggghts(const SiloScenario& s, const io::Frame& bed, const Engine& e,
                     const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const Material& grain = material(s, s.silo.fill.material);
  const Material& wall = material(s, s.silo.wall_material);
  const auto& g = s.silo.geometry;
  if (g.gates.size() != 1 || g.gates[0].shape == "circle")
    throw io::InputError("the LIGGGHTS export handles one rectangular gate");
  const double R = g.radius_m;
  const double margin = 2.0 * s.silo.fill.radius_max_m;

  // LIGGGHTS' damping is one coefficient per atom-type pair (gamma per unit effective mass,
  // absolute_damping off); silosense's is per contact, c = 2 beta sqrt(m* k). The grains are
  // therefore sorted into kSizeClasses equal radius bins, one atom type each, and every type pair
  // gets 2 beta sqrt(k / m*) at its bins' mean masses (grain-wall pairs: m* = m). With radii
  // spanning 1.5x and 16 bins, a contact's damping is within about 2 % of silosense's; one type at
  // the mean mass (the former export) was off by -30 % to +30 %. The 17 types cost LIGGGHTS
  // 3-5 % of its speed (docs/performance.md).
  constexpr int kSizeClasses = 16;
  const int wall_type = kSizeClasses + 1;
  double r_lo = bed.radius.empty() ? 0.0 : bed.radius[0], r_hi = r_lo;
  for (double r : bed.radius) r_lo = std::min(r_lo, r), r_hi = std::max(r_hi, r);
  auto size_class = [&](double r) {
    if (r_hi <= r_lo) return 0;
    return std::min(kSizeClasses - 1, static_cast<int>((r - r_lo) / (r_hi - r_lo) * kSizeClasses));
  };
  std::vector<double> class_mass(kSizeClasses, 0.0);
  std::vector<int> class_count(kSizeClasses, 0);
  for (double r : bed.radius) {
    class_mass[static_cast<std::size_t>(size_class(r))] +=
        grain.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    ++class_count[static_cast<std::size_t>(size_class(r))];
  }
  double mean_mass = 0.0;
  for (int c = 0; c < kSizeClasses; ++c) mean_mass += class_mass[static_cast<std::size_t>(c)];
  mean_mass /= static_cast<double>(std::max<std::size_t>(bed.size(), 1));
  for (int c = 0; c < kSizeClasses; ++c) {  // an empty bin gets the mean (no grain uses it)
    auto& m = class_mass[static_cast<std::size_t>(c)];
    const int n = class_count[static_cast<std::size_t>(c)];
    m = n > 0 ? m / n : mean_mass;
  }
  const double kn_pp = series(grain.kn, grain.kn), ks_pp = series(grain.ks, grain.ks);
  const double kn_pw = series(grain.kn, wall.kn), ks_pw = series(grain.ks, wall.ks);
  const double bn_pp = grain.damping_normal, bs_pp = grain.damping_shear;
  const double bn_pw = 0.5 * (grain.damping_normal + wall.damping_normal);
  const double bs_pw = 0.5 * (grain.damping_shear + wall.damping_shear);
  auto gamma = [](double beta, double k, double m) { return 2.0 * beta * std::sqrt(k / m); };
  const double mu_pp = grain.friction, mu_pw = std::min(grain.friction, wall.friction);
  // A pair's value from its grain classes (a < 0: a grain of class b against a wall); the
  // wall-wall entry is 0 for the damping and unused by LIGGGHTS.
  using PerPair = std::function<double(int, int)>;
  auto m_eff = [&](int a, int b) {
    const double mb = class_mass[static_cast<std::size_t>(b)];
    if (a < 0) return mb;
    const double ma = class_mass[static_cast<std::size_t>(a)];
    return ma * mb / (ma + mb);
  };
  auto constant = [](double pp, double pw) -> PerPair {
    return [=](int a, int) { return a < 0 ? pw : pp; };
  };
  const PerPair gn = [&](int a, int b) {
    return a < 0 ? gamma(bn_pw, kn_pw, m_eff(a, b)) : gamma(bn_pp, kn_pp, m_eff(a, b));
  };
  const PerPair gt = [&](int a, int b) {
    return a < 0 ? gamma(bs_pw, ks_pw, m_eff(a, b)) : gamma(bs_pp, ks_pp, m_eff(a, b));
  };
  // One peratomtypepair matrix, row-major over types 1..wall_type.
  auto matrix = [&](const PerPair& f, double wall_wall) {
    std::string out;
    for (int a = 1; a <= wall_type; ++a)
      for (int b = 1; b <= wall_type; ++b) {
        const bool wa = a == wall_type, wb = b == wall_type;
        const double v = wa && wb   ? wall_wall
                         : wa || wb ? f(-1, std::min(a, b) - 1)
                                    : f(a - 1, b - 1);
        out += fmt::format(" {:.9g}", v);
      }
    return out;
  };

  {
    std::ofstream out(dir + "/data.silo");
    out << fmt::format(
        "LIGGGHTS data file: settled bed of {} (exported by silo_discharge_bench)\n\n", s.name);
    out << fmt::format("{} atoms\n{} atom types\n\n", bed.size(), wall_type);
    out << fmt::format("{:.9g} {:.9g} xlo xhi\n{:.9g} {:.9g} ylo yhi\n{:.9g} {:.9g} zlo zhi\n\n",
                       -R - margin, R + margin, -R - margin, R + margin, exit_z(s), top_z(s));
    out << "Atoms\n\n";
    for (std::size_t i = 0; i < bed.size(); ++i) {
      const auto& x = bed.position[i];
      out << fmt::format("{} {} {:.12g} {:.12g} {:.12g} {:.12g} {:.12g}\n", bed.id[i] + 1,
                         size_class(bed.radius[i]) + 1, 2.0 * bed.radius[i], grain.density, x[0],
                         x[1], x[2]);
    }
    out << "\nVelocities\n\n";
    for (std::size_t i = 0; i < bed.size(); ++i) {
      const auto& v = bed.velocity[i];
      out << fmt::format("{} {:.12g} {:.12g} {:.12g} 0 0 0\n", bed.id[i] + 1, v[0], v[1], v[2]);
    }
  }
  write_floor_stl(dir + "/floor.stl", R + margin, g.floor_z_m, gate_outline(g.gates[0]));

  const double skin = s.system.run.neighbor_skin_ratio * s.silo.fill.radius_max_m;
  std::ofstream out(dir + "/in.discharge");
  out << fmt::format(R"(# Discharge of the settled bed of {name}, exported by silo_discharge_bench.
# Same grains, walls, contact law and time step as silosense's linear_pfc (pair stiffnesses in
# series as PFC combines them; grains typed by size class so that the per-type-pair damping
# follows silosense's per-contact 2 beta sqrt(m* k), see silo_discharge_bench.cpp).
# Run: liggghts -in in.discharge -var steps N -var chunks K
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
processors      * * 1
read_data       data.silo
neighbor        {skin:.9g} bin
neigh_modify    delay 0

fix m1 all property/global kn peratomtypepair {nt} {kn}
fix m2 all property/global kt peratomtypepair {nt} {kt}
fix m3 all property/global gamman peratomtypepair {nt} {gn}
fix m4 all property/global gammat peratomtypepair {nt} {gt}
fix m5 all property/global coefficientFriction peratomtypepair {nt} {mu}

pair_style      gran model hooke/stiffness tangential history limitForce on
pair_coeff      * *
timestep        {dt:.12g}

fix gravi all gravity 9.81 vector 0.0 0.0 -1.0
fix floor all mesh/surface file floor.stl type {nt}
fix walls all wall/gran model hooke/stiffness tangential history mesh n_meshes 1 meshes floor limitForce on
fix cyl all wall/gran model hooke/stiffness tangential history primitive type {nt} zcylinder {R:.9g} 0.0 0.0 limitForce on
fix integr all nve/sphere

# Grains that fall through the gate leave the box through its bottom (4 r_max below the floor).
variable        m equal mass(all)
thermo_style    custom step atoms v_m
thermo_modify   lost ignore norm no
thermo          1000
run             0
print           "MASS_START ${{m}}"
variable        chunk equal ${{steps}}/${{chunks}}
variable        k loop ${{chunks}}
label           again
run             ${{chunk}} pre no post no
next            k
jump            SELF again
print           "MASS_END ${{m}}"
)",
                     fmt::arg("name", s.name), fmt::arg("skin", skin), fmt::arg("nt", wall_type),
                     fmt::arg("kn", matrix(constant(kn_pp, kn_pw), kn_pw)),
                     fmt::arg("kt", matrix(constant(ks_pp, ks_pw), ks_pw)),
                     fmt::arg("gn", matrix(gn, 0.0)), fmt::arg("gt", matrix(gt, 0.0)),
                     fmt::arg("mu", matrix(constant(mu_pp, mu_pw), mu_pw)),
                     fmt::arg("dt", e.time_step_s()), fmt::arg("R", R));
}

int export_only(const SiloScenario& s, const std::string& dir, double dt) {
  const io::Frame bed = settled_bed(dir);
  const Engine e = discharge_engine(s, bed, 1, dt);
  export_liggghts(s, bed, e, dir + "/liggghts");
  std::printf("exported %zu grains to %s/liggghts, dt = %.12g s\n", bed.size(), dir.c_str(),
              e.time_step_s());
  return 0;
}

int settle(const SiloScenario& scenario, const std::string& dir, int threads) {
  std::filesystem::create_directories(dir);
  SiloScenario s = scenario;
  s.silo.discharge.max_time_s = 0.0;  // frame 0 is the settled bed
  SiloRunOptions options;
  options.threads = threads;
  options.progress = [](const SiloProgress& p) {
    std::fprintf(stderr, "  settling: phase %d, t %.2f s, %zu grains, %.3g particle-steps/s\n",
                 static_cast<int>(p.phase), p.phase_time_s, p.particles, p.particle_steps_per_s);
  };
  options.progress_every_s = 20.0;
  SiloRunSummary summary;
  {
    io::SnapshotWriter writer(dir + "/settled.h5", silo_run_info(s));
    summary = run_silo(s, writer, options);
  }
  std::printf(
      "settled: %zu grains, %.4g kg, settle %.3g s (%s), bed top %.3g m, porosity %.3f, "
      "%.0f s wall\n",
      summary.particles_generated, summary.initial_mass_kg, summary.settle_time_s,
      summary.settled ? "criterion met" : "time limit", summary.bed_height_m, summary.bed_porosity,
      summary.wall_time_s);
  return export_only(s, dir, 0.0);
}

// FNV-1a over the bits of every position and velocity, in id order: equal hashes mean a
// bit-identical state (used to show that a speed-up leaves the physics untouched).
std::uint64_t state_hash(const Engine& e) {
  const io::Frame f = e.frame();
  std::vector<std::size_t> order(f.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return f.id[a] < f.id[b]; });
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&](double x) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    for (int k = 0; k < 8; ++k) h = (h ^ ((bits >> (8 * k)) & 0xff)) * 1099511628211ULL;
  };
  for (std::size_t i : order) {
    for (int k = 0; k < 3; ++k) mix(f.position[i][static_cast<std::size_t>(k)]);
    for (int k = 0; k < 3; ++k) mix(f.velocity[i][static_cast<std::size_t>(k)]);
  }
  return h;
}

int discharge(const SiloScenario& s, const std::string& dir, long steps, int threads, double dt) {
  const io::Frame bed = settled_bed(dir);
  Engine e = discharge_engine(s, bed, threads, dt);
  const double m0 = e.total_mass_kg();
  const double zx = exit_z(s);
  double particle_steps = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  e.remove_below_at_rebuilds(zx);
  const double work_before = e.particle_steps();
  e.advance(static_cast<double>(steps) * e.time_step_s());
  particle_steps = e.particle_steps() - work_before;
  e.remove_particles_below(zx);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf(
      "result code silosense threads %d steps %ld dt %.12g particle_steps %.6g wall_s %.4g "
      "cpu_s %.4g rate %.6g mass_start %.9g mass_end %.9g discharged %.9g rebuilds %zu hash "
      "%016llx\n",
      threads, steps, e.time_step_s(), particle_steps, wall, cpu, particle_steps / wall, m0,
      e.total_mass_kg(), m0 - e.total_mass_kg(), e.neighbor_rebuilds(),
      static_cast<unsigned long long>(state_hash(e)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if ((mode != "settle" && mode != "export" && mode != "discharge") || argc < 4 ||
        (mode == "discharge" && argc < 6)) {
      std::fprintf(stderr,
                   "usage: silo_discharge_bench settle SCENARIO.toml DIR [THREADS]\n"
                   "       silo_discharge_bench export SCENARIO.toml DIR [DT]\n"
                   "       silo_discharge_bench discharge SCENARIO.toml DIR STEPS THREADS [DT]\n");
      return 2;
    }
    const SiloScenario s = parse_silo_scenario(read_text(argv[2]), argv[2]);
    const std::string dir = argv[3];
    // argv[k] as a number >= `min`, or `fallback` when absent.
    auto number = [&](int k, double fallback, double min, const char* what) {
      if (argc <= k) return fallback;
      char* end = nullptr;
      const double v = std::strtod(argv[k], &end);
      if (end == argv[k] || *end != '\0' || !(v >= min) || !std::isfinite(v))
        throw io::InputError(
            fmt::format("{} must be a number >= {}, not \"{}\"", what, min, argv[k]));
      return v;
    };
    if (mode == "settle") return settle(s, dir, static_cast<int>(number(4, 2, 1, "THREADS")));
    if (mode == "export") return export_only(s, dir, number(4, 0.0, 0.0, "DT (0: auto)"));
    return discharge(s, dir, static_cast<long>(number(4, 0, 1, "STEPS")),
                     static_cast<int>(number(5, 0, 1, "THREADS")),
                     number(6, 0.0, 0.0, "DT (0: auto)"));
  } catch (const io::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
