// Speed of the surface stage per frame: bed + height field, and height field + TIN
// volume, at 5k, 20k and 50k particles on a jittered FCC bed (radius 1 cm, default spacing).
#include <benchmark/benchmark.h>

#include <cmath>

#include "../../tests/surface/synthetic_beds.h"
#include "silosense/surface/frame_volume.h"

namespace {

using namespace silosense;

// A bed of `n` particles in a silo sized so that it stands about 1.2 diameters of silo high.
io::Frame bed_of(std::size_t n, double& wall) {
  wall = 0.3 * std::cbrt(static_cast<double>(n) / 50000.0);
  io::Frame f = surface::test::fcc_bed(wall, 0.01, 8.0 * wall, 0.3, 0.3, 11);
  f.id.resize(n);
  f.position.resize(n);
  f.radius.resize(n);
  f.velocity.resize(n);
  f.angular_velocity.resize(n);
  return f;
}

void HeightField(benchmark::State& state) {
  double wall = 0.0;
  const io::Frame f = bed_of(static_cast<std::size_t>(state.range(0)), wall);
  for (auto _ : state) {
    const surface::ParticleBed bed(f, surface::test::silo(wall, 10.0));
    benchmark::DoNotOptimize(surface::make_height_field(bed));
  }
}

void HeightFieldAndTin(benchmark::State& state) {
  double wall = 0.0;
  const io::Frame f = bed_of(static_cast<std::size_t>(state.range(0)), wall);
  for (auto _ : state) {
    const surface::ParticleBed bed(f, surface::test::silo(wall, 10.0));
    const io::HeightField h = surface::make_height_field(bed);
    benchmark::DoNotOptimize(
        surface::tin_volume(h, [&bed](double x, double y) { return bed.height_at(x, y); }));
  }
}

void WholeFrame(benchmark::State& state) {
  double wall = 0.0;
  const io::Frame f = bed_of(static_cast<std::size_t>(state.range(0)), wall);
  for (auto _ : state)
    benchmark::DoNotOptimize(surface::analyse_frame(f, surface::test::silo(wall, 10.0)));
}

BENCHMARK(HeightField)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(HeightFieldAndTin)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);
BENCHMARK(WholeFrame)->Arg(5000)->Arg(20000)->Arg(50000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
