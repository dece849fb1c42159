#pragma once
// One calibration evaluation: the silo scenario with the parameters substituted, run by
// scenario::run_silo into a snapshot file, and measured against the target.
#include <string>
#include <vector>

#include "silosense/calibrate/calibrator.h"
#include "silosense/scenario/silo_run.h"
#include "silosense/surface/sensors.h"

namespace silosense::calibrate {

// The scenario with `values` (in the order of spec.parameters) written into its materials, and
// snapshot times added for a surface-level target.
scenario::SiloScenario substituted_scenario(const CalibrationSpec& spec,
                                            const std::vector<double>& values);

// The lid sensor that reads a surface-level target at `point`: a plumb-bob disc of radius
// footprint_m resting on the bed, or a laser ray when footprint_m is 0.
surface::SensorSpec level_sensor(const LevelPoint& point, double footprint_m);

class SiloEvaluator {
 public:
  // Runs go to RUNS_DIR/eval_NNN.h5, removed after measuring unless `keep_runs`.
  SiloEvaluator(const CalibrationSpec& spec, std::string runs_dir, int threads, bool keep_runs);
  Evaluation operator()(int index, const std::vector<double>& values) const;

 private:
  const CalibrationSpec& spec_;
  std::string runs_dir_;
  int threads_;
  bool keep_runs_;
};

}  // namespace silosense::calibrate
