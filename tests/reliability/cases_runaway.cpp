// Runaway guards: every scenario number that could make `simulate` endless, eat the machine's
// memory or overflow a count is refused before the run (exit 2) naming the key and the fix;
// a few inputs at the limits still run (ok_).
#include <filesystem>

#include "matrix.h"

namespace silosense::test {
namespace {

// A one-grain drop onto a rigid floor (generic scenario): 3 ms of simulated time, fast.
constexpr const char* kDrop = R"(name = "drop"
[run]
duration_s = 0.003
time_step_s = "auto"
output_every_s = 0.001
gravity = [0.0, 0.0, 0.0]
threads = 1
[material.ball]
density = 2500.0
kn = 1e5
ks = 1e5
friction = 0.5
damping_normal = 0.3
damping_shear = 0.3
[material.floor]
kn = inf
ks = inf
friction = 0.5
[[particle]]
position = [0.0, 0.0, 0.0105]
velocity = [0.0, 0.0, -1.0]
radius = 0.01
material = "ball"
[[wall]]
type = "plane"
name = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "floor"
[[wall]]
type = "cylinder"
name = "side"
radius = 0.5
z_min = 0.0
z_max = 1.0
material = "floor"
)";

// The thesis triaxial cell, refused before its sample is built in every case here.
constexpr const char* kTriaxial = R"(name = "tri"
[run]
time_step_s = "auto"
contact_model = "linear_pfc"
[material.pe]
density = 820.0
kn = 1.0e8
ks = 1.0e8
friction = 0.5
[material.platen]
density = 7850.0
kn = 1.0e8
ks = 1.0e8
friction = 0.0
[triaxial]
material = "pe"
wall_material = "platen"
height = 4.0
diameter = 2.0
particles = 8615
radius_min = 0.035
radius_max = 0.07
porosity = 0.40
strain_rate = 0.05
)";

// The shared tiny silo with one edit, refused before any grain is placed.
Case silo(std::string name, std::string from, std::string to, std::vector<std::string> message,
          int exit_code = 2) {
  return {.name = std::move(name),
          .fixtures = {"tiny.toml"},
          .setup = [from, to](const std::string& dir) { edit_file(dir + "/tiny.toml", from, to); },
          .args = "simulate tiny.toml -o run.h5 -q",
          .exit_code = exit_code,
          .message = std::move(message),
          .unchanged = {"tiny.toml"},
          .absent = {"run.h5"},
          .timeout_s = 30};
}

// A generic or triaxial scenario text with one edit.
Case text_case(std::string name, const char* base, std::string from, std::string to,
               std::vector<std::string> message, int exit_code = 2) {
  const std::string text = base;
  return {
      .name = std::move(name),
      .setup =
          [text, from, to](const std::string& dir) {
            put_text(dir + "/s.toml", text);
            if (!from.empty()) edit_file(dir + "/s.toml", from, to);
          },
      .args = "simulate s.toml -o run.h5 -q",
      .exit_code = exit_code,
      .message = std::move(message),
      .unchanged = {"s.toml"},
      .absent = exit_code == 0 ? std::vector<std::string>{} : std::vector<std::string>{"run.h5"},
      .timeout_s = 30};
}
Case drop(std::string name, std::string from, std::string to, std::vector<std::string> message,
          int exit_code = 2) {
  return text_case(std::move(name), kDrop, std::move(from), std::move(to), std::move(message),
                   exit_code);
}
Case tri(std::string name, std::string from, std::string to, std::vector<std::string> message) {
  return text_case(std::move(name), kTriaxial, std::move(from), std::move(to), std::move(message));
}

