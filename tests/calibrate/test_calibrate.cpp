// Calibration parts against analytic references: the NLopt search finds the minimum of a known
// function, a resumed search replays its log exactly, and the lid sensors read known beds. The
// angle of a bed inside the wall is surface::measure_heap_angle's (tests/surface).
#include <gtest/gtest.h>

#include <cmath>

#include "silosense/calibrate/calibrator.h"
#include "silosense/calibrate/silo_evaluator.h"
#include "silosense/io/errors.h"
#include "silosense/surface/particle_bed.h"
#include "silosense/surface/sensors.h"

namespace silosense::calibrate {
namespace {

CalibrationSpec quadratic_spec(const std::string& algorithm, int evaluations) {
  CalibrationSpec s;
  s.algorithm = algorithm;
  s.max_evaluations = evaluations;
  s.xtol = 1e-6;
  s.parameters = {{"particle_friction", 0.1, 0.9, 0.7}, {"damping_ratio", 0.0, 0.8, 0.1}};
  return s;
}

// Misfit with its minimum 0 at (0.35, 0.55): a smooth bowl, as a calibration objective near its
// optimum. Reference: the known minimiser; tolerance 0.01 (1.25 % of the ranges).
Evaluation bowl(int index, const std::vector<double>& p) {
  Evaluation e;
  e.index = index;
  e.parameters = p;
  e.measured = p[0];
  e.misfit = std::pow(p[0] - 0.35, 2) + 2.0 * std::pow(p[1] - 0.55, 2);
  return e;
}

class Algorithms : public ::testing::TestWithParam<const char*> {};

TEST_P(Algorithms, FindTheMinimumOfABowl) {
  const auto r = run_calibration(quadratic_spec(GetParam(), 200), {}, bowl);
  ASSERT_GE(r.best, 0);
  const auto& b = r.evaluations[static_cast<std::size_t>(r.best)];
  EXPECT_NEAR(b.parameters[0], 0.35, 0.01) << GetParam();
  EXPECT_NEAR(b.parameters[1], 0.55, 0.01) << GetParam();
  // The search stays inside the bounds.
  for (const auto& e : r.evaluations) {
    EXPECT_GE(e.parameters[0], 0.1);
    EXPECT_LE(e.parameters[0], 0.9);
  }
}

INSTANTIATE_TEST_SUITE_P(Calibrate, Algorithms,
                         ::testing::Values("bobyqa", "cobyla", "neldermead"));

TEST(Calibrate, OneParameterBobyqa) {
  CalibrationSpec s = quadratic_spec("bobyqa", 60);
  s.parameters.resize(1);
  const auto r = run_calibration(s, {}, [](int i, const std::vector<double>& p) {
    return bowl(i, {p[0], 0.55});
  });
  ASSERT_GE(r.best, 0);
  EXPECT_NEAR(r.evaluations[static_cast<std::size_t>(r.best)].parameters[0], 0.35, 0.01);
  // The first evaluation is the given start, although it lies closer to a bound than the
  // initial step (BOBYQA would move it).
  s.parameters[0].start = 0.15;
  const auto near_bound = run_calibration(s, {}, [](int i, const std::vector<double>& p) {
    return bowl(i, {p[0], 0.55});
  });
  EXPECT_DOUBLE_EQ(near_bound.evaluations.front().parameters[0], 0.15);
}

// Resume: an interrupted search (5 evaluations), continued to 12 from its log, calls the
// objective only 7 times and ends with exactly the evaluations of an uninterrupted 12.
TEST(Calibrate, ResumeReplaysTheLogWithoutRerunning) {
  const auto full = run_calibration(quadratic_spec("bobyqa", 12), {}, bowl);
  ASSERT_EQ(full.evaluations.size(), 12u);
  std::string log = log_header(quadratic_spec("bobyqa", 12));
  run_calibration(quadratic_spec("bobyqa", 5), {}, bowl,
                  [&](const Evaluation& e) { log += log_row(e); });
  const std::string path = ::testing::TempDir() + "calibrate_resume_log.csv";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(log.c_str(), f);
    std::fputs("5,0.3", f);  // a row cut short by the interruption
    std::fclose(f);
  }
  const auto previous = read_log(path, quadratic_spec("bobyqa", 12));
  ASSERT_EQ(previous.size(), 5u);
  int calls = 0;
  const auto resumed = run_calibration(quadratic_spec("bobyqa", 12), previous,
                                       [&](int i, const std::vector<double>& p) {
                                         ++calls;
                                         return bowl(i, p);
                                       });
  EXPECT_EQ(calls, 7);
  EXPECT_EQ(resumed.replayed, 5);
  ASSERT_EQ(resumed.evaluations.size(), full.evaluations.size());
  for (std::size_t k = 0; k < full.evaluations.size(); ++k) {
    EXPECT_EQ(resumed.evaluations[k].parameters, full.evaluations[k].parameters) << k;
    EXPECT_EQ(resumed.evaluations[k].misfit, full.evaluations[k].misfit) << k;
  }
  // A log from other settings is refused rather than silently mixed in.
  auto other = quadratic_spec("bobyqa", 12);
  other.parameters[0].start = 0.2;
  EXPECT_THROW(run_calibration(other, previous, bowl), io::InputError);
}

// The level a surface-level target reads at (x, y): its lid sensor (a plumb-bob of the footprint
// radius, a laser at 0) on the bed of the frame, in a silo of radius 0.5 m, floor at floor_z.
double lid_level(const io::Frame& f, double x, double y, double footprint, double floor_z) {
  io::SiloGeometry silo;
  silo.radius_m = 0.5;
  silo.height_m = 1.0;
  silo.floor_z_m = floor_z;
  const surface::ParticleBed bed(f, silo);
  return surface::read_sensor(level_sensor({"p", x, y}, footprint), bed).true_level_m;
}

// A disc of radius a over one sphere (centre height zc, radius r) at horizontal distance d
// rests at zc + sqrt(r^2 - (d - a)^2) when d > a, on the top zc + r when d <= a.
TEST(SurfaceMeasure, DiscRestingOnASphere) {
  io::Frame f;
  f.id = {0};
  f.position = {{0.0, 0.0, 0.30}};
  f.radius = {0.02};
  f.velocity = {{0, 0, 0}};
  EXPECT_NEAR(lid_level(f, 0.0, 0.0, 0.0, 0.0), 0.32, 1e-12);
  EXPECT_NEAR(lid_level(f, 0.012, 0.0, 0.0, 0.0), 0.30 + std::sqrt(0.02 * 0.02 - 0.012 * 0.012),
              1e-12);
  EXPECT_NEAR(lid_level(f, 0.03, 0.0, 0.015, 0.0), 0.30 + std::sqrt(0.02 * 0.02 - 0.015 * 0.015),
              1e-12);
  EXPECT_NEAR(lid_level(f, 0.01, 0.0, 0.015, 0.0), 0.32, 1e-12);
  EXPECT_NEAR(lid_level(f, 0.05, 0.0, 0.0, 0.1), 0.0, 1e-12);  // empty column: the floor
}

void write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr) << path;
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

