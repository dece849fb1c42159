// dem_throughput [PARTICLES] [STEPS] [SETTLE_THREADS] [SETTLE_S]: builds a bed of PARTICLES (default 20,000) polydisperse
// grains (r 9-11 mm, corn-like linear contact as in the thesis' model 3, kn = 4.5e5 N/m) in a
// closed box, lets it fall and settle, then times STEPS dynamic steps (local damping off)
// on 1 and 2 threads and prints particle-steps per second.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>

#include "silosense/dem/engine.h"

using namespace silosense::dem;

namespace {

SystemSpec bed(int count) {
  SystemSpec spec;
  Material corn;
  corn.name = "corn";
  corn.density = 820.0;
  corn.kn = corn.ks = 4.5e5;
  corn.friction = 0.3;
  corn.damping_normal = corn.damping_shear = 0.3;
  Material wall = corn;
  wall.name = "wall";
  wall.kn = 1e8;
  wall.ks = 0.5e8;
  wall.friction = 0.2;
  spec.materials = {corn, wall};
  const double a = 0.0222;  // lattice spacing > 2 r_max
  const int side = static_cast<int>(std::ceil(std::sqrt(count / 40.0)));  // about 40 layers
  const double width = side * a;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> radius(0.009, 0.011), jitter(-0.0005, 0.0005);
  for (int k = 0; static_cast<int>(spec.particles.size()) < count; ++k) {
    for (int j = 0; j < side && static_cast<int>(spec.particles.size()) < count; ++j) {
      for (int i = 0; i < side && static_cast<int>(spec.particles.size()) < count; ++i) {
        ParticleSpec p;
        p.position = Vec3((i + 0.5) * a + jitter(rng), (j + 0.5) * a + jitter(rng), (k + 0.5) * a);
        p.radius = radius(rng);
        p.material = "corn";
        spec.particles.push_back(p);
      }
    }
  }
  auto plane = [&](Vec3 point, Vec3 normal) {
    spec.walls.push_back({"", PlaneWall{point, normal}, "wall", std::nullopt});
  };
  plane(Vec3::Zero(), Vec3::UnitX());
  plane(Vec3(width, 0, 0), -Vec3::UnitX());
  plane(Vec3::Zero(), Vec3::UnitY());
  plane(Vec3(0, width, 0), -Vec3::UnitY());
  plane(Vec3::Zero(), Vec3::UnitZ());
  spec.run.threads = 1;
  return spec;
}

double rate(Engine& e, int threads, int steps) {
  e.set_threads(threads);
  const std::size_t rebuilds = e.neighbor_rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  for (int k = 0; k < steps; ++k) e.step();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // CPU time of all threads: on a shared machine wall time also counts other people's jobs.
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double work = static_cast<double>(e.particle_count()) * steps;
  const double r = work / s;
  std::printf("threads %d: %d steps of %zu particles in %.2f s wall, %.2f s CPU: %.3g "
              "particle-steps/s wall, %.3g per CPU-second (%zu list rebuilds, %zu contacts)\n",
              threads, steps, e.particle_count(), s, cpu, r, work / cpu,
              e.neighbor_rebuilds() - rebuilds, e.contact_count());
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
  const int settle_threads = argc > 3 ? std::atoi(argv[3]) : 2;
  const double settle_s = argc > 4 ? std::atof(argv[4]) : 0.3;
  SystemSpec spec = bed(count);
  Engine e(spec);
  std::printf("bed: %zu particles, dt = %.3g s (critical %.3g s)\n", e.particle_count(),
              e.time_step_s(), e.critical_time_step_s());
  const auto t0 = std::chrono::steady_clock::now();
  e.set_threads(settle_threads);
  // Fall and pack under viscous damping, then quiet the bed with PFC local damping.
  while (e.time_s() < settle_s) e.step();
  e.set_local_damping(0.7);
  while (e.time_s() < settle_s + 0.1) e.step();
  std::printf("settled %.2f + 0.1 s in %.1f s wall: mechanical ratio %.2e, max overlap %.3g r\n",
              settle_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              e.mechanical_ratio(), e.max_overlap_ratio());
  // Throughput of the dynamic phase: viscous damping only, as during discharge.
  e.set_local_damping(0.0);
  const double r1 = rate(e, 1, steps);
  const double r2 = rate(e, 2, steps);
  std::printf("speed-up 2 threads / 1 thread: %.2f\n", r2 / r1);
  return 0;
}