std::vector<Case> runaway_cases() {
  std::vector<Case> v;
  // Material keys of the silo's grains: inf, nan, negative, zero, absurd.
  const std::string kn = "density = 820.0\nkn = 1.0e5";
  v.push_back(silo("hang_grain_kn_inf", kn, "density = 820.0\nkn = inf",
                   {"material.grain.kn = inf", "a grain cannot be rigid", "finite stiffness"}));
  v.push_back(silo("strict_grain_kn_nan", kn, "density = 820.0\nkn = nan", {"kn", "out of range"}));
  v.push_back(
      silo("strict_grain_kn_negative", kn, "density = 820.0\nkn = -1.0e5", {"kn", "out of range"}));
  v.push_back(
      silo("strict_grain_kn_zero", kn, "density = 820.0\nkn = 0.0", {"kn", "out of range"}));
  v.push_back(silo("hang_grain_kn_absurd", kn, "density = 820.0\nkn = 1e300",
                   {"material.grain.kn = 1e+300", "a grain cannot be rigid"}));
  v.push_back(silo("hang_grain_kn_below_floor", kn, "density = 820.0\nkn = 1e100",
                   {"below the floor", "kn", "run.time_step_s"}));
  v.push_back(silo("hang_grain_kn_huge_cost", kn, "density = 820.0\nkn = 1e16",
                   {"run.max_particle_steps", "kn", "fill.radius_min", "settle.max_time_s"}));
  const std::string ks = "kn = 1.0e5\nks = 1.0e5";
  v.push_back(silo("hang_grain_ks_inf", ks, "kn = 1.0e5\nks = inf",
                   {"material.grain.ks = inf", "a grain cannot be rigid"}));
  v.push_back(silo("strict_grain_ks_nan", ks, "kn = 1.0e5\nks = nan", {"ks", "out of range"}));
  v.push_back(
      silo("strict_grain_ks_negative", ks, "kn = 1.0e5\nks = -5.0", {"ks", "out of range"}));
  v.push_back(silo("hang_grain_ks_absurd", ks, "kn = 1.0e5\nks = 1e300",
                   {"material.grain.ks = 1e+300", "a grain cannot be rigid"}));
  const std::string rho = "density = 820.0";
  v.push_back(silo("strict_grain_density_inf", rho, "density = inf", {"density", "out of range"}));
  v.push_back(silo("strict_grain_density_nan", rho, "density = nan", {"density", "out of range"}));
  v.push_back(
      silo("strict_grain_density_negative", rho, "density = -820.0", {"density", "out of range"}));
  v.push_back(silo("strict_grain_density_zero", rho, "density = 0.0",
                   {"material.grain.density = 0", "must be > 0"}));
  v.push_back(silo("strict_grain_density_absurd", rho, "density = 1e9",
                   {"density", "out of range", "100000"}));
  v.push_back(
      silo("hang_grain_density_tiny", rho, "density = 1e-300", {"below the floor", "density"}));
  const std::string mu = "friction = 0.5";
  v.push_back(
      silo("strict_grain_friction_inf", mu, "friction = inf", {"friction", "out of range"}));
  v.push_back(
      silo("strict_grain_friction_nan", mu, "friction = nan", {"friction", "out of range"}));
  v.push_back(
      silo("strict_grain_friction_negative", mu, "friction = -0.5", {"friction", "out of range"}));
  const std::string dn = "damping_normal = 0.3";
  v.push_back(silo("strict_grain_damping_nan", dn, "damping_normal = nan",
                   {"damping_normal", "out of range"}));
  v.push_back(silo("strict_grain_damping_one", dn, "damping_normal = 1.0",
                   {"damping_normal", "out of range"}));
  v.push_back(silo("strict_grain_damping_negative", dn, "damping_normal = -0.3",
                   {"damping_normal", "out of range"}));
  v.push_back(silo("strict_grain_damping_shear_inf", "damping_shear = 0.3", "damping_shear = inf",
                   {"damping_shear", "out of range"}));
  v.push_back(silo("hang_hertz_young_inf", "contact_model", "contact_model", {}, 2));
  v.back().setup = [](const std::string& dir) {
    edit_file(dir + "/tiny.toml", "time_step_s = \"auto\"",
              "time_step_s = \"auto\"\ncontact_model = \"hertz_mindlin\"");
    edit_file(dir + "/tiny.toml", "density = 820.0",
              "density = 820.0\nyoung_modulus = inf\npoisson_ratio = 0.3\nrestitution = 0.5");
    edit_file(dir + "/tiny.toml", "density = 7850.0",
              "density = 7850.0\nyoung_modulus = inf\npoisson_ratio = 0.3\nrestitution = 0.5");
  };
  v.back().message = {"material.grain.young_modulus = inf", "a grain cannot be rigid"};
  v.push_back(silo("strict_wall_kn_nan", "density = 7850.0\nkn = 1.0e8",
                   "density = 7850.0\nkn = nan", {"kn", "out of range"}));
  v.push_back(silo("strict_wall_ks_negative", "kn = 1.0e8\nks = 1.0e8", "kn = 1.0e8\nks = -1.0",
                   {"ks", "out of range"}));

  // Grain counts: given past memory, auto past the cap (no overflow), the integer range.
  v.push_back(silo("hang_fill_particles_50M", "particles = 500", "particles = 50000000",
                   {"fill.particles", "GB", "available", "lower the count"}));
  v.push_back(silo("strict_fill_particles_past_cap", "particles = 500", "particles = 50000001",
                   {"particles", "out of range"}));
  v.push_back(silo("strict_fill_particles_negative", "particles = 500", "particles = -1",
                   {"particles", "out of range"}));
  v.push_back(
      silo("crash_fill_auto_count_overflow", "particles = 500\n", "particles = 0\n",
           {"fill.particles = 0 (auto)", "grains", "above the limit", "raise fill.radius_min"}));
  v.back().setup = [](const std::string& dir) {
    edit_file(dir + "/tiny.toml", "diameter = 0.3\nheight = 0.3", "diameter = 1e6\nheight = 1e6");
    edit_file(dir + "/tiny.toml", "particles = 500\nheight = 0.18", "particles = 0\nheight = 1e5");
    edit_file(dir + "/tiny.toml", "radius_min = 0.010\nradius_max = 0.015",
              "radius_min = 1e-9\nradius_max = 1e-9");
  };
  v.push_back(silo("hang_fill_auto_count_memory", "particles = 500\n", "particles = 0\n",
                   {"fill.particles = 0 (auto)", "GB", "available"}));
  v.back().setup = [](const std::string& dir) {
    edit_file(dir + "/tiny.toml", "particles = 500", "particles = 0");
    edit_file(dir + "/tiny.toml", "radius_min = 0.010\nradius_max = 0.015",
              "radius_min = 0.0004\nradius_max = 0.0004");
  };
  v.push_back(silo("strict_fill_radius_min_nan", "radius_min = 0.010", "radius_min = nan",
                   {"radius_min", "out of range"}));
  v.push_back(silo("strict_fill_radius_min_zero", "radius_min = 0.010", "radius_min = 0.0",
                   {"radius_min", "out of range"}));
  v.push_back(silo("strict_fill_porosity_inf", "porosity = 0.45", "porosity = inf",
                   {"porosity", "out of range"}));
  v.push_back(
      silo("strict_fill_height_nan", "height = 0.18", "height = nan", {"height", "out of range"}));
  v.push_back(silo("strict_fill_multiplier_absurd", "seed = 3",
                   "seed = 3\ninitial_multiplier = 100.0", {"initial_multiplier", "out of range"}));
  v.push_back(silo("hang_pluviation_rain_rate_tiny", "seed = 3",
                   "seed = 3\nmethod = \"pluviation\"\nrain_rate_kg_s = 1e-200",
                   {"fill.rain_rate_kg_s", "run.max_particle_steps"}));

  // Simulated times and the time step.
  v.push_back(silo("hang_settle_max_time_absurd", "max_time_s = 1.0", "max_time_s = 1e300",
                   {"settle.max_time_s", "run.max_particle_steps"}));
  v.push_back(silo("strict_settle_max_time_inf", "max_time_s = 1.0", "max_time_s = inf",
                   {"max_time_s", "out of range"}));
  v.push_back(silo("hang_discharge_max_time_absurd", "max_time_s = 3.0", "max_time_s = 1e12",
                   {"discharge.max_time_s", "run.max_particle_steps"}));
  v.push_back(silo("strict_discharge_max_time_nan", "max_time_s = 3.0", "max_time_s = nan",
                   {"max_time_s", "out of range"}));
  v.push_back(silo("hang_snapshot_every_tiny", "snapshot_every_s = 0.25", "snapshot_every_s = 1e-9",
                   {"discharge.snapshot_every_s", "frames"}));
  v.push_back(silo("hang_time_step_below_floor", "time_step_s = \"auto\"", "time_step_s = 1e-12",
                   {"below the floor", "run.time_step_s"}));
  v.push_back(silo("strict_time_step_zero", "time_step_s = \"auto\"", "time_step_s = 0.0",
                   {"time_step_s", "out of range"}));
  v.push_back(silo("strict_time_step_nan", "time_step_s = \"auto\"", "time_step_s = nan",
                   {"time_step_s", "out of range"}));
  v.push_back(silo("strict_time_step_inf", "time_step_s = \"auto\"", "time_step_s = inf",
                   {"time_step_s", "out of range"}));
  v.push_back(silo("strict_time_step_negative", "time_step_s = \"auto\"", "time_step_s = -1e-5",
                   {"time_step_s", "out of range"}));
  v.push_back(silo("silent_time_step_above_stable", "time_step_s = \"auto\"", "time_step_s = 0.1",
                   {"run.time_step_s", "above the stable time step"}));
  v.push_back(silo("strict_time_step_safety_zero", "time_step_s = \"auto\"",
                   "time_step_s = \"auto\"\ntime_step_safety = 0.0",
                   {"time_step_safety", "out of range"}));
  v.push_back(silo("hang_max_particle_steps_small", "time_step_s = \"auto\"",
                   "time_step_s = \"auto\"\nmax_particle_steps = 1000.0",
                   {"run.max_particle_steps = 1e+03", "raise run.max_particle_steps"}));
  v.push_back(silo("hang_skin_ratio_absurd", "time_step_s = \"auto\"",
                   "time_step_s = \"auto\"\nneighbor_skin_ratio = 1e6",
                   {"neighbor_skin_ratio", "out of range"}));

  // Generic scenarios: [[particle]] and [[wall]] values.
  v.push_back(drop("hang_generic_particle_kn_inf", "kn = 1e5", "kn = inf",
                   {"material.ball.kn = inf", "a grain cannot be rigid"}));
  v.push_back(drop("hang_generic_duration_absurd", "duration_s = 0.003", "duration_s = 1e300",
                   {"run.duration_s", "run.max_particle_steps", "run.time_step_s"}));
  v.push_back(drop("strict_generic_duration_inf", "duration_s = 0.003", "duration_s = inf",
                   {"duration_s", "out of range"}));
  v.push_back(drop("strict_generic_duration_nan", "duration_s = 0.003", "duration_s = nan",
                   {"duration_s", "out of range"}));
  v.push_back(drop("hang_generic_output_every_tiny",
                   "duration_s = 0.003\ntime_step_s = \"auto\"\noutput_every_s = 0.001",
                   "duration_s = 10.0\ntime_step_s = \"auto\"\noutput_every_s = 1e-300",
                   {"run.output_every_s", "frames", "raise run.output_every_s"}));
  v.push_back(drop("strict_generic_radius_nan", "radius = 0.01", "radius = nan",
                   {"radius", "out of range"}));
  v.push_back(drop("strict_generic_radius_inf", "radius = 0.01", "radius = inf",
                   {"radius", "out of range"}));
  v.push_back(drop("strict_generic_radius_absurd", "radius = 0.01", "radius = 1e9",
                   {"radius", "out of range"}));
  v.push_back(drop("strict_generic_position_absurd", "position = [0.0, 0.0, 0.0105]",
                   "position = [1e300, 0.0, 0.0105]", {"position", "out of range"}));
  v.push_back(drop("strict_generic_position_nan", "position = [0.0, 0.0, 0.0105]",
                   "position = [nan, 0.0, 0.0105]", {"position", "not a finite number"}));
  v.push_back(drop("strict_generic_velocity_absurd", "velocity = [0.0, 0.0, -1.0]",
                   "velocity = [0.0, 0.0, -1e200]", {"velocity", "out of range"}));
  v.push_back(drop("strict_generic_velocity_inf", "velocity = [0.0, 0.0, -1.0]",
                   "velocity = [0.0, 0.0, -inf]", {"velocity", "not a finite number"}));
  v.push_back(drop("strict_generic_wall_point_absurd", "point = [0.0, 0.0, 0.0]",
                   "point = [0.0, 0.0, -1e200]", {"point", "out of range"}));
  v.push_back(drop("strict_generic_cylinder_radius_inf", "radius = 0.5", "radius = inf",
                   {"radius", "out of range"}));
  v.push_back(drop("strict_generic_cylinder_z_nan", "z_min = 0.0", "z_min = nan",
                   {"z_min", "out of range"}));
  v.push_back(drop("strict_generic_density_absurd", "density = 2500.0", "density = 1e200",
                   {"density", "out of range"}));
  v.push_back(drop("hang_generic_kn_absurd", "kn = 1e5", "kn = 1e300",
                   {"material.ball.kn = 1e+300", "a grain cannot be rigid"}));
  v.push_back(drop("hang_generic_kn_below_floor", "kn = 1e5", "kn = 1e100",
                   {"below the floor", "kn", "run.time_step_s"}));

  // Triaxial keys.
  v.push_back(tri("hang_triaxial_particles_50M", "particles = 8615", "particles = 50000000",
                  {"triaxial.particles", "GB", "available"}));
  v.push_back(tri("crash_triaxial_auto_count_overflow",
                  "particles = 8615\nradius_min = 0.035\n"
                  "radius_max = 0.07",
                  "particles = 0\nradius_min = 1e-7\nradius_max = 1e-7",
                  {"triaxial.particles = 0 (auto)", "above the limit"}));
  v.push_back(tri("hang_triaxial_strain_rate_tiny", "strain_rate = 0.05", "strain_rate = 1e-200",
                  {"triaxial.strain_rate", "run.max_particle_steps"}));
  v.push_back(tri("hang_triaxial_consolidation_absurd", "strain_rate = 0.05",
                  "strain_rate = 0.05\nconsolidation_max_time = 1e300",
                  {"triaxial.consolidation_max_time", "run.max_particle_steps"}));
  v.push_back(tri("hang_triaxial_grain_kn_inf", "density = 820.0\nkn = 1.0e8",
                  "density = 820.0\nkn = inf",
                  {"material.pe.kn = inf", "a grain cannot be rigid"}));
  v.push_back(tri("strict_triaxial_confining_nan", "strain_rate = 0.05",
                  "strain_rate = 0.05\nconfining_stress = nan",
                  {"confining_stress", "out of range"}));
  v.push_back(tri("strict_triaxial_radius_min_inf", "radius_min = 0.035", "radius_min = inf",
                  {"radius_min", "out of range"}));

  // Inputs at the limits that still run.
  v.push_back(drop("ok_generic_drop_runs", "", "", {}, 0));
  v.back().check = [](const std::string& dir, const RunResult&) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/run.h5"));
  };
  v.push_back(drop("ok_generic_density_at_limit", "density = 2500.0", "density = 1e5", {}, 0));
  v.push_back(drop("ok_generic_far_position", "position = [0.0, 0.0, 0.0105]",
                   "position = [9e5, 0.0, 0.0105]", {}, 0));
  v.push_back(drop("ok_generic_cost_just_under", "time_step_s = \"auto\"",
                   "time_step_s = 1e-5\nmax_particle_steps = 30300.0", {}, 0));
  v.push_back(drop("hang_generic_cost_just_over", "time_step_s = \"auto\"",
                   "time_step_s = 1e-5\nmax_particle_steps = 30000.0",
                   {"run.max_particle_steps = 3e+04", "run.duration_s = 0.003 s"}));
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Runaway, runaway_cases());

}  // namespace silosense::test