constexpr const char* kSilo = R"(name = "s"
[material.grain]
density = 820.0
kn = 1.0e5
ks = 1.0e5
friction = 0.5
[material.wall]
density = 7850.0
kn = 1.0e8
ks = 1.0e8
[silo]
diameter = 1.6
height = 1.0
wall_material = "wall"
[[gate]]
size_x = 0.3
size_y = 0.1
[fill]
material = "grain"
height = 0.75
radius_min = 0.02
radius_max = 0.03
)";

// Measured levels in the form of the thesis' Table 6.1 file (comment lines, sim_<t>s columns,
// a quoted lab column), with the lid points' coordinates from a second CSV.
TEST(CalibrationSpec, ReadsLevelsInTheThesisTableForm) {
  const std::string dir = ::testing::TempDir();
  write_file(dir + "silo.toml", kSilo);
  write_file(dir + "levels.csv",
             "# Thesis Table 6.1, model 1. Levels in m.\n"
             "point,sim_9.92s,sim_15.1s,sim_20.0s,sim_24.0s,sim_27.3s,lab_values_as_printed\n"
             "p01,0.598,0.557,0.514,0.399,0.275,\"0.461 0.456 0.417 0.343\"\n"
             "p02,0.63,0.58,0.52,0.39,0.257,\"0.478 0.451 0.451 0.368\"\n");
  write_file(dir + "points.csv", "point,x_m,y_m\np01,0.5,0.0\np02,0.0,-0.4\n");
  const std::string cal =
      "scenario = \"silo.toml\"\n[[parameter]]\nname = \"wall_friction\"\n"
      "min = 0.1\nmax = 0.7\n[target]\nkind = \"surface_levels\"\n"
      "levels_csv = \"levels.csv\"\npoints_csv = \"points.csv\"\n";
  write_file(dir + "cal.toml", cal);
  const auto spec = read_calibration_spec(dir + "cal.toml");
  ASSERT_EQ(spec.target.kind, Target::Kind::kSurfaceLevels);
  EXPECT_EQ(spec.target.times_s, (std::vector<double>{9.92, 15.1, 20.0, 24.0, 27.3}));
  ASSERT_EQ(spec.target.points.size(), 2u);
  EXPECT_EQ(spec.target.points[1].name, "p02");
  EXPECT_DOUBLE_EQ(spec.target.points[1].y_m, -0.4);
  EXPECT_DOUBLE_EQ(spec.target.levels_m[0][4], 0.275);
  EXPECT_DOUBLE_EQ(spec.parameters[0].start, 0.4);  // midpoint by default

  // A point without coordinates, and an unknown column prefix, are named with the fix.
  write_file(dir + "points.csv", "point,x_m,y_m\np01,0.5,0.0\n");
  write_file(dir + "cal.toml", cal + "levels_column = \"lab\"\n");
  try {
    read_calibration_spec(dir + "cal.toml");
    FAIL() << "expected io::InputError";
  } catch (const io::InputError& e) {
    const std::string all = e.what();
    EXPECT_NE(all.find("no column named lab_<time>s"), std::string::npos) << all;
  }
  write_file(dir + "cal.toml", cal);
  try {
    read_calibration_spec(dir + "cal.toml");
    FAIL() << "expected io::InputError";
  } catch (const io::InputError& e) {
    const std::string all = e.what();
    EXPECT_NE(all.find("point \"p02\""), std::string::npos) << all;
    EXPECT_NE(all.find("p02,x_m,y_m"), std::string::npos) << all;
  }
  // A lid point beyond the wall (radius 0.8 m) would read no bed.
  write_file(dir + "points.csv", "point,x_m,y_m\np01,0.5,0.0\np02,0.0,-0.9\n");
  try {
    read_calibration_spec(dir + "cal.toml");
    FAIL() << "expected io::InputError";
  } catch (const io::InputError& e) {
    const std::string all = e.what();
    EXPECT_NE(all.find("point \"p02\" at (0, -0.9) m lies outside the silo wall"),
              std::string::npos)
        << all;
  }
}

