// Sensor models against hand-computed readings, on height fields and on exact spheres.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "silosense/surface/height_grid.h"
#include "silosense/surface/particle_bed.h"
#include "silosense/surface/sensors.h"
#include "synthetic_beds.h"

namespace silosense::surface {
namespace {

constexpr double kPi = std::numbers::pi;

SensorSpec sensor(SensorType type, double x, double y) {
  SensorSpec s;
  s.type = type;
  s.x_m = x;
  s.y_m = y;
  s.mount_height_m = 2.0;
  s.beam_half_angle_rad = 10.0 * kPi / 180.0;
  s.footprint_radius_m = 0.1;
  return s;
}

TEST(Sensors, LaserOnFlatFieldReadsTheBedHeight) {
  const io::HeightField f = sample_height_field(1.0, 0.01, [](double, double) { return 0.5; });
  const Reading r = read_sensor(sensor(SensorType::kLaser, 0.333, -0.2), f);
  ASSERT_TRUE(r.valid);
  EXPECT_DOUBLE_EQ(r.level_m, 0.5);
}

TEST(Sensors, LaserOnSpheresIsTheExactRayHit) {
  // One sphere of radius 0.05 resting on the floor at the origin: the ray at x = 0.03 meets it at
  // z = 0.05 + sqrt(0.05^2 - 0.03^2) = 0.09; beyond the sphere it reads the floor.
  io::Frame frame;
  test::add_particle(frame, 0.0, 0.0, 0.05, 0.05);
  const ParticleBed bed(frame, test::silo(1.0));
  EXPECT_NEAR(read_sensor(sensor(SensorType::kLaser, 0.03, 0.0), bed).level_m, 0.09, 1e-12);
  EXPECT_DOUBLE_EQ(read_sensor(sensor(SensorType::kLaser, 0.3, 0.0), bed).level_m, 0.0);
  EXPECT_FALSE(read_sensor(sensor(SensorType::kLaser, 1.2, 0.0), bed).valid);  // outside the wall
}

TEST(Sensors, PlumbBobReadsTheHighestPointOfItsFootprint) {
  // Heap h = 1 - 0.5 r on a grid of 0.01: a disc of radius 0.1005 centred at r = 0.3 reads the
  // node nearest the axis, at r = 0.2: 0.9.
  const io::HeightField f = sample_height_field(
      1.0, 0.01, [](double x, double y) { return 1.0 - 0.5 * std::hypot(x, y); });
  SensorSpec s = sensor(SensorType::kPlumbBob, 0.3, 0.0);
  s.footprint_radius_m = 0.1005;
  const Reading r = read_sensor(s, f);
  EXPECT_NEAR(r.level_m, 0.9, 1e-12);
  EXPECT_NEAR(r.echo_x_m, 0.2, 1e-12);
}

TEST(Sensors, PlumbBobOnSpheres) {
  // A sphere (radius 0.05, centre height 0.3) 0.12 from the disc centre: the disc of radius 0.1
  // touches it at 0.02 from its centre: 0.3 + sqrt(0.05^2 - 0.02^2).
  io::Frame frame;
  test::add_particle(frame, 0.12, 0.0, 0.3, 0.05);
  test::add_particle(frame, -0.05, 0.0, 0.05, 0.05);
  const ParticleBed bed(frame, test::silo(1.0));
  const Reading r = read_sensor(sensor(SensorType::kPlumbBob, 0.0, 0.0), bed);
  EXPECT_NEAR(r.level_m, 0.3 + std::sqrt(0.05 * 0.05 - 0.02 * 0.02), 1e-12);
  EXPECT_NEAR(r.echo_x_m, 0.1, 1e-12);
}

// Highest envelope point over disc ∩ wall by sampling the region on a fine polar grid.
double sampled_max_in_disc(const ParticleBed& bed, double cx, double cy, double rd, double wall) {
  double best = -1.0;
  for (int a = 0; a < 720; ++a)
    for (int b = 0; b <= 400; ++b) {
      const double rho = rd * b / 400.0, t = 2.0 * kPi * a / 720.0;
      const double x = cx + rho * std::cos(t), y = cy + rho * std::sin(t);
      if (std::hypot(x, y) <= wall) best = std::max(best, bed.height_at(x, y));
    }
  return best;
}

TEST(Sensors, PlumbBobFootprintStraddlingTheWallIsClipped) {
  // Reference: the maximum over the clipped footprint sampled on a 720 x 400 polar grid; the
  // exact reading is at least the sampled one and within 2e-4 m of it.
  const double wall = 0.5;
  const io::Frame frame = test::fcc_bed(wall, 0.02, 0.2, 0.3, 0.3, 3);
  const ParticleBed bed(frame, test::silo(wall));
  for (double cx : {0.45, 0.5, 0.53}) {
    const Reading r = read_sensor(sensor(SensorType::kPlumbBob, cx, 0.1), bed);
    const double sampled = sampled_max_in_disc(bed, cx, 0.1, 0.1, wall);
    ASSERT_TRUE(r.valid);
    EXPECT_GE(r.level_m, sampled - 1e-12) << cx;
    EXPECT_LT(r.level_m - sampled, 2e-4) << cx;
    EXPECT_LE(std::hypot(r.echo_x_m, r.echo_y_m), wall * (1.0 + 1e-12));
  }
}

TEST(Sensors, RadarOnTiltedPlaneReadsTheNearestEcho) {
  // Plane h = 0.5 + 0.2 x, antenna at (0, 0, 2), half-angle 20 deg: the foot of the
  // perpendicular (11.3 deg off vertical) is inside the cone, at distance 1.5 / sqrt(1.04); the
  // radar reports 2 - 1.5 / sqrt(1.04) = 0.52913, the echo from x = 0.2 * 1.5 / 1.04 = 0.288.
  // Tolerance 1e-4 m on the level (grid of 0.005 m), half a spacing on the echo position.
  const io::HeightField f =
      sample_height_field(1.0, 0.005, [](double x, double) { return 0.5 + 0.2 * x; });
  SensorSpec s = sensor(SensorType::kRadar, 0.0, 0.0);
  s.beam_half_angle_rad = 20.0 * kPi / 180.0;
  const Reading r = read_sensor(s, f);
  EXPECT_NEAR(r.level_m, 2.0 - 1.5 / std::sqrt(1.04), 1e-4);
  EXPECT_NEAR(r.echo_x_m, 0.2 * 1.5 / 1.04, 0.0025);
  EXPECT_NEAR(r.echo_y_m, 0.0, 0.0025);
}

TEST(Sensors, RadarConeStraddlingTheWallIsClipped) {
  // Plane h = 0.5 + 0.5 x rising towards the wall at x = 1, antenna at (0.95, 0, 2), 30 deg: the
  // nearest plane point (x = 1.36) lies beyond the wall, so the echo comes from the wall's foot of
  // the plane at (1, 0, 1): the radar reads 2 - sqrt(0.05^2 + 1). Tolerance 1e-3 m (grid 0.005 m).
  const io::HeightField f =
      sample_height_field(1.0, 0.005, [](double x, double) { return 0.5 + 0.5 * x; });
  SensorSpec s = sensor(SensorType::kRadar, 0.95, 0.0);
  s.beam_half_angle_rad = 30.0 * kPi / 180.0;
  const Reading r = read_sensor(s, f);
  EXPECT_NEAR(r.level_m, 2.0 - std::sqrt(0.05 * 0.05 + 1.0), 1e-3);
  EXPECT_LE(std::hypot(r.echo_x_m, r.echo_y_m), 1.0);
  EXPECT_GT(r.echo_x_m, 0.98);
}

TEST(Sensors, RadarOnSpheresMatchesBruteForce) {
  // Reference: the nearest of 2,000 x 1,000 points on each sphere that lie inside the cone.
  io::Frame frame;
  test::add_particle(frame, 0.25, 0.05, 0.6, 0.08);  // centre outside the cone, rim inside
  test::add_particle(frame, -0.05, 0.0, 0.3, 0.05);  // inside the cone, farther
  const ParticleBed bed(frame, test::silo(1.0));
  SensorSpec s = sensor(SensorType::kRadar, 0.0, 0.0);
  s.beam_half_angle_rad = 6.0 * kPi / 180.0;
  const Reading r = read_sensor(s, bed);
  double best = 2.0;  // the floor, straight below
  for (std::size_t k = 0; k < frame.size(); ++k) {
    const auto& c = frame.position[k];
    for (int a = 0; a < 2000; ++a)
      for (int b = 0; b <= 1000; ++b) {
        const double phi = 2.0 * kPi * a / 2000.0, th = kPi * b / 1000.0;
        const double x = c[0] + frame.radius[k] * std::sin(th) * std::cos(phi);
        const double y = c[1] + frame.radius[k] * std::sin(th) * std::sin(phi);
        const double z = c[2] + frame.radius[k] * std::cos(th);
        const double d = std::sqrt(x * x + y * y + (2.0 - z) * (2.0 - z));
        if (std::hypot(x, y) <= (2.0 - z) * std::tan(s.beam_half_angle_rad))
          best = std::min(best, d);
      }
  }
  EXPECT_LE(2.0 - r.level_m, best + 1e-12);
  EXPECT_NEAR(2.0 - r.level_m, best, 1e-4);
}

TEST(Sensors, NoiseIsReproducibleBySeedAndHasTheGivenMoments) {
  const io::HeightField f = sample_height_field(1.0, 0.02, [](double, double) { return 0.5; });
  SensorSpec s = sensor(SensorType::kLaser, 0.1, 0.1);
  s.noise = {0.01, 0.002, 42};
  EXPECT_EQ(read_sensor(s, f, 7).level_m, read_sensor(s, f, 7).level_m);
  EXPECT_NE(read_sensor(s, f, 7).level_m, read_sensor(s, f, 8).level_m);
  SensorSpec other = s;
  other.noise.seed = 43;
  EXPECT_NE(read_sensor(s, f, 7).level_m, read_sensor(other, f, 7).level_m);
  // 20,000 draws: mean 0.5 + bias within 4 standard errors, sigma within 3 %.
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double e = read_sensor(s, f, static_cast<std::uint64_t>(k)).level_m - 0.5;
    sum += e;
    sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.002, 4.0 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(sd, 0.01, 3e-4);
  EXPECT_DOUBLE_EQ(read_sensor(s, f, 7).true_level_m, 0.5);
}

TEST(Sensors, ScannerOnFlatBedSeesTheBedEverywhere) {
  const io::HeightField f = sample_height_field(1.0, 0.01, [](double, double) { return 0.4; });
  ScannerSpec sc;
  sc.mount_height_m = 2.0;
  sc.max_polar_angle_rad = 0.5;
  const auto cloud = scan(sc, f);
  EXPECT_EQ(cloud.size(), 1u + 36u * 10u);
  for (const ScanPoint& p : cloud) EXPECT_NEAR(p.height_m, 0.4, 1e-6);
}

TEST(Sensors, ScannerOnSpheresHitsTheExactSurface) {
  // Rays on a lattice bed: every hit lies on the envelope (laser at the hit's x, y agrees).
  const double wall = 0.3;
  const ParticleBed bed(test::fcc_bed(wall, 0.01, 0.2, 0.2, 0.2, 5), test::silo(wall));
  ScannerSpec sc;
  sc.mount_height_m = 1.0;
  sc.max_polar_angle_rad = 0.25;
  const auto cloud = scan(sc, bed);
  EXPECT_GT(cloud.size(), 300u);
  for (const ScanPoint& p : cloud) {
    EXPECT_LE(std::hypot(p.x_m, p.y_m), wall);
    EXPECT_GE(bed.height_at(p.x_m, p.y_m), p.height_m - 1e-9);
  }
}

TEST(Sensors, UnknownTypeNamesTheValidOnes) {
  try {
    parse_sensor_type("sonar");
    FAIL() << "no InputError";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("laser, plumb-bob, radar"), std::string::npos);
  }
  EXPECT_EQ(parse_sensor_type("ultrasonic"), SensorType::kRadar);
}

TEST(Sensors, InvalidSpecIsAnInputError) {
  const io::HeightField f = sample_height_field(1.0, 0.02, [](double, double) { return 0.5; });
  SensorSpec s = sensor(SensorType::kRadar, 0.0, 0.0);
  s.mount_height_m = 0.0;
  EXPECT_THROW(read_sensor(s, f), io::InputError);
  s = sensor(SensorType::kPlumbBob, 0.0, 0.0);
  s.footprint_radius_m = -1.0;
  EXPECT_THROW(read_sensor(s, f), io::InputError);
  s = sensor(SensorType::kLaser, 0.0, 0.0);
  s.noise.sigma_m = -0.1;
  EXPECT_THROW(read_sensor(s, f), io::InputError);
}

}  // namespace
}  // namespace silosense::surface
