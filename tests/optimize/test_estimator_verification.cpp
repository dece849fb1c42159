// Estimators against analytic surfaces. References and tolerances are stated per test.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "silosense/io/silo_shape.h"
#include "silosense/optimize/estimator.h"
#include "silosense/optimize/heuristics.h"
#include "silosense/optimize/objective.h"
#include "silosense/optimize/pod_basis.h"
#include "silosense/optimize/sensor_sampler.h"
#include "synthetic_fields.h"

namespace silosense::optimize {
namespace {

using testing::bilinear_sampler;
using testing::kRadius;
using testing::make_field;

constexpr EstimatorKind kAll[] = {EstimatorKind::kMeanHeight,    EstimatorKind::kAreaWeighted,
                                  EstimatorKind::kTin,           EstimatorKind::kConeFit,
                                  EstimatorKind::kLearnedLinear, EstimatorKind::kPod};

Layout scattered(int k) {
  Layout l = random_layouts(kRadius, k, 1, 100 + static_cast<unsigned>(k)).front();
  l.name = "scattered";
  return l;
}

// Reference: a flat bed at h has volume pi R^2 h exactly; every estimator must return it to
// 1e-9 relative (learned ones trained on flat beds of other heights).
TEST(EstimatorVerification, FlatSurfaceIsExactForEveryEstimator) {
  std::vector<io::HeightField> train;
  for (double h : {0.2, 0.35, 0.5, 0.8}) {
    train.push_back(make_field([h](double, double) { return h; }, "flat", 40));
    train.back().reference_volume_m3 = std::numbers::pi * kRadius * kRadius * h;
  }
  io::HeightField test = make_field([](double, double) { return 0.61; }, "flat-test", 40);
  test.reference_volume_m3 = std::numbers::pi * kRadius * kRadius * 0.61;
  for (EstimatorKind kind : kAll) {
    for (int k : {1, 2, 3, 5, 18}) {
      ObjectiveOptions o;
      o.estimator.kind = kind;
      o.estimator.repose_angle_deg =
          0.0;  // a repose slope on k = 1 assumes a cone, not a level bed
      const Objective obj(train, bilinear_sampler(), o);
      const Layout l = k == 18 ? thesis_eighteen_point(kRadius) : scattered(k);
      const Evaluation ev = obj.evaluate_on(l, std::vector<io::HeightField>{test});
      EXPECT_LT(std::abs(ev.snapshots[0].relative_to_current), 1e-9)
          << estimator_name(kind) << " k=" << k;
    }
  }
}

// Reference: over a conical hopper (half-angle 30 deg, outlet radius R/4, centric or
// eccentric) a flat bed at h above the transition holds io::volume_below_m3(h) = pi R^2 h less
// the solid bottom the cone walls fill (io::bottom_solid_volume_m3): every estimator returns it
// to 1e-9 relative, the learned ones from their training, the geometric ones by subtracting
// the solid bottom (without it the mean height would be over by the solid bottom); and the
// objective's capacity is io::volume_below_m3 of the highest bed.
TEST(EstimatorVerification, FlatSurfaceOverAHopperIsExactForEveryEstimator) {
  for (const double outlet_x : {0.0, 0.3 * kRadius}) {
    io::SiloGeometry silo;
    silo.radius_m = kRadius;
    silo.height_m = 4.0 * kRadius;
    silo.hopper = io::Hopper{30.0, 0.25 * kRadius, outlet_x, 0.0};
    const double depth = io::hopper_depth_m(silo);
    const double solid = io::bottom_solid_volume_m3(silo);
    ASSERT_GT(solid, 0.0);
    std::vector<io::HeightField> train;
    for (double h : {1.2, 1.6, 2.0, 2.6}) {
      train.push_back(make_field([h, depth](double, double) { return h * depth; }, "flat", 40));
      train.back().reference_volume_m3 = io::volume_below_m3(silo, h * depth);
    }
    const double h_test = 1.8 * depth;
    io::HeightField test = make_field([h_test](double, double) { return h_test; }, "test", 40);
    test.reference_volume_m3 = io::volume_below_m3(silo, h_test);
    EXPECT_NEAR(test.reference_volume_m3, std::numbers::pi * kRadius * kRadius * h_test - solid,
                1e-12);
    for (EstimatorKind kind : kAll) {
      for (int k : {1, 3, 18}) {
        ObjectiveOptions o;
        o.estimator.kind = kind;
        o.estimator.repose_angle_deg = 0.0;
        o.estimator.bottom_solid_m3 = solid;
        const Objective obj(train, bilinear_sampler(), o);
        // The capacity up to the highest training bed (2.6 hopper depths) is what it holds.
        EXPECT_NEAR(obj.capacity_m3() / io::volume_below_m3(silo, 2.6 * depth), 1.0, 1e-12);
        const Layout l = k == 18 ? thesis_eighteen_point(kRadius) : scattered(k);
        const Evaluation ev = obj.evaluate_on(l, std::vector<io::HeightField>{test});
        EXPECT_LT(std::abs(ev.snapshots[0].relative_to_current), 1e-9)
            << estimator_name(kind) << " k=" << k << " outlet x " << outlet_x;
      }
    }
  }
}

// Reference: a level bed at h below a hopper's transition holds io::volume_below_m3(h), the
// frustum under h. Where no grain lies a sensor reads the cone's wall, so the surface it reads is
// max(h, the bottom's height) and a geometric estimate, the readings integrated over the disc
// less the solid bottom, is a quadrature of that surface's volume: the Voronoi estimate of a
// scattered layout converges to the frustum as sensors are added, within 3 % of it at 400
// sensors (the kink where the level meets the cone is what is left), and an empty hopper, read
// at its wall everywhere, gives nearly nothing (within 1 % of the hopper's volume). Few sensors
// are not exact: one at the axis (the mean height) counts the cone's annulus as level and misses
// by more than a third (here it goes negative), which the optimizer sees in any such snapshot it
// is given.
TEST(EstimatorVerification, LevelBelowAHopperTransitionIsAQuadratureOfTheConeReadings) {
  io::SiloGeometry silo;
  silo.radius_m = kRadius;
  silo.height_m = 4.0 * kRadius;
  silo.hopper = io::Hopper{30.0, 0.25 * kRadius, 0.0, 0.0};
  const double depth = io::hopper_depth_m(silo);
  const double solid = io::bottom_solid_volume_m3(silo);
  const double hopper = io::volume_below_m3(silo, depth);
  auto read_surface = [&silo](double h) {
    return [&silo, h](double x, double y) { return std::max(h, io::bottom_height_at(silo, x, y)); };
  };
  auto estimate = [&](double h, EstimatorKind kind, const Layout& l) {
    io::HeightField f = make_field(read_surface(h), "level", 400);
    f.reference_volume_m3 = io::volume_below_m3(silo, h);
    ObjectiveOptions o;
    o.estimator.kind = kind;
    o.estimator.repose_angle_deg = 0.0;
    o.estimator.bottom_solid_m3 = solid;
    const std::vector<io::HeightField> fields{f};
    const Objective obj(fields, bilinear_sampler(), o);
    return obj.evaluate_on(l, fields).snapshots[0].estimate_m3;
  };
  const double h = 0.5 * depth, truth = io::volume_below_m3(silo, h);
  double last_error = 1e300;
  for (int k : {25, 100, 400}) {
    const double e = std::abs(estimate(h, EstimatorKind::kAreaWeighted, scattered(k)) - truth);
    std::printf("level at half the hopper depth, voronoi k = %d: %.2f %% of the frustum\n", k,
                100.0 * e / truth);
    EXPECT_LT(e, last_error) << "k = " << k;
    last_error = e;
  }
  EXPECT_LT(last_error / truth, 0.03);
  EXPECT_LT(std::abs(estimate(0.0, EstimatorKind::kAreaWeighted, scattered(400))) / hopper, 0.01);
  const double one = estimate(h, EstimatorKind::kMeanHeight, center_point(kRadius));
  std::printf("one sensor at the axis: %.3f against %.3f m3\n", one, truth);
  EXPECT_GT(std::abs(one - truth) / truth, 1.0 / 3.0);
}

// Reference: thesis_parameters.md "Why 1/6 D": for h = h0 + s r the disk mean is h(2R/3), so
// the mean of any ring of sensors at r = 2R/3 is exact. Truth: polar quadrature of the analytic
// cone; readings: bilinear on a 201-node grid. Tolerance 1e-3 relative.
TEST(EstimatorVerification, OneSixthDRingMeanIsTheAreaMeanOnCones) {
  const std::vector<io::HeightField> cones = testing::cone_set(200);
  ObjectiveOptions o;  // mean height
  const Objective obj(cones, bilinear_sampler(), o);
  for (const Layout& l : {one_sixth_d_single(kRadius), one_sixth_d_pair(kRadius),
                          thesis_three_point(kRadius), ring_layout(kRadius, 5, 2.0 / 3.0, 0.3)}) {
    const Evaluation ev = obj.evaluate(l);
    EXPECT_LT(ev.current.max_abs, 1e-3) << l.name;
  }
  // ... and it is not exact elsewhere: the centre misses by s R / 3 / mean height.
  EXPECT_GT(obj.evaluate(center_point(kRadius)).current.max_abs, 0.1);
}

// Reference: the cone fit is exact on cones once two radii are read (least squares through
// two exact points), and with k = 1 when the repose slope equals the cone's. Tolerance 1e-3.
TEST(EstimatorVerification, ConeFitIsExactOnCones) {
  const std::vector<io::HeightField> cones = testing::cone_set(200);
  ObjectiveOptions o;
  o.estimator.kind = EstimatorKind::kConeFit;
  const Objective obj(cones, bilinear_sampler(), o);
  Layout two = center_point(kRadius);
  two.sensors.push_back({0.5, 1.0});
  EXPECT_LT(obj.evaluate(two).current.max_abs, 1e-3);

  std::vector<io::HeightField> one{
      make_field(testing::cone(0.3, std::tan(25.0 * std::numbers::pi / 180.0)), "funnel")};
  const Objective obj1(one, bilinear_sampler(), o);
  EXPECT_LT(obj1.evaluate(center_point(kRadius)).current.max_abs, 1e-3);
}

// Reference: volumes set to an exact linear law of the readings, V = 0.7 + 1.5 h1 - 0.4 h2 +
// 0.9 h3; plain least squares (ridge 0) must recover it to 1e-9 on held-out data.
TEST(EstimatorVerification, LearnedRecoversAKnownLinearLaw) {
  const Layout l = thesis_three_point(kRadius);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.1, 0.9);
  auto law = [](const std::vector<double>& h) {
    return 0.7 + 1.5 * h[0] - 0.4 * h[1] + 0.9 * h[2];
  };
  auto make = [&](int n) {
    std::vector<io::HeightField> out;
    for (int i = 0; i < n; ++i) {
      const double a = u(rng), b = u(rng) - 0.5, c = u(rng) - 0.5;
      io::HeightField f = make_field(
          [=](double x, double y) { return a + 0.3 * b * x + 0.3 * c * y + 0.2 * b * c * x * y; },
          "rand", 40, kRadius, false);
      std::vector<double> h;
      for (const SensorPosition& s : l.sensors) h.push_back(testing::bilinear(f, s.x_m(), s.y_m()));
      f.reference_volume_m3 = law(h);
      out.push_back(f);
    }
    return out;
  };
  ObjectiveOptions o;
  o.estimator.kind = EstimatorKind::kLearnedLinear;
  o.estimator.ridge_lambda = 0.0;
  const Objective obj(make(20), bilinear_sampler(), o);
  const Evaluation ev = obj.evaluate_on(l, make(10));
  EXPECT_LT(ev.current.max_abs, 1e-9);
  EXPECT_NEAR(ev.estimator.offset_m3, 0.7, 1e-9);
  EXPECT_NEAR(ev.estimator.weights_m2(0), 1.5, 1e-9);
  EXPECT_NEAR(ev.estimator.weights_m2(1), -0.4, 1e-9);
  EXPECT_NEAR(ev.estimator.weights_m2(2), 0.9, 1e-9);
}

// Reference: cones h0 + s r span two modes about their mean; two sensors at distinct radii fix
// both amplitudes, so POD reconstructs held-out cones. Tolerance 2e-3 (grid truth vs analytic).
TEST(EstimatorVerification, PodReconstructsHeldOutCones) {
  std::vector<io::HeightField> train = testing::cone_set(100);
  std::vector<io::HeightField> test{make_field(testing::cone(0.55, 0.3), "c1", 100),
                                    make_field(testing::cone(0.6, -0.1), "c2", 100)};
  ObjectiveOptions o;
  o.estimator.kind = EstimatorKind::kPod;
  o.estimator.pod_modes = 2;
  const Objective obj(train, bilinear_sampler(), o);
  Layout l = center_point(kRadius);
  l.sensors.push_back({0.6, 2.0});
  EXPECT_LT(obj.evaluate_on(l, test).current.max_abs, 2e-3);
  EXPECT_EQ(PodBasis::build(train, 5).modes(), 2);
}

// Reference: the area-weighted and TIN estimators integrate a tilted plane exactly when the
// sensors are symmetric about the axis (cells symmetric, the odd part cancels): 1e-9. The TIN is
// within 1e-3 only: its Delaunay of cocircular rings is not point-symmetric and its wall points
// carry the nearest reading, not the plane. On cones both are within 3 % with 18 points.
TEST(EstimatorVerification, VoronoiAndTinOnPlanesAndCones) {
  std::vector<io::HeightField> planes;
  for (double az : {0.0, 1.0, 2.5})
    planes.push_back(make_field(testing::tilted_plane(0.5, 0.3, az), "p", 200));
  for (EstimatorKind kind : {EstimatorKind::kAreaWeighted, EstimatorKind::kTin}) {
    ObjectiveOptions o;
    o.estimator.kind = kind;
    const Objective obj(planes, bilinear_sampler(), o);
    const double tol = kind == EstimatorKind::kTin ? 1e-3 : 1e-9;
    EXPECT_LT(obj.evaluate(thesis_eighteen_point(kRadius)).current.max_abs, tol)
        << estimator_name(kind);
    const Objective cones(testing::cone_set(200), bilinear_sampler(), o);
    EXPECT_LT(cones.evaluate(thesis_eighteen_point(kRadius)).current.max_abs, 0.03)
        << estimator_name(kind);
  }
}

// Reference: DESIGN.md "Grain-scale roughness" - a sensor bias b shifts the mean-height estimate
// by b / mean height; an estimator with an intercept removes it. surface/'s laser with a 1 cm
// bias at 1/6 D over cones: mean height is off by about 1 cm / 0.5 m = 2 %, learned is exact
// to 1e-3 (the cone law V = pi R^2 h(2R/3) is linear in the biased reading).
TEST(EstimatorVerification, InterceptRemovesSensorBias) {
  surface::SensorSpec laser;
  laser.noise.bias_m = 0.01;
  const HeightSampler biased = make_sensor_sampler(laser);
  const std::vector<io::HeightField> cones = testing::cone_set(200);
  ObjectiveOptions capacity;
  capacity.capacity_height_m = 1.0;  // relative to capacity the bias is b / H = 1 % exactly
  const Objective mean(cones, biased, capacity);
  const Evaluation m = mean.evaluate(one_sixth_d_single(kRadius));
  EXPECT_GT(m.current.bias, 0.01);
  EXPECT_NEAR(m.capacity.bias, 0.01, 1e-4);
  EXPECT_LT(m.capacity.scatter, 1e-4);  // a bias, not scatter
  ObjectiveOptions o;
  o.estimator.kind = EstimatorKind::kLearnedLinear;
  const Objective learned(cones, biased, o);
  EXPECT_LT(learned.evaluate(one_sixth_d_single(kRadius)).current.max_abs, 1e-3);
}

}  // namespace
}  // namespace silosense::optimize
