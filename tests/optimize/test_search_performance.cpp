// Issue 6, "Performance": the search for k = 1..4 over 200 snapshots finishes in under 30 s on
// 2 cores. Synthetic side-discharge craters at 20 gate angles x 10 fill levels, 101x101 grids.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "silosense/optimize/search.h"
#include "synthetic_fields.h"

namespace silosense::optimize {
namespace {

TEST(SearchPerformance, FourCountsOverTwoHundredSnapshotsUnderThirtySeconds) {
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
  EXPECT_LT(s, 30.0);
  ASSERT_EQ(front.size(), 4u);
  for (std::size_t i = 1; i < front.size(); ++i) EXPECT_TRUE(front[i].feasible);
}

}  // namespace
}  // namespace silosense::optimize
