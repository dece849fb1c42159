#include "silosense/optimize/random_study.h"

#include <algorithm>
#include <cmath>

#include "silosense/optimize/heuristics.h"

namespace silosense::optimize {

double nearest_rank_quantile(std::span<const double> ascending, double q) {
  if (ascending.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(ascending.size())));
  return ascending[std::min(ascending.size() - 1, rank == 0 ? 0 : rank - 1)];
}

RandomStudy random_layout_study(const Objective& objective, int sensors, int draws,
                                std::uint64_t seed, const MountConstraints& constraints,
                                std::span<const io::HeightField> test) {
  RandomStudy study;
  study.sensors = sensors;
  for (const Layout& l :
       random_layouts(objective.silo_radius_m(), sensors, draws, seed, constraints)) {
    study.values.push_back(test.empty() ? objective.evaluate(l).value
                                        : objective.evaluate_on(l, test).value);
  }
  std::sort(study.values.begin(), study.values.end());
  study.p5 = nearest_rank_quantile(study.values, 0.05);
  study.median = nearest_rank_quantile(study.values, 0.5);
  study.p95 = nearest_rank_quantile(study.values, 0.95);
  return study;
}

}  // namespace silosense::optimize
