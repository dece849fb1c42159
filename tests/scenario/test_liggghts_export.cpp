// The LIGGGHTS writers (scenario/liggghts_export.h): data file counts and units, the deck's pair
// parameters against dem's own combination, the floor mesh's area and conformity.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include "silosense/dem/linear_pfc.h"
#include "silosense/io/errors.h"
#include "silosense/scenario/liggghts_export.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::scenario {
namespace {

std::string scenario_text(const std::string& extra_gate = "", const std::string& model = "") {
  return R"(name = "lig_unit"
[run]
time_step_s = 2.0e-5
)" + model +
         R"(
[material.grain]
density = 820.0
kn = 1.0e5
ks = 0.8e5
friction = 0.5
damping_normal = 0.3
damping_shear = 0.2
rolling_friction = 0.05
rolling_damping = 0.3
[material.wall]
density = 7850.0
kn = 1.0e8
ks = 1.0e8
friction = 0.4
damping_normal = 0.5
damping_shear = 0.4
rolling_friction = 0.02
rolling_damping = 0.1
[silo]
diameter = 0.3
height = 0.3
wall_material = "wall"
[[gate]]
name = "centre"
size_x = 0.06
size_y = 0.04
)" + extra_gate +
         R"(
[fill]
material = "grain"
particles = 50
height = 0.1
radius_min = 0.010
radius_max = 0.015
[discharge]
max_time_s = 1.0
snapshot_every_s = 0.05
)";
}

// 27 grains on a lattice over the floor, radii from 0.010 to 0.015 m.
io::Frame lattice_bed() {
  io::Frame f;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        f.id.push_back(static_cast<std::int64_t>(f.id.size()));
        f.position.push_back({-0.04 + 0.04 * i, -0.04 + 0.04 * j, 0.02 + 0.035 * k});
        f.radius.push_back(0.010 + 0.005 * static_cast<double>(f.id.size() - 1) / 26.0);
        f.velocity.push_back({0.0, 0.0, -0.1});
        f.angular_velocity.push_back({0.0, 1.0, 0.0});
      }
  return f;
}

const std::string& file(const LiggghtsExport& ex, const std::string& name) {
  for (const auto& f : ex.files)
    if (f.name == name) return f.text;
  ADD_FAILURE() << "no file " << name;
  static const std::string none;
  return none;
}

// The numbers after "fix NAME all property/global KEY peratomtypepair N" in the deck.
std::vector<double> matrix(const std::string& deck, const std::string& key) {
  const auto at = deck.find(key + " peratomtypepair");
  EXPECT_NE(at, std::string::npos) << key;
  std::istringstream line(deck.substr(at, deck.find('\n', at) - at));
  std::string word;
  line >> word >> word;
  int n = 0;
  line >> n;
  std::vector<double> v;
  double x = 0.0;
  while (line >> x) v.push_back(x);
  EXPECT_EQ(v.size(), static_cast<std::size_t>(n * n)) << key;
  return v;
}

struct Mesh {
  std::vector<std::array<std::array<double, 3>, 3>> triangles;
  double area = 0.0;
  bool all_up = true;
};

Mesh parse_stl(const std::string& text) {
  Mesh m;
  std::istringstream in(text);
  std::string word;
  std::array<std::array<double, 3>, 3> t{};
  int v = 0;
  while (in >> word) {
    if (word == "normal") {
      double nx = 0, ny = 0, nz = 0;
      in >> nx >> ny >> nz;
      m.all_up = m.all_up && nx == 0 && ny == 0 && nz == 1;
    } else if (word == "vertex") {
      in >> t[v][0] >> t[v][1] >> t[v][2];
      if (++v == 3) {
        const double a = 0.5 * ((t[1][0] - t[0][0]) * (t[2][1] - t[0][1]) -
                                (t[1][1] - t[0][1]) * (t[2][0] - t[0][0]));
        m.all_up = m.all_up && a > 0;
        m.area += a;
        m.triangles.push_back(t);
        v = 0;
      }
    }
  }
  return m;
}

