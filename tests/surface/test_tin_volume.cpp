// Verification of the TIN reference volume on analytic surfaces. Reference: the exact integral
// over the disc (given beside each case). Tolerance: 0.05 %, at a grid spacing of
// R / 100, the spacing of a 2 cm grain silo of radius 1 m at spacing_fraction 0.5.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "silosense/surface/tin_volume.h"

namespace silosense::surface {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 1.0;
constexpr double kSpacing = kR / 100.0;
constexpr double kTolerance = 5e-4;

double relative_error(const HeightFunction& h, double exact, double spacing = kSpacing) {
  const io::HeightField f = sample_height_field(kR, spacing, h);
  const DiskIntegral v = tin_volume(f, h);
  EXPECT_NEAR(v.area_m2, kPi * kR * kR, 1e-10) << "the TIN plus wall segments must tile the disc";
  const double err = std::abs(v.volume_m3 - exact) / exact;
  std::printf("[ measured ] spacing %.4g m: TIN %.9g m3, exact %.9g m3, relative error %.2e\n",
              spacing, v.volume_m3, exact, err);
  return err;
}

TEST(TinVolume, FlatBedIsExact) {
  // V = H pi R^2.
  EXPECT_LT(relative_error([](double, double) { return 0.7; }, 0.7 * kPi), 1e-12);
}

TEST(TinVolume, TiltedPlaneIsExact) {
  // h = a + b x + c y: the linear terms integrate to zero over the disc, V = a pi R^2.
  const auto h = [](double x, double y) { return 1.0 + 0.3 * x - 0.2 * y; };
  EXPECT_LT(relative_error(h, kPi), 1e-12);
}

TEST(TinVolume, ConeUp) {
  // Heap: h = hw + s (R - r); V = pi R^2 hw + s pi R^3 / 3.
  const double hw = 0.5, s = std::tan(30.0 * kPi / 180.0);
  const auto h = [=](double x, double y) { return hw + s * (kR - std::hypot(x, y)); };
  EXPECT_LT(relative_error(h, kPi * hw + s * kPi / 3.0), kTolerance);
}

TEST(TinVolume, ConeDown) {
  // Funnel of centre discharge: h = hc + s r; V = pi R^2 hc + 2 s pi R^3 / 3.
  const double hc = 0.2, s = std::tan(35.0 * kPi / 180.0);
  const auto h = [=](double x, double y) { return hc + s * std::hypot(x, y); };
  EXPECT_LT(relative_error(h, kPi * hc + 2.0 * s * kPi / 3.0), kTolerance);
}

double crater(double x, double y, double cx, double cy, double rc, double depth, double level) {
  const double d = std::hypot(x - cx, y - cy);
  return level - depth * std::max(0.0, 1.0 - d / rc);
}

TEST(TinVolume, OffCentreCrater) {
  // Side discharge: a conical crater of radius rc and depth d centred at (0.45, -0.2) in a flat
  // bed of level H; V = H pi R^2 - d pi rc^2 / 3.
  const double level = 1.0, depth = 0.4, rc = 0.4;
  const auto h = [=](double x, double y) { return crater(x, y, 0.45, -0.2, rc, depth, level); };
  EXPECT_LT(relative_error(h, level * kPi - depth * kPi * rc * rc / 3.0), kTolerance);
}

TEST(TinVolume, FlatAnnulusWithCentralInvertedCone) {
  // Flat at H for r >= rc, inverted cone of depth d inside; V = H pi R^2 - d pi rc^2 / 3.
  const double level = 0.8, depth = 0.6, rc = 0.5;
  const auto h = [=](double x, double y) { return crater(x, y, 0.0, 0.0, rc, depth, level); };
  EXPECT_LT(relative_error(h, level * kPi - depth * kPi * rc * rc / 3.0), kTolerance);
}

TEST(TinVolume, CraterCutByTheWall) {
  // A crater whose rim crosses the wall: reference by the polar integral of the same function
  // with 4000 x 4000 midpoint cells (its own error is below 1e-6 relative).
  const auto h = [](double x, double y) { return crater(x, y, 0.8, 0.0, 0.5, 0.5, 1.0); };
  double exact = 0.0;
  const int n = 4000;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const double r = kR * (b + 0.5) / n, t = 2.0 * kPi * (a + 0.5) / n;
      exact += h(r * std::cos(t), r * std::sin(t)) * r;
    }
  }
  exact *= (kR / n) * (2.0 * kPi / n);
  EXPECT_LT(relative_error(h, exact), kTolerance);
}

TEST(TinVolume, SmoothDomeConvergesAtSecondOrder) {
  // h = H + k (R^2 - r^2); V = pi R^2 H + k pi R^4 / 2. Halving the spacing divides the error
  // by about four.
  const double level = 0.5, k = 0.4;
  const auto h = [=](double x, double y) { return level + k * (kR * kR - x * x - y * y); };
  const double exact = kPi * level + k * kPi / 2.0;
  const double coarse = relative_error(h, exact, 0.04), fine = relative_error(h, exact, 0.02);
  EXPECT_LT(fine, kTolerance);
  EXPECT_GT(coarse / fine, 3.0);
}

}  // namespace
}  // namespace silosense::surface
