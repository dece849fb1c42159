// A small settled bed through LIGGGHTS and back (docs/scale-out.md, "LIGGGHTS"): simulate
// settles 1,500 grains, export liggghts writes the discharge, LIGGGHTS runs it on 2 MPI
// processes, import --scenario reads the dumps back, and volume and evaluate run on the result
// as on our own runs. Our engine runs the same export (silo_discharge_system: the same grains,
// spins, walls and time step, no contact history in either code).
//
// Reference and tolerance: the discharged mass after 0.5 s of both codes agrees within 5 %.
// The flow is chaotic: the two codes sum contact forces in different orders (and LIGGGHTS'
// order changes with its domain decomposition), so after a few thousand steps the grains'
// paths differ while the physics (contact law, pair parameters, time step, gate, gravity) is
// the same. The discharged mass is a sum over hundreds of grains leaving through the gate, whose
// realisations differ by a few per cent (bench/vs_liggghts measured 1.5 % on 3,000 grains, and
// LIGGGHTS' 1- and 2-process runs of one bed 6 % apart over 0.9 s); a law or parameter out of
// step (series against single stiffness, damping per type pair off by the mass, a closed gate)
// moves it by far more than 5 %.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "cli_run.h"
#include "silosense/dem/engine.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/scenario/liggghts_export.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::test {
namespace {

constexpr const char* kBed = R"(name = "lig_roundtrip"
[run]
time_step_s = "auto"
[material.grain]
density = 820.0
kn = 1.0e5
ks = 1.0e5
friction = 0.5
damping_normal = 0.3
damping_shear = 0.3
[material.wall]
density = 7850.0
kn = 1.0e8
ks = 1.0e8
friction = 0.4
damping_normal = 0.3
damping_shear = 0.3
[silo]
diameter = 0.36
height = 0.5
wall_material = "wall"
[[gate]]
name = "centre"
size_x = 0.16
size_y = 0.16
[fill]
material = "grain"
particles = 1500
height = 0.25
radius_min = 0.010
radius_max = 0.015
porosity = 0.45
seed = 5
[settle]
kinetic_energy_per_particle = 1e-7
max_time_s = 1.0
[discharge]
max_time_s = 0.01
snapshot_every_s = 0.1
)";

bool on_path(const char* program) {
  return std::system(fmt::format("command -v {} >/dev/null 2>&1", program).c_str()) == 0;
}

TEST(LiggghtsRoundTrip, DischargedMassMatchesOurEngine) {
  if (!on_path("liggghts")) GTEST_SKIP() << "liggghts is not installed (apt-get install liggghts)";
  if (!on_path("mpirun")) GTEST_SKIP() << "mpirun is not installed (apt-get install openmpi-bin)";
  const std::string toml = temp_path("bed.toml"), run = temp_path("bed.h5");
  const std::string dir = temp_path("lig"), imported = temp_path("lig.h5");
  std::filesystem::remove_all(dir);
  write_text(toml, kBed);
  auto r = run_command(kSilosense, fmt::format("simulate {} -o {} -q", quoted(toml), quoted(run)));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_command(kSilosense,
                  fmt::format("export liggghts {} --from {} --frame 0 --time-s 0.5 -o {}",
                              quoted(toml), quoted(run), quoted(dir)));
  ASSERT_EQ(r.code, 0) << r.err;
  const double dt = [&] {
    const auto at = r.out.find("--timestep-s ");
    return std::stod(r.out.substr(at + 13));
  }();

  // LIGGGHTS on 2 processes (root in a CI container needs Open MPI's consent).
  r = run_command(
      "/bin/sh",
      fmt::format("-c {}", quoted(fmt::format("cd {} && OMPI_ALLOW_RUN_AS_ROOT=1 "
                                              "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                                              "OMPI_MCA_mpi_yield_when_idle=1 mpirun "
                                              "--oversubscribe -np 2 liggghts -in in.silo "
                                              "-log none",
                                              quoted(dir)))));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  r = run_command(kSilosense, fmt::format("import {}/dump/silo.*.dump --scenario {} "
                                          "--timestep-s {:.12g} -o {} -q",
                                          quoted(dir), quoted(toml), dt, quoted(imported)));
  ASSERT_EQ(r.code, 0) << r.err;

  const io::SnapshotReader lig(imported);
  ASSERT_EQ(lig.frame_count(), 6u);  // t = 0, 0.1, ..., 0.5 s (to the step)
  ASSERT_TRUE(lig.info().silo.has_value());
  ASSERT_EQ(lig.info().silo->gates.size(), 1u);
  const io::Frame last = lig.frame(lig.frame_count() - 1);
  EXPECT_NEAR(last.time_s, 0.5, 1e-3);
  const double lig_out = last.discharged_mass_kg;

  // Our engine on the same export.
  const auto s = scenario::parse_silo_scenario(read_text(toml), toml);
  const io::Frame bed = io::SnapshotReader(run).frame(0);
  auto spec = scenario::silo_discharge_system(s, bed, dt);
  spec.run.threads = 2;
  dem::Engine e(spec);
  e.set_hole_open(e.wall("floor"), "centre", true);
  const double m0 = e.total_mass_kg();
  e.remove_below_at_rebuilds(scenario::silo_exit_z(s));
  e.advance(last.time_s);  // to the last dumped step
  e.remove_particles_below(scenario::silo_exit_z(s));
  const double ours = m0 - e.total_mass_kg();
  fmt::print("discharged after {:.4f} s: LIGGGHTS {:.4f} kg, silosense {:.4f} kg of {:.4f} kg\n",
             last.time_s, lig_out, ours, m0);
  ASSERT_GT(ours, 0.05 * m0) << "too little flowed to compare";
  EXPECT_NEAR(lig_out, ours, 0.05 * ours)
      << "LIGGGHTS " << lig_out << " kg, silosense " << ours << " kg of " << m0 << " kg";

  // The imported run goes down the chain as our own runs do.
  const std::string surfaces = temp_path("lig.surfaces.h5");
  r = run_command(kSilosense, fmt::format("volume {} -o {}", quoted(imported), quoted(surfaces)));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_command(kSilosense,
                  fmt::format("evaluate {} --layout center --layout 1/6D", quoted(surfaces)));
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace silosense::test