TEST(LiggghtsExport, DataFileHoldsEveryGrainInSiUnits) {
  const auto s = parse_silo_scenario(scenario_text(), "lig_unit.toml");
  const auto bed = lattice_bed();
  const auto ex = export_liggghts(s, bed, "bed", {});
  const std::string& data = file(ex, "data.silo");
  EXPECT_NE(data.find("27 atoms\n17 atom types\n"), std::string::npos);
  // Atoms: id type diameter density x y z; ids from 1, diameter = 2 r, density in kg/m^3.
  const auto atoms = data.find("Atoms\n\n"), vel = data.find("Velocities\n\n");
  ASSERT_NE(atoms, std::string::npos);
  ASSERT_NE(vel, std::string::npos);
  std::istringstream in(data.substr(atoms + 7, vel - atoms - 7));
  std::int64_t id = 0;
  int type = 0, lines = 0;
  double d = 0, rho = 0, x = 0, y = 0, z = 0;
  while (in >> id >> type >> d >> rho >> x >> y >> z) {
    const auto i = static_cast<std::size_t>(lines++);
    EXPECT_EQ(id, bed.id[i] + 1);
    EXPECT_GE(type, 1);
    EXPECT_LE(type, 16);
    EXPECT_DOUBLE_EQ(d, 2.0 * bed.radius[i]);
    EXPECT_DOUBLE_EQ(rho, 820.0);
    EXPECT_DOUBLE_EQ(z, bed.position[i][2]);
  }
  EXPECT_EQ(lines, 27);
  // The smallest grain is of class 1, the largest of class 16.
  EXPECT_NE(data.find("\n1 1 0.02 "), std::string::npos);
  EXPECT_NE(data.find("\n27 16 "), std::string::npos);
  // Box: floor - 4 r_max below, the silo radius + 2 r_max around.
  EXPECT_NE(data.find("-0.06 0.36 zlo zhi"), std::string::npos);  // top grain + 4 r_max
  EXPECT_NE(data.find("-0.18 0.18 xlo xhi"), std::string::npos);
  // Velocities with spins.
  EXPECT_NE(data.find("\n1 0 0 -0.1 0 1 0\n"), std::string::npos);
}

