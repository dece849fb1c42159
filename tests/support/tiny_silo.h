#pragma once
// A 500-grain silo scenario (0.3 m, centre gate) that fills, settles and discharges in about 3 s:
// the shared input of CLI tests that need a real run.
namespace silosense::test {

inline constexpr const char* kTinySilo = R"(name = "tiny_silo"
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
diameter = 0.3
height = 0.3
wall_material = "wall"
[[gate]]
name = "centre"
size_x = 0.12
size_y = 0.12
[fill]
material = "grain"
particles = 500
height = 0.18
radius_min = 0.010
radius_max = 0.015
porosity = 0.45
seed = 3
[settle]
kinetic_energy_per_particle = 1e-7
max_time_s = 1.0
[discharge]
max_time_s = 3.0
stop_mass_fraction = 0.6
jam_time_s = 0.5
)";

}  // namespace silosense::test
