// Angle of repose of a free heap and of a bed inside the wall (surface/heap_angle.h) on synthetic
// beds made in code.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "silosense/io/errors.h"
#include "silosense/surface/heap_angle.h"
#include "synthetic_beds.h"

namespace io = silosense::io;
namespace surface = silosense::surface;
using surface::test::add_particle;

namespace {

// FCC stacking (as fcc_bed) cut by the cone z < peak - tan(theta) |(x, y) - axis|: a heap on a
// bare floor, its axis off the silo's.
io::Frame cone_heap(double theta_deg, double r, double peak, double ax, double ay, double jitter) {
  io::Frame f;
  const double s = std::tan(theta_deg * std::numbers::pi / 180.0);
  const double base = peak / s;
  const int n = static_cast<int>(base / (2.0 * r)) + 2;
  std::uint32_t state = 12345;
  auto u = [&] {  // small LCG: the test needs no statistical quality, only fixed numbers
    state = state * 1664525u + 1013904223u;
    return static_cast<double>(state >> 8) / static_cast<double>(1u << 24) * 2.0 - 1.0;
  };
  for (int layer = 0;; ++layer) {
    const double z = r + layer * std::sqrt(2.0) * r;
    if (z > peak) break;
    const double shift = (layer % 2) * r;
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const double x = ax + 2.0 * r * i + shift + jitter * r * u();
        const double y = ay + 2.0 * r * j + shift + jitter * r * u();
        if (z >= peak - s * std::hypot(x - ax, y - ay)) continue;
        add_particle(f, x, y, z, r);
      }
  }
  return f;
}

}  // namespace

// Reference: the cone's angle theta. Tolerance 1 degree: the fitted surface is the envelope of
// the grain tops, which follows the cone to within a grain radius; a bias of r over a flank
// several diameters long is well under a degree.
TEST(HeapAngle, ConeOfGrainsGivesItsAngle) {
  for (double theta : {20.0, 25.0, 32.0}) {
    for (double jitter : {0.0, 0.3}) {
      const auto f = cone_heap(theta, 0.02, 0.35, 0.10, -0.05, jitter);
      const auto a = surface::measure_heap_angle(f, surface::test::silo(1.2));
      EXPECT_NEAR(a.angle_deg, theta, 1.0) << "jitter " << jitter;
      EXPECT_NEAR(a.axis[0], 0.10, 0.02);
      EXPECT_NEAR(a.axis[1], -0.05, 0.02);
      EXPECT_NEAR(a.mean_diameter_m, 0.04, 1e-12);
      EXPECT_GT(a.points, 500u);
      EXPECT_GT(a.angle_se_deg, 0.0);
      EXPECT_LT(a.angle_se_deg, 1.0);
      // The toe lies near the cone's base radius, peak / tan(theta).
      EXPECT_NEAR(a.toe_m, 0.35 / std::tan(theta * std::numbers::pi / 180.0), 0.1);
    }
  }
}

TEST(HeapAngle, FlatBedOrEmptyFrameIsAnInputError) {
  const auto flat = surface::test::fcc_bed(0.5, 0.02, 0.2);
  EXPECT_THROW(surface::measure_heap_angle(flat, surface::test::silo(0.5)), io::InputError);
  io::Frame below;
  add_particle(below, 0.0, 0.0, -0.1, 0.02);  // falling out through a gate
  try {
    surface::measure_heap_angle(below, surface::test::silo(0.5));
    FAIL() << "no heap";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no grain above the floor"), std::string::npos)
        << e.what();
  }
}

// A bed filling a silo of radius R = 0.5 m, its top on a cone of slope tan(theta) through 0.4 m
// at r = 0.25 m: cone-up (a pluviated fill) and the crater of a centre discharge. Columns of
// grains stacked straight up leave gaps to the floor between them, which the in-silo fit leaves
// out. Reference: theta; tolerance 1 degree (the column tops step by up to a diameter).
TEST(HeapAngle, InSiloConeOrCraterOfGrainsGivesItsAngle) {
  for (double theta_deg : {20.0, 30.0, 38.0}) {
    for (double sign : {-1.0, 1.0}) {
      io::Frame f;
      const double R = 0.5, r = 0.01, s = std::tan(theta_deg * std::numbers::pi / 180.0);
      for (double x = -R; x <= R; x += 2 * r)
        for (double y = -R; y <= R; y += 2 * r) {
          const double rho = std::hypot(x, y);
          if (rho > R - r) continue;
          const double top = 0.4 + sign * s * (rho - 0.25);
          for (double z = r; z <= top - r; z += 2 * r) add_particle(f, x, y, z, r);
        }
      surface::HeapAngleOptions options;
      options.in_silo = true;
      const auto a = surface::measure_heap_angle(f, surface::test::silo(R), options);
      EXPECT_NEAR(a.angle_deg, theta_deg, 1.0) << "slope sign " << sign;
      EXPECT_DOUBLE_EQ(a.flank_in_m, 0.05);
      EXPECT_DOUBLE_EQ(a.flank_out_m, 0.45);
      EXPECT_EQ(a.axis[0], 0.0);
      EXPECT_EQ(a.axis[1], 0.0);
    }
  }
}

TEST(HeapAngle, InSiloNeedsGrainsAcrossTheBand) {
  surface::HeapAngleOptions options;
  options.in_silo = true;
  io::Frame centre;  // a few grains at the axis, none between 0.1 R and 0.9 R
  add_particle(centre, 0.0, 0.0, 0.02, 0.02);
  add_particle(centre, 0.04, 0.0, 0.02, 0.02);
  try {
    surface::measure_heap_angle(centre, surface::test::silo(0.5), options);
    FAIL() << "no bed in the band";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no bed surface to fit"), std::string::npos) << e.what();
  }
  options.radius_low = 0.9;
  options.radius_high = 0.1;
  const auto flat = surface::test::fcc_bed(0.5, 0.02, 0.2);
  try {
    surface::measure_heap_angle(flat, surface::test::silo(0.5), options);
    FAIL() << "inverted band";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("radius_low = 0.9"), std::string::npos) << e.what();
  }
  // A level bed in the silo measures 0 degrees.
  options.radius_low = 0.1;
  options.radius_high = 0.9;
  EXPECT_NEAR(surface::measure_heap_angle(flat, surface::test::silo(0.5), options).angle_deg, 0.0,
              0.5);
}