TEST(LiggghtsExport, PairParametersAreDemsCombination) {
  const auto s = parse_silo_scenario(scenario_text(), "lig_unit.toml");
  const auto ex = export_liggghts(s, lattice_bed(), "bed", {});
  const std::string& deck = file(ex, "in.silo");
  const auto& mats = s.system.materials;
  const dem::Material& grain = mats[0].name == "grain" ? mats[0] : mats[1];
  const dem::Material& wall = mats[0].name == "wall" ? mats[0] : mats[1];
  const auto pp = dem::LinearPfc::Params::combine(grain, grain, {});
  const auto pw = dem::LinearPfc::Params::combine(grain, wall, {});
  // Series springs: grain-grain kn = 5e4, grain-wall 1e5 x 1e8 / (1e5 + 1e8).
  EXPECT_DOUBLE_EQ(pp.kn, 5.0e4);
  EXPECT_NEAR(pw.kn, 1.0e5 * 1.0e8 / (1.0e5 + 1.0e8), 1e-9);
  const auto kn = matrix(deck, "kn"), kt = matrix(deck, "kt"),
             mu = matrix(deck, "coefficientFriction");
  const auto gn = matrix(deck, "gamman"), gt = matrix(deck, "gammat");
  const int n = ex.pairs.types;
  ASSERT_EQ(n, 17);
  auto at = [&](const std::vector<double>& m, int a, int b) {
    return m[static_cast<std::size_t>((a - 1) * n + (b - 1))];
  };
  for (int a = 1; a <= n; ++a)
    for (int b = 1; b <= n; ++b) {
      const bool wall_pair = a == n || b == n;
      const auto& p = wall_pair ? pw : pp;
      EXPECT_NEAR(at(kn, a, b), p.kn, 1e-8 * p.kn);
      EXPECT_NEAR(at(kt, a, b), p.ks, 1e-8 * p.ks);
      EXPECT_DOUBLE_EQ(at(mu, a, b), p.friction);
      EXPECT_DOUBLE_EQ(at(gn, a, b), at(gn, b, a));
    }
  // Damping per unit effective mass: 2 beta sqrt(k / m*), mean damping ratios (0.4 against
  // the wall, whose mass is infinite: m* = m).
  const double m1 = ex.pairs.class_mass_kg[0], m16 = ex.pairs.class_mass_kg[15];
  // Class 1 holds the two smallest grains (radii 0.010 and 0.010 + 0.005 / 26 m).
  auto sphere = [](double r) { return 820.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r; };
  EXPECT_NEAR(m1, 0.5 * (sphere(0.010) + sphere(0.010 + 0.005 / 26.0)), 1e-15);
  EXPECT_NEAR(at(gn, 1, 16), 2 * 0.3 * std::sqrt(pp.kn * (m1 + m16) / (m1 * m16)),
              1e-7 * at(gn, 1, 16));
  EXPECT_NEAR(at(gt, 1, 1), 2 * 0.2 * std::sqrt(pp.ks / (0.5 * m1)), 1e-7 * at(gt, 1, 1));
  EXPECT_NEAR(at(gn, 16, n), 2 * 0.4 * std::sqrt(pw.kn / m16), 1e-7 * at(gn, 16, n));
  EXPECT_EQ(at(gn, n, n), 0.0);
  // Time step, gravity, frames every 0.05 s / 2e-5 s = 2500 steps, run to max_time_s.
  EXPECT_NE(deck.find("timestep        2e-05\n"), std::string::npos);
  EXPECT_NE(deck.find("fix gravi all gravity 9.81 vector 0 0 -1"), std::string::npos);
  EXPECT_NE(deck.find("dump            frames all custom 2500 dump/silo.*.dump"),
            std::string::npos);
  EXPECT_EQ(ex.last_step, 50000);
  EXPECT_NE(deck.find("run             50000 upto"), std::string::npos);
  EXPECT_NE(deck.find("zcylinder 0.15 0.0 0.0 limitForce on"), std::string::npos);
  EXPECT_EQ(deck.find("rolling_friction"), std::string::npos);
}

TEST(LiggghtsExport, RollingResistanceMapsToEpsd) {
  const auto s = parse_silo_scenario(
      scenario_text("", "contact_model = \"linear_pfc+rolling_epsd\""), "lig_unit.toml");
  const auto ex = export_liggghts(s, lattice_bed(), "bed", {});
  const std::string& deck = file(ex, "in.silo");
  EXPECT_NE(deck.find("tangential history rolling_friction epsd"), std::string::npos);
  const auto mur = matrix(deck, "coefficientRollingFriction");
  const auto etar = matrix(deck, "coefficientRollingViscousDamping");
  EXPECT_DOUBLE_EQ(mur[0], 0.05);
  EXPECT_DOUBLE_EQ(mur.back(), 0.02);  // the smaller, against the wall
  EXPECT_DOUBLE_EQ(etar[0], 0.3);
  EXPECT_DOUBLE_EQ(etar.back(), 0.2);  // the mean
}

