// The search rediscovers what is known analytically, and never loses to the heuristics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silosense/optimize/field_transform.h"
#include "silosense/optimize/heuristics.h"
#include "silosense/optimize/search.h"
#include "synthetic_fields.h"

namespace silosense::optimize {
namespace {

using testing::bilinear_sampler;
using testing::kRadius;
using testing::make_field;
constexpr double kPi = std::numbers::pi;

double angle_gap(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 2 * kPi);
  return std::min(d, 2 * kPi - d);
}

std::vector<io::HeightField> side_discharge_set() {
  std::vector<io::HeightField> out;
  for (double h0 : {0.35, 0.6}) {
    for (double phi : {0.0, 0.9, 2.1, 3.3, 4.4, 5.5}) {
      out.push_back(make_field(testing::side_crater(h0, 0.6, phi), "side", 100, kRadius, false));
    }
  }
  return out;
}

// Reference: "Why 1/6 D" - on cone-up and cone-down surfaces the one sensor with zero error
// over all slopes is at r = 2R/3. The search must find r/R = 2/3 within 0.01, error < 0.1 %.
TEST(SearchVerification, RediscoversOneSixthDOnCones) {
  const Objective obj(testing::cone_set(200), bilinear_sampler(), {});
  SearchOptions o;
  o.start_from_heuristics = false;  // no hint: the rule must come from the search
  const SearchSummary s = search_layout(obj, 1, o);
  ASSERT_TRUE(s.feasible);
  EXPECT_NEAR(s.best.sensors[0].r_over_radius(kRadius), 2.0 / 3.0, 0.01) << s.brief_report();
  EXPECT_LT(s.value, 1e-3) << s.brief_report();
}

// Reference: for tilted planes at several azimuths the mean of a pair is exact iff the pair is
// symmetric about the axis (same r, opposite azimuths); error < 0.1 %.
TEST(SearchVerification, FindsASymmetricPairOnTiltedPlanes) {
  std::vector<io::HeightField> planes;
  for (double az : {0.0, 0.7, 1.9, 3.0, 4.2})
    planes.push_back(make_field(testing::tilted_plane(0.5, 0.3, az), "p", 160));
  const Objective obj(planes, bilinear_sampler(), {});
  SearchOptions o;
  o.start_from_heuristics = false;
  o.constraints.min_spacing_m = 0.2;
  const SearchSummary s = search_layout(obj, 2, o);
  ASSERT_TRUE(s.feasible);
  EXPECT_LT(s.value, 1e-3) << s.brief_report();
  const auto& a = s.best.sensors[0];
  const auto& b = s.best.sensors[1];
  EXPECT_NEAR(a.r_m, b.r_m, 0.02 * kRadius) << s.brief_report();
  EXPECT_NEAR(angle_gap(a.theta_rad, b.theta_rad), kPi, 0.03) << s.brief_report();
}

// Reference: the 1/6 D pair's own max error on the set; the optimised pair must be below it.
TEST(SearchVerification, BeatsTheOneSixthDPairOnSideDischarge) {
  const Objective obj(side_discharge_set(), bilinear_sampler(), {});
  const double pair = obj.evaluate(one_sixth_d_pair(kRadius)).value;
  SearchOptions o;
  const SearchSummary s = search_layout(obj, 2, o);
  EXPECT_TRUE(s.feasible);
  EXPECT_LT(s.value, pair) << s.brief_report() << " vs 1/6D pair " << pair;
}

// Pareto front k = 1..3 never worse than the k-sensor 1/6 D ring (a start of the local phase),
// and identical for one seed (CRS2 is stochastic).
TEST(SearchVerification, ParetoBeatsOneSixthDAndIsDeterministic) {
  std::vector<io::HeightField> set = side_discharge_set();
  for (const auto& c : testing::cone_set(100)) set.push_back(c);
  const Objective obj(set, bilinear_sampler(), {});
  SearchOptions o;
  o.global = GlobalAlgorithm::kCrs2;
  o.max_sensors = 3;
  o.seed = 11;
  const auto front = search_pareto(obj, o);
  const auto again = search_pareto(obj, o);
  ASSERT_EQ(front.size(), 3u);
  for (std::size_t i = 0; i < front.size(); ++i) {
    const int k = front[i].sensors;
    const double ring = obj.evaluate(ring_layout(kRadius, k, 2.0 / 3.0)).value;
    EXPECT_LE(front[i].value, ring + 1e-12) << front[i].brief_report();
    EXPECT_EQ(front[i].value, again[i].value);
    for (int j = 0; j < k; ++j) {
      EXPECT_EQ(front[i].best.sensors[j].r_m, again[i].best.sensors[j].r_m);
    }
  }
}

// A forbidden zone over the 1/6 D ring and a clearance: the result is feasible, outside them.
TEST(SearchVerification, ConstraintsHoldAtTheOptimum) {
  const Objective obj(testing::cone_set(100), bilinear_sampler(), {});
  SearchOptions o;
  o.constraints.wall_clearance_m = 0.1;
  o.constraints.forbidden.push_back({2.0 * kRadius / 3.0, 0.0, 0.15});
  const SearchSummary s = search_layout(obj, 1, o);
  EXPECT_TRUE(s.feasible) << s.brief_report();
  const auto& p = s.best.sensors[0];
  EXPECT_GE(std::hypot(p.x_m() - 2.0 * kRadius / 3.0, p.y_m()), 0.15 - 1e-9);
  EXPECT_NEAR(p.r_over_radius(kRadius), 2.0 / 3.0, 0.01) << s.brief_report();  // still on the ring
}

// Rotational symmetry: six gate angles of one side discharge; searching sensor 0 in the first
// 60 degrees loses nothing (within 1e-3 of the free search), an axisymmetric set (cones) with
// sensor 0 fixed still finds 1/6 D, and the callback can stop the search.
TEST(SearchVerification, SymmetryOptionAndCallback) {
  std::vector<io::HeightField> one{
      make_field(testing::side_crater(0.5, 0.6, 0.0), "side", 100, kRadius, false)};
  const Objective obj(at_gate_angles(one, even_angles(6)), bilinear_sampler(), {});
  SearchOptions o;
  const double free_value = search_layout(obj, 2, o).value;
  o.rotational_symmetry = 6;
  const SearchSummary sym = search_layout(obj, 2, o);
  EXPECT_LT(sym.value, free_value + 1e-3) << sym.brief_report();
  EXPECT_LT(sym.best.sensors[0].theta_rad, kPi / 3.0);
  SearchOptions axi;
  axi.rotational_symmetry = 0;
  const Objective cones(testing::cone_set(100), bilinear_sampler(), {});
  const SearchSummary c = search_layout(cones, 1, axi);
  EXPECT_EQ(c.best.sensors[0].theta_rad, 0.0);
  EXPECT_NEAR(c.best.sensors[0].r_over_radius(kRadius), 2.0 / 3.0, 0.01);
  int calls = 0;
  o.callback = [&calls](const SearchProgress&) { return ++calls < 3; };
  const SearchSummary stopped = search_layout(obj, 2, o);
  EXPECT_EQ(stopped.termination, "stopped by callback");
  EXPECT_LE(stopped.evaluations, 400);
}

}  // namespace
}  // namespace silosense::optimize
