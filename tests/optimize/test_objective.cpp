// Error statistics, objective bookkeeping, train/test and gate-angle rotation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silosense/optimize/field_transform.h"
#include "silosense/optimize/heuristics.h"
#include "silosense/optimize/objective.h"
#include "silosense/optimize/random_study.h"
#include "synthetic_fields.h"

namespace silosense::optimize {
namespace {

using testing::bilinear_sampler;
using testing::kRadius;
using testing::make_field;

TEST(ErrorStats, KnownValues) {
  const std::vector<double> e{0.01, -0.02, 0.03, -0.04};
  const ErrorStats s = error_stats(e, {});
  EXPECT_EQ(s.count, 4u);
  EXPECT_NEAR(s.mean_abs, 0.025, 1e-15);
  EXPECT_NEAR(s.rms, std::sqrt((1 + 4 + 9 + 16) / 4.0) * 0.01, 1e-15);
  EXPECT_NEAR(s.max_abs, 0.04, 1e-15);
  EXPECT_NEAR(s.p95, 0.04, 1e-15);
  EXPECT_NEAR(s.bias, -0.005, 1e-15);
}

TEST(ErrorStats, WeightsAndZeroWeightExcludes) {
  const std::vector<double> e{0.01, 0.5};
  const std::vector<double> w{1.0, 0.0};
  const ErrorStats s = error_stats(e, w);
  EXPECT_EQ(s.count, 1u);
  EXPECT_NEAR(s.max_abs, 0.01, 1e-15);
}

TEST(ErrorStats, P95OfAHundred) {
  std::vector<double> e;
  for (int i = 1; i <= 100; ++i) e.push_back(i * 0.001);
  EXPECT_NEAR(error_stats(e, {}).p95, 0.095, 1e-15);
}

TEST(Aggregate, NamesRoundTripAndUnknownIsInputError) {
  for (const char* n : {"mean", "rms", "max", "p95"})
    EXPECT_EQ(aggregate_name(parse_aggregate(n)), n);
  EXPECT_THROW(parse_aggregate("median"), io::InputError);
}

TEST(Objective, EmptySetAndMismatchedRadiiAreInputErrors) {
  EXPECT_THROW(Objective({}, bilinear_sampler(), {}), io::InputError);
  std::vector<io::HeightField> two{make_field(testing::cone(0.5, 0.1), "a", 40),
                                   make_field(testing::cone(0.5, 0.1), "b", 40, 0.9)};
  try {
    Objective o(two, bilinear_sampler(), {});
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("silo radius"), std::string::npos);
  }
}

TEST(Objective, CapacityAndBothScales) {
  std::vector<io::HeightField> set{make_field([](double, double) { return 0.5; }, "flat", 40)};
  ObjectiveOptions o;
  o.capacity_height_m = 1.0;
  o.estimator.kind = EstimatorKind::kConeFit;  // repose slope on k = 1 off 2R/3: biased
  const Objective obj(set, bilinear_sampler(), o);
  EXPECT_NEAR(obj.capacity_m3(), std::numbers::pi * kRadius * kRadius, 1e-12);
  const Evaluation ev = obj.evaluate(center_point(kRadius));
  ASSERT_EQ(ev.snapshots.size(), 1u);
  const SnapshotError& s = ev.snapshots[0];
  EXPECT_NEAR(s.relative_to_capacity, s.relative_to_current * 0.5, 1e-12);
  EXPECT_NEAR(ev.value, std::abs(s.relative_to_current), 1e-15);
}

TEST(Objective, HeldOutSetUsesTrainingFit) {
  std::vector<io::HeightField> train, test;
  for (double h : {0.2, 0.4, 0.6})
    train.push_back(make_field([h](double, double) { return h; }, "t", 40));
  test.push_back(make_field([](double, double) { return 0.5; }, "held-out", 40));
  ObjectiveOptions o;
  o.estimator.kind = EstimatorKind::kLearnedLinear;
  const Objective obj(train, bilinear_sampler(), o);
  const Evaluation ev = obj.evaluate_on(one_sixth_d_single(kRadius), test);
  ASSERT_EQ(ev.snapshots.size(), 1u);
  EXPECT_LT(std::abs(ev.snapshots[0].relative_to_current), 1e-6);
}

TEST(GateAngles, RotatingATiltedPlaneTurnsItsAzimuth) {
  const io::HeightField f = make_field(testing::tilted_plane(0.5, 0.2, 0.0), "tilt", 160);
  const io::HeightField g = rotated_about_axis(f, std::numbers::pi / 2);
  const io::HeightField want =
      make_field(testing::tilted_plane(0.5, 0.2, std::numbers::pi / 2), "w", 160);
  EXPECT_EQ(g.reference_volume_m3, f.reference_volume_m3);
  for (double x : {-0.5, 0.0, 0.3}) {
    for (double y : {-0.4, 0.1, 0.6}) {
      if (std::hypot(x, y) > 0.75) continue;
      EXPECT_NEAR(testing::bilinear(g, x, y), testing::bilinear(want, x, y), 1e-9);
    }
  }
  EXPECT_EQ(at_gate_angles(std::vector<io::HeightField>{f}, even_angles(4)).size(), 4u);
}

// The search's fast path must give exactly what evaluate() reports, for every aggregate and
// scale, with weights and a near-empty snapshot (left out of the current-relative statistics).
TEST(Objective, FastValueEqualsEvaluate) {
  std::vector<io::HeightField> set = testing::cone_set(40);
  set.push_back(make_field([](double, double) { return 1e-5; }, "empty", 40));
  for (Aggregate a : {Aggregate::kMeanAbs, Aggregate::kRms, Aggregate::kMaxAbs, Aggregate::kP95}) {
    for (ErrorScale sc : {ErrorScale::kCurrentVolume, ErrorScale::kCapacity}) {
      ObjectiveOptions o;
      o.aggregate = a;
      o.scale = sc;
      o.weights.assign(set.size(), 1.0);
      o.weights[2] = 3.0;
      o.weights[3] = 0.0;
      const Objective obj(set, bilinear_sampler(), o);
      for (const Layout& l : random_layouts(kRadius, 2, 20, 4)) {
        EXPECT_DOUBLE_EQ(obj.value(l), obj.evaluate(l).value) << aggregate_name(a);
      }
    }
  }
}

// On cones the 1/6 D point is exact, so it beats every random draw's P5; the study is seeded.
TEST(RandomStudy, DistributionIsOrderedSeededAndAboveOneSixthD) {
  const Objective obj(testing::cone_set(60), bilinear_sampler(), {});
  const RandomStudy a = random_layout_study(obj, 1, 300, 9, {});
  const RandomStudy b = random_layout_study(obj, 1, 300, 9, {});
  ASSERT_EQ(a.values.size(), 300u);
  EXPECT_EQ(a.values, b.values);
  EXPECT_LE(a.p5, a.median);
  EXPECT_LE(a.median, a.p95);
  EXPECT_LT(obj.evaluate(one_sixth_d_single(kRadius)).value, a.p5);
  const std::vector<double> v{1, 2, 3, 4};
  EXPECT_EQ(nearest_rank_quantile(v, 0.5), 2.0);
  EXPECT_EQ(nearest_rank_quantile(v, 0.95), 4.0);
}

}  // namespace
}  // namespace silosense::optimize
