#pragma once
// The sensor-placement search: for each sensor count k, NLopt over the (r, theta) of every
// sensor, a global phase then local polishes from several starts, mount constraints as penalties.
// Options in (validated), a summary out, a callback between (Ceres' Solver pattern).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "silosense/optimize/objective.h"

namespace silosense::optimize {

enum class GlobalAlgorithm { kNone, kDirectL, kCrs2, kIsres, kMlsl };
enum class LocalAlgorithm { kNone, kBobyqa, kCobyla };
std::string algorithm_name(GlobalAlgorithm a);
std::string algorithm_name(LocalAlgorithm a);
GlobalAlgorithm parse_global_algorithm(
    const std::string& name);                                   // direct-l, crs2, isres, mlsl, none
LocalAlgorithm parse_local_algorithm(const std::string& name);  // bobyqa, cobyla, none

struct SearchProgress {
  int sensors = 0;          // k being searched
  std::string phase;        // "global", "local"
  int evaluations = 0;      // objective evaluations so far for this k
  double best_value = 0.0;  // best penalised objective so far
};
// Return false to stop the search for this k (the best layout so far is kept).
using SearchCallback = std::function<bool(const SearchProgress&)>;

struct SearchOptions {
  int min_sensors = 1;
  int max_sensors = 4;
  // CRS2 by default: on the non-smooth max-error landscape it found the lowest errors in our
  // comparison (docs/optimize.md); DIRECT-L and MLSL-LDS are deterministic alternatives.
  GlobalAlgorithm global = GlobalAlgorithm::kCrs2;
  LocalAlgorithm local = LocalAlgorithm::kBobyqa;
  int global_restarts = 4;                // independent runs of a stochastic global algorithm
  int global_evaluations_per_dim = 1000;  // budget of one global run = this x dimensions
  int local_evaluations = 400;            // per local start
  int random_starts = 8;                  // local polishes from random feasible layouts
  bool start_from_heuristics = true;      // also polish the k-sensor heuristics (1/6 D, ring)
  std::uint64_t seed = 1;
  double tolerance = 1e-7;  // relative tolerance on the parameters, local phase
  MountConstraints constraints;
  // Rotational symmetry of the scenario set about the axis. 1: none. n >= 2: the set is
  // invariant under turns of 2 pi / n (one run presented at n evenly spaced gate angles), so
  // sensor 0's azimuth is searched in [0, 2 pi / n) only. 0: invariant under any turn (an
  // axisymmetric set), sensor 0 is fixed at theta = 0, one dimension fewer.
  int rotational_symmetry = 1;
  // Penalty per metre of constraint violation, in units of the objective (fractions); large
  // enough that no infeasible layout wins against a feasible one.
  double penalty_per_m = 100.0;
  std::string sensor_model = "laser";
  SearchCallback callback;

  // Every problem with the options for this silo radius, naming the field, its value and the
  // rule; also rejects k larger than the constraints allow to fit (min spacing).
  io::Problems check(double silo_radius_m, const std::string& where) const;
  bool is_valid(double silo_radius_m, std::string* why) const;
};

struct SearchSummary {
  int sensors = 0;
  Layout best;
  bool feasible = false;
  double violation_m = 0.0;
  double value = 0.0;   // objective of the best layout, without penalty
  Evaluation training;  // full evaluation of the best layout on the training set
  int evaluations = 0;
  double wall_time_s = 0.0;
  std::string termination;  // NLopt's reason for the phase that produced the best, or "callback"
  std::string global_algorithm;
  std::string local_algorithm;

  std::string brief_report() const;
};

// One k. Throws io::InputError for invalid options; an infeasible best is reported, not thrown.
SearchSummary search_layout(const Objective& objective, int sensors, const SearchOptions& options);
// k = min_sensors..max_sensors: the Pareto front of error against sensor count.
std::vector<SearchSummary> search_pareto(const Objective& objective, const SearchOptions& options);

// The most sensors that can keep min_spacing_m inside r <= R - clearance (a packing bound,
// conservative: hexagonal packing density over the usable disk grown by half a spacing).
int max_feasible_sensors(double silo_radius_m, const MountConstraints& constraints);

}  // namespace silosense::optimize