// Seeds: whole, distinct numbers; the log's header names them, so a resume with other seeds is
// refused; a heap fit is chosen with fit = "heap".
TEST(CalibrationSpec, SeedsAndHeapFit) {
  const std::string dir = ::testing::TempDir();
  write_file(dir + "silo.toml", kSilo);
  const std::string head = "scenario = \"silo.toml\"\n";
  const std::string tail =
      "[[parameter]]\nname = \"particle_friction\"\nmin = 0.1\nmax = 0.7\n"
      "[target]\nkind = \"angle_of_repose\"\nangle_deg = 25.0\nfit = \"heap\"\n";
  write_file(dir + "seeds.toml", head + "seeds = [3, 1, 2]\n" + tail);
  const auto spec = read_calibration_spec(dir + "seeds.toml");
  EXPECT_EQ(spec.seeds, (std::vector<std::uint64_t>{3, 1, 2}));
  EXPECT_EQ(spec.target.fit, "heap");
  EXPECT_EQ(log_header(spec),
            "index,particle_friction,measured_mean_of_seeds_3_1_2,misfit,wall_time_s,status\n");
  write_file(dir + "seeds.toml", head + tail);
  EXPECT_EQ(log_header(read_calibration_spec(dir + "seeds.toml")),
            "index,particle_friction,measured,misfit,wall_time_s,status\n");
  for (const char* bad :
       {"seeds = [1.5]\n", "seeds = [2, 2]\n", "seeds = []\n", "seeds = [-1]\n"}) {
    write_file(dir + "seeds.toml", head + bad + tail);
    try {
      read_calibration_spec(dir + "seeds.toml");
      ADD_FAILURE() << "expected io::InputError for " << bad;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("seeds"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace silosense::calibrate
