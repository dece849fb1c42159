#pragma once
// A calibration file (TOML): the silo scenario to rerun, the material parameters to fit with
// their bounds, the measured target and the NLopt settings (docs/validation.md, "Calibration").
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace silosense::calibrate {

// The parameters a user may fit, and what each one changes in the scenario:
//  particle_friction  -> friction of the fill material
//  wall_friction      -> friction of the silo wall material (pairs use the smaller of the two)
//  damping_ratio      -> damping_normal and damping_shear of both materials
//  rolling_resistance -> rolling_friction of both materials (needs a "+rolling_epsd" model)
const std::vector<std::string>& parameter_names();

struct Parameter {
  std::string name;
  double min = 0.0;
  double max = 1.0;
  double start = 0.5;
};

struct LevelPoint {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct Target {
  enum class Kind { kDischargeRate, kSurfaceLevels, kAngleOfRepose };
  Kind kind = Kind::kDischargeRate;
  // Mean discharge rate [kg/s] while 20-60 % of the mass leaves (least-squares slope of the
  // mass inside against time).
  double discharge_rate_kg_s = 0.0;
  // Surface levels: measured[point][time], heights above the floor [m] at times after the gate
  // opens [s]; a disc of radius footprint_m resting on the grains (0: a thin laser ray).
  std::vector<LevelPoint> points;
  std::vector<double> times_s;
  std::vector<std::vector<double>> levels_m;
  double footprint_m = 0.0;
  // Angle of repose [deg] of the settled bed ("settled") or of the heap left at the end ("final").
  double angle_deg = 0.0;
  std::string surface = "settled";
  // How surface::measure_heap_angle fits it: "rings", a bed filling the silo (the height field
  // between 0.1 R and 0.9 R about the axis, in_silo); "heap", a free heap's flank on the floor.
  std::string fit = "rings";
};

struct CalibrationSpec {
  std::string path;           // the calibration file
  std::string scenario_path;  // resolved against the calibration file's folder
  std::string scenario_text;
  std::vector<Parameter> parameters;
  Target target;
  std::string algorithm = "bobyqa";  // bobyqa | cobyla | neldermead
  int max_evaluations = 10;
  // Fill seeds: each evaluation runs the scenario once per seed and averages what it measures
  // (the heap angle or the rate of one fill scatters by a degree or a few per cent). Empty: the
  // scenario's own seed, one run.
  std::vector<std::uint64_t> seeds;
  double initial_step = 0.25;  // fraction of each parameter's range
  double xtol = 1e-3;          // relative to the range
};

const char* to_string(Target::Kind kind);

// Reads and checks a calibration file; throws io::InputError listing every problem (file:line,
// key, fix). The scenario is parsed too, so a bad scenario fails before any run.
CalibrationSpec read_calibration_spec(const std::string& path);

}  // namespace silosense::calibrate
