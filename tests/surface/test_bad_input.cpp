// Bad frames and geometry are input errors (exit 2) whose message names the problem and the fix.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "silosense/io/errors.h"
#include "silosense/surface/frame_volume.h"
#include "synthetic_beds.h"

namespace silosense::surface {
namespace {

using ::testing::HasSubstr;

std::string input_error(const io::Frame& frame, const io::SiloGeometry& silo) {
  try {
    ParticleBed bed(frame, silo);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

io::Frame two_particles() {
  io::Frame f;
  test::add_particle(f, 0.0, 0.0, 0.05, 0.05);
  test::add_particle(f, 0.2, 0.0, 0.05, 0.05);
  return f;
}

// An emptied silo is no bad input: its surface is the floor and its volume 0.
TEST(BadInput, EmptyFrameIsAnEmptySilo) {
  EXPECT_EQ(input_error(io::Frame{}, test::silo(1.0)), "(no InputError)");
}

TEST(BadInput, NonFinitePosition) {
  io::Frame f = two_particles();
  f.position[1][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(input_error(f, test::silo(1.0)), HasSubstr("particle 1 has a non-finite position"));
}

TEST(BadInput, ZeroRadius) {
  io::Frame f = two_particles();
  f.radius[0] = 0.0;
  EXPECT_THAT(input_error(f, test::silo(1.0)), HasSubstr("particle 0 has radius 0"));
}

TEST(BadInput, ParticlesOutsideTheSilo) {
  io::Frame f = two_particles();
  test::add_particle(f, 1.5, 0.0, 0.3, 0.05);
  const std::string m = input_error(f, test::silo(1.0));
  EXPECT_THAT(m, HasSubstr("1 particles lie outside the wall"));
  EXPECT_THAT(m, HasSubstr("check the silo radius and its units"));
}

TEST(BadInput, OutsideParticlesCanBeIgnored) {
  io::Frame f = two_particles();
  test::add_particle(f, 1.5, 0.0, 0.3, 0.05);
  BedOptions o;
  o.reject_outside = false;
  const ParticleBed bed(f, test::silo(1.0), o);
  EXPECT_EQ(bed.stats().outside_wall, 1u);
  EXPECT_EQ(bed.size(), 2u);
}

TEST(BadInput, MissingSiloGeometry) {
  io::RunInfo info;  // no /silo
  try {
    analyse_frame(two_particles(), info);
    FAIL() << "no InputError";
  } catch (const io::InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no silo geometry"));
  }
  EXPECT_THAT(input_error(two_particles(), test::silo(0.0)), HasSubstr("positive finite radius"));
}

TEST(BadInput, AllProblemsAreReportedTogether) {
  io::Frame f = two_particles();
  f.radius[0] = -1.0;
  f.position[1][0] = std::numeric_limits<double>::infinity();
  try {
    ParticleBed bed(f, test::silo(1.0));
    FAIL() << "no InputError";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.problems().size(), 2u);
  }
}

TEST(BedRules, BelowFloorAndInFlightParticlesAreNotSurface) {
  // A particle below the floor (leaving through a gate) and a fast particle touching nothing
  // high above the bed are ignored; a fast particle resting on the bed is kept.
  io::Frame f = two_particles();
  test::add_particle(f, 0.5, 0.0, -0.2, 0.05);
  test::add_particle(f, -0.4, 0.0, 1.5, 0.05);
  f.velocity.back() = {0.0, 0.0, -3.0};
  test::add_particle(f, 0.0, 0.0, 0.15, 0.05);  // on top of particle 0
  f.velocity.back() = {1.0, 0.0, 0.0};
  const ParticleBed bed(f, test::silo(1.0));
  EXPECT_EQ(bed.stats().below_floor, 1u);
  EXPECT_EQ(bed.stats().in_flight, 1u);
  EXPECT_EQ(bed.size(), 3u);
  EXPECT_DOUBLE_EQ(bed.height_at(-0.4, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(bed.height_at(0.0, 0.0), 0.2);
}

TEST(BedRules, EmptiedSiloHasZeroVolume) {
  // Every particle below the floor (the silo has discharged): a valid frame, volume 0.
  io::Frame f;
  test::add_particle(f, 0.0, 0.0, -0.5, 0.05);
  const FrameSurface s = analyse_frame(f, test::silo(1.0));
  EXPECT_EQ(s.volume.bed.used, 0u);
  EXPECT_DOUBLE_EQ(s.volume.tin_volume_m3, 0.0);
  EXPECT_DOUBLE_EQ(s.volume.particle_volume_m3, 0.0);
  EXPECT_DOUBLE_EQ(s.volume.heights.max_m, 0.0);
}

TEST(BedRules, FloorOffsetIsRemoved) {
  // Heights are above the floor whatever floor_z_m is.
  io::Frame f;
  test::add_particle(f, 0.0, 0.0, 3.05, 0.05);
  const ParticleBed bed(f, test::silo(1.0, 2.0, 3.0));
  EXPECT_NEAR(bed.height_at(0.0, 0.0), 0.1, 1e-12);
}

}  // namespace
}  // namespace silosense::surface
