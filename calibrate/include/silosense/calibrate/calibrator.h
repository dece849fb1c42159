#pragma once
// The calibration loop: NLopt (BOBYQA, COBYLA or Nelder-Mead, derivative-free) over the chosen
// parameters scaled to [0, 1], one silo run per evaluation. Every evaluation is logged as it
// finishes; a resumed calibration replays the logged ones in order (NLopt is deterministic, so
// it asks for the same points again) and runs only the rest.
#include <functional>
#include <string>
#include <vector>

#include "silosense/calibrate/calibration_spec.h"

namespace silosense::calibrate {

struct Evaluation {
  int index = 0;
  std::vector<double> parameters;  // in the order of CalibrationSpec::parameters
  double measured = 0.0;           // kg/s, m (RMS level) or deg
  double misfit = 0.0;             // what is minimised
  double wall_time_s = 0.0;
  std::string status = "ok";  // "ok", or why the run failed (then misfit is a penalty)
};

struct CalibrationResult {
  std::vector<Evaluation> evaluations;
  int best = -1;     // index into evaluations
  int replayed = 0;  // taken from the log, not rerun
  std::string termination;
};

using Evaluator = std::function<Evaluation(int index, const std::vector<double>& parameters)>;

// Runs the search. `previous` are logged evaluations to replay (they must be the first ones the
// search asks for: otherwise io::InputError, as the log was made with other settings);
// `on_new` sees each fresh evaluation as soon as it is done (append it to the log there).
CalibrationResult run_calibration(const CalibrationSpec& spec,
                                  const std::vector<Evaluation>& previous,
                                  const Evaluator& evaluate,
                                  const std::function<void(const Evaluation&)>& on_new = {});

// The evaluation log (CSV): index, one column per parameter, measured, misfit, wall_time_s,
// status. Numbers are written with 17 digits so that a replay sees the same values.
std::string log_header(const CalibrationSpec& spec);
std::string log_row(const Evaluation& e);
// Reads a log written for `spec`; throws io::InputError when its columns do not match.
std::vector<Evaluation> read_log(const std::string& path, const CalibrationSpec& spec);

}  // namespace silosense::calibrate
