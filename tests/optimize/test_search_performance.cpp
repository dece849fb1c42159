// The search for k = 1..4 over 200 snapshots finishes in under 30 s on
// 2 cores. Synthetic side-discharge craters at 20 gate angles x 10 fill levels, 101x101 grids.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "silosense/optimize/heuristics.h"
#include "silosense/optimize/search.h"
#include "synthetic_fields.h"

namespace silosense::optimize {
namespace {

// The wall time is printed, not asserted (speed belongs in bench/, not in unit tests).
TEST(SearchPerformance, FourCountsOverTwoHundredSnapshotsGiveAFeasibleFront) {
  std::vector<io::HeightField> set;
  for (int level = 0; level < 10; ++level) {
    for (int g = 0; g < 20; ++g) {
      set.push_back(testing::make_field(
          testing::side_crater(0.3 + 0.05 * level, 0.6, 2 * std::numbers::pi * g / 20), "s", 100,
          testing::kRadius, false));
    }
  }
  const Objective obj(set, testing::bilinear_sampler(), {});
  SearchOptions o;
  const auto t0 = std::chrono::steady_clock::now();
  const auto front = search_pareto(obj, o);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& f : front) std::printf("%s\n", f.brief_report().c_str());
  std::printf("k = 1..4 over %zu snapshots: %.2f s\n", set.size(), s);
  ASSERT_EQ(front.size(), 4u);
  for (std::size_t i = 1; i < front.size(); ++i) EXPECT_TRUE(front[i].feasible);
}

}  // namespace
}  // namespace silosense::optimize

namespace silosense::optimize {
namespace {

// The global algorithms side by side (docs/optimize.md quotes this table): each with the BOBYQA
// polish, on 12 side-discharge snapshots plus 8 cones, k = 2 and 3. Every one must at least match
// the k-sensor 1/6 D ring, a start of its local phase.
TEST(SearchPerformance, GlobalAlgorithmsCompared) {
  std::vector<io::HeightField> set;
  for (double h0 : {0.35, 0.6}) {
    for (double phi : {0.0, 0.9, 2.1, 3.3, 4.4, 5.5}) {
      set.push_back(testing::make_field(testing::side_crater(h0, 0.6, phi), "side", 100,
                                        testing::kRadius, false));
    }
  }
  for (const auto& c : testing::cone_set(100)) set.push_back(c);
  const Objective obj(set, testing::bilinear_sampler(), {});
  for (int k : {2, 3}) {
    const double ring = obj.evaluate(ring_layout(testing::kRadius, k, 2.0 / 3.0)).value;
    std::printf("k=%d 1/6D ring: %.4f %%\n", k, 100 * ring);
    for (GlobalAlgorithm g :
         {GlobalAlgorithm::kDirectL, GlobalAlgorithm::kCrs2, GlobalAlgorithm::kIsres,
          GlobalAlgorithm::kMlsl, GlobalAlgorithm::kNone}) {
      SearchOptions o;
      o.global = g;
      const SearchSummary s = search_layout(obj, k, o);
      std::printf("k=%d %-8s + bobyqa: %.4f %%  %5d evaluations  %.3f s\n", k,
                  algorithm_name(g).c_str(), 100 * s.value, s.evaluations, s.wall_time_s);
      EXPECT_LE(s.value, ring + 1e-12) << algorithm_name(g);
    }
  }
}

}  // namespace
}  // namespace silosense::optimize
