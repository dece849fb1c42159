// Height field speed (a 50,000-particle frame at the default spacing in under 0.1 s on
// one core): builds the bed index and the ray-cast height field of an FCC bed, best of N runs,
// and prints the figure beside the target. A figure, not a pass/fail test.
//   build/bench/surface/height_field_bench [particles=50000] [repeats=5]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "silosense/surface/height_grid.h"
#include "silosense/surface/particle_bed.h"
#include "synthetic_beds.h"

int main(int argc, char** argv) {
  namespace surface = silosense::surface;
  const std::size_t n = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 50000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  const double wall = 0.3;
  auto frame = surface::test::fcc_bed(wall, 0.01, 1.2, 0.3, 0.3, 11);
  if (frame.size() < n) {
    std::fprintf(stderr, "the synthetic bed holds %zu particles, fewer than %zu\n", frame.size(),
                 n);
    return 2;
  }
  frame.position.resize(n);
  frame.radius.resize(n);
  frame.id.resize(n);
  frame.velocity.resize(n);
  frame.angular_velocity.resize(n);
  double best = 1e300;
  std::size_t cells = 0;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const surface::ParticleBed bed(frame, surface::test::silo(wall));
    const auto field = surface::make_height_field(bed);
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    cells = field.nx * field.ny;
  }
  std::printf(
      "height field: %zu particles, %zu grid cells, best of %d: %.4f s (target < 0.1 s on "
      "one core)\n",
      n, cells, repeats, best);
  return 0;
}
