#pragma once
// The Monte Carlo baseline: how good is a layout drawn at random? The thesis compared 1 and 2
// random points with its patterns; here N seeded random layouts of k sensors are judged by the
// same objective and summarised by the distribution of the chosen aggregate.
#include <cstdint>
#include <span>
#include <vector>

#include "silosense/optimize/objective.h"

namespace silosense::optimize {

struct RandomStudy {
  int sensors = 0;
  std::vector<double> values;  // the chosen aggregate of each draw, ascending
  double p5 = 0.0;
  double median = 0.0;
  double p95 = 0.0;
};

// Nearest-rank quantile of ascending values (q in [0, 1]); 0 for an empty vector.
double nearest_rank_quantile(std::span<const double> ascending, double q);

// Judged on `test` when it is non-empty (fitted on the objective's training set), else on the
// training set itself.
RandomStudy random_layout_study(const Objective& objective, int sensors, int draws,
                                std::uint64_t seed, const MountConstraints& constraints,
                                std::span<const io::HeightField> test = {});

}  // namespace silosense::optimize