TEST(LiggghtsExport, FloorMeshIsTheFloorLessItsGatesAndConformal) {
  const auto s = parse_silo_scenario(scenario_text(R"([[gate]]
name = "side"
shape = "circle"
r = 0.08
diameter = 0.04
open_at_s = 0.3
)"),
                                     "lig_unit.toml");
  const auto ex = export_liggghts(s, lattice_bed(), "bed", {});
  const Mesh floor = parse_stl(file(ex, "floor.stl"));
  EXPECT_TRUE(floor.all_up);
  const double half = 0.15 + 0.03;
  // The circle is cut as a 48-gon of the circle's own area.
  const double gates = 0.06 * 0.04 + std::numbers::pi * 0.02 * 0.02;
  EXPECT_NEAR(floor.area, 4 * half * half - gates, 1e-9);
  // Conformal: every edge inside the square is shared by two triangles, in opposite directions.
  std::map<std::array<double, 4>, int> edges;
  for (const auto& t : floor.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto& a = t[static_cast<std::size_t>(k)];
      const auto& b = t[static_cast<std::size_t>((k + 1) % 3)];
      EXPECT_DOUBLE_EQ(a[2], 0.0);
      ++edges[{a[0], a[1], b[0], b[1]}];
    }
  std::size_t boundary = 0;
  for (const auto& [e, count] : edges) {
    EXPECT_EQ(count, 1);
    if (edges.count({e[2], e[3], e[0], e[1]}) == 0) ++boundary;
  }
  // Unshared edges: the square's sides and the gate outlines only (4 + 48 + 4, each side of
  // the square and of the rectangle possibly split at slab boundaries).
  EXPECT_GE(boundary, 56u);
  EXPECT_LE(boundary, 56u + 2 * 60u);
  // The side gate is closed at t = 0: its own piece, removed at its open step (0.3 s / 2e-5 s).
  const Mesh gate = parse_stl(file(ex, "gate1.stl"));
  EXPECT_NEAR(gate.area, std::numbers::pi * 0.02 * 0.02, 1e-9);
  const std::string& deck = file(ex, "in.silo");
  const auto run_to_open = deck.find("run             15000 upto\nunfix           gate1wall\n");
  EXPECT_NE(run_to_open, std::string::npos);
  EXPECT_NE(deck.find("fix gate1 all mesh/surface file gate1.stl"), std::string::npos);
  EXPECT_LT(run_to_open, deck.find("run             50000 upto"));
}

TEST(LiggghtsExport, StartsAtTheBedsTimeAndStepsOnItsClock) {
  const auto s = parse_silo_scenario(scenario_text(), "lig_unit.toml");
  auto bed = lattice_bed();
  bed.time_s = 0.2;
  LiggghtsExportOptions o;
  o.run_time_s = 0.1;
  o.frame_every_s = 0.01;
  const auto ex = export_liggghts(s, bed, "bed", o);
  EXPECT_EQ(ex.first_step, 10000);
  EXPECT_EQ(ex.last_step, 15000);
  EXPECT_EQ(ex.dump_every_steps, 500);
  EXPECT_NE(file(ex, "in.silo").find("reset_timestep  10000\n"), std::string::npos);
}

TEST(LiggghtsExport, RefusesWhatLiggghtsCannotRunAsWeDo) {
  auto text = scenario_text("", "contact_model = \"hertz_mindlin\"");
  text.replace(text.find("kn = 1.0e5"), 10, "young_modulus = 1e7\npoisson_ratio = 0.3\nkn = 1.0e5");
  text.replace(text.find("kn = 1.0e8"), 10, "young_modulus = 1e9\npoisson_ratio = 0.3\nkn = 1.0e8");
  const auto s = parse_silo_scenario(text, "lig_unit.toml");
  try {
    export_liggghts(s, lattice_bed(), "bed", {});
    FAIL() << "hertz_mindlin exported";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hertz_mindlin"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("linear_pfc+rolling_epsd"), std::string::npos);
  }
  const auto ok = parse_silo_scenario(scenario_text(), "lig_unit.toml");
  EXPECT_THROW(export_liggghts(ok, io::Frame{}, "bed", {}), io::InputError);
  auto far = lattice_bed();
  far.position[3] = {1.0, 0.0, 0.1};
  EXPECT_THROW(export_liggghts(ok, far, "bed", {}), io::InputError);
}

TEST(LiggghtsExport, DischargeSystemIsTheBedInTheSilo) {
  const auto s = parse_silo_scenario(scenario_text(), "lig_unit.toml");
  const auto bed = lattice_bed();
  const auto spec = silo_discharge_system(s, bed, 1e-5);
  ASSERT_EQ(spec.particles.size(), 27u);
  EXPECT_EQ(spec.run.time_step_s.value(), 1e-5);
  EXPECT_EQ(spec.run.local_damping, 0.0);
  EXPECT_EQ(spec.particles[5].angular_velocity.y(), 1.0);
  EXPECT_EQ(spec.walls.size(), 2u);
  EXPECT_DOUBLE_EQ(silo_exit_z(s), -0.06);
}

}  // namespace
}  // namespace silosense::scenario
