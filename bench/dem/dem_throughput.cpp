// dem_throughput [PARTICLES] [STEPS] [SETTLE_THREADS] [SETTLE_S]: builds a bed of PARTICLES
// (default 20,000) polydisperse grains (r 9-11 mm, corn-like linear contact as in the thesis' model
// 3, kn = 4.5e5 N/m) in a closed box, lets it fall and settle, then times STEPS dynamic steps
// (local damping off) on 1 and 2 threads and prints particle-steps per second.
//
// dem_throughput --scaling [STEPS] [SETTLE_S] [ROUNDS] [ONLY_TILES]: one 5,000-grain bed (fall
// SETTLE_S = 0.15 s, then 0.1 s of local damping) tiled to 5,000, 20,000 and 80,000 grains, so the
// packing is the same; times the three on 1 thread in ROUNDS (3) interleaved rounds and prints the
// CPU time per particle-step of each, their best and the spread (target: 20 %). ONLY_TILES (1, 2 or
// 4) builds and times that tiling alone, for a profiler.
//
// dem_throughput --load [BUSY] [PARTICLES] [STEPS] [ROUNDS] [SETTLE_S]: settles a bed of
// PARTICLES (5,000) grains, starts BUSY (default: one per core this process may run on)
// single-threaded busy processes, and times STEPS (500) steps on 1 and 2 threads beside them and
// with them stopped, in ROUNDS (5) interleaved rounds; prints the best and the median of each
// and the ratios 2 threads / 1 thread and loaded / quiet. The busy processes end with the bench,
// on Ctrl-C too.
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "silosense/dem/engine.h"
#include "silosense/io/snapshot.h"

using namespace silosense::dem;

namespace {

// A floor and four side walls of an open square box `width` wide, its corner at the origin.
void set_box_walls(SystemSpec& spec, double width) {
  spec.walls.clear();
  auto plane = [&](Vec3 point, Vec3 normal) {
    spec.walls.push_back({"", PlaneWall{point, normal}, "wall", std::nullopt});
  };
  plane(Vec3::Zero(), Vec3::UnitX());
  plane(Vec3(width, 0, 0), -Vec3::UnitX());
  plane(Vec3::Zero(), Vec3::UnitY());
  plane(Vec3(0, width, 0), -Vec3::UnitY());
  plane(Vec3::Zero(), Vec3::UnitZ());
}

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
  set_box_walls(spec, width);
  spec.run.threads = 1;
  return spec;
}

struct Rate {
  double wall = 0.0;  // particle-steps per wall second
  double cpu = 0.0;   // particle-steps per CPU second (all threads)
};

Rate rate(Engine& e, int threads, int steps) {
  e.set_threads(threads);
  const std::size_t rebuilds = e.neighbor_rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  e.run_steps(steps);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // CPU time of all threads: on a shared machine wall time also counts other people's jobs.
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  const double work = static_cast<double>(e.particle_count()) * steps;
  const double r = work / s;
  std::printf(
      "threads %d: %d steps of %zu particles in %.2f s wall, %.2f s CPU: %.3g "
      "particle-steps/s wall, %.3g per CPU-second (%zu list rebuilds, %zu contacts)\n",
      threads, steps, e.particle_count(), s, cpu, r, work / cpu, e.neighbor_rebuilds() - rebuilds,
      e.contact_count());
  return {r, work / cpu};
}

Engine settled_bed(int count, int threads, double fall_s, double quiet_s) {
  Engine e(bed(count));
  e.set_threads(threads);
  // Fall and pack under viscous damping, then quiet the bed with PFC local damping.
  while (e.time_s() < fall_s) e.step();
  e.set_local_damping(0.7);
  while (e.time_s() < fall_s + quiet_s) e.step();
  e.set_local_damping(0.0);
  return e;
}

constexpr double kTileSettleS = 0.1;  // local damping on a tiled bed before it is timed

// Width of the square box that bed(count) fills.
double bed_width(int count) { return std::ceil(std::sqrt(count / 40.0)) * 0.0222; }

// One settled bed of 5,000 grains tiled n x n in a box n times wider: the same packing and
// contacts per grain at 5k, 20k and 80k, so only N changes.
Engine tiled_bed(const silosense::io::Frame& f, double width, int n) {
  SystemSpec spec = bed(1);
  spec.particles.clear();
  for (int tx = 0; tx < n; ++tx) {
    for (int ty = 0; ty < n; ++ty) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        ParticleSpec p;
        p.position =
            Vec3(f.position[i][0] + tx * width, f.position[i][1] + ty * width, f.position[i][2]);
        p.velocity = Vec3(f.velocity[i][0], f.velocity[i][1], f.velocity[i][2]);
        p.angular_velocity =
            Vec3(f.angular_velocity[i][0], f.angular_velocity[i][1], f.angular_velocity[i][2]);
        p.radius = f.radius[i];
        p.material = "corn";
        spec.particles.push_back(p);
      }
    }
  }
  set_box_walls(spec, n * width);
  Engine e(spec);
  // The seed's side walls are gone between tiles, and its pressed edge grains push apart:
  // without this the larger beds lost most of their contacts during the timed steps (1.2 ->
  // 0.34 per grain at 80,000), so they did less work per grain than the 5,000 one.
  e.set_threads(2);
  e.set_local_damping(0.7);
  e.advance(kTileSettleS);
  e.set_local_damping(0.0);
  return e;
}

double per_grain(const Engine& e) {
  return static_cast<double>(e.contact_count()) / static_cast<double>(e.particle_count());
}

// The three beds timed in `rounds` interleaved rounds (the order rotated each round), so a
// slow phase of the shared machine falls on every size alike rather than on whichever ran then.
// Other tenants only ever add time, so each size's best round is its estimate; the spread is
// taken between the bests and, for comparison, within each round. `only_tiles` > 0 builds and
// times that tiling alone (for a profiler).
int scaling(int steps, double settle_s, int rounds, int only_tiles) {
  const int seed_count = 5000;
  Engine seed = settled_bed(seed_count, 2, settle_s, 0.1);
  const silosense::io::Frame f = seed.frame();
  const double width = bed_width(seed_count);
  std::vector<int> tiles = {1, 2, 4};
  if (only_tiles > 0) tiles = {only_tiles};
  std::vector<Engine> beds;
  for (int n : tiles) {
    beds.push_back(tiled_bed(f, width, n));
    std::printf("bed of %zu (%dx%d tiles): %.2f contacts per grain after settling\n",
                beds.back().particle_count(), n, n, per_grain(beds.back()));
  }
  const std::size_t sizes = beds.size();
  std::vector<double> best(sizes, std::numeric_limits<double>::infinity());
  std::vector<double> round_spread;
  for (int r = 0; r < rounds; ++r) {
    std::vector<double> cost(sizes);
    for (std::size_t q = 0; q < sizes; ++q) {
      const std::size_t t = (q + static_cast<std::size_t>(r)) % sizes;
      cost[t] = 1e9 / rate(beds[t], 1, steps).cpu;
      best[t] = std::min(best[t], cost[t]);
    }
    std::printf("round %d: CPU ns per particle-step", r + 1);
    for (std::size_t t = 0; t < sizes; ++t) {
      std::printf(" %zuk %.0f", beds[t].particle_count() / 1000, cost[t]);
    }
    const auto [lo, hi] = std::minmax_element(cost.begin(), cost.end());
    round_spread.push_back(100.0 * (*hi / *lo - 1.0));
    if (sizes > 1) std::printf("; spread %.0f %%", round_spread.back());
    std::printf("\n");
  }
  for (std::size_t t = 0; t < sizes; ++t) {
    std::printf("bed of %zu: %.2f contacts per grain after the timed rounds\n",
                beds[t].particle_count(), per_grain(beds[t]));
  }
  std::printf("best of %d rounds: CPU ns per particle-step", rounds);
  for (std::size_t t = 0; t < sizes; ++t) {
    std::printf(" %zuk %.0f", beds[t].particle_count() / 1000, best[t]);
  }
  if (sizes > 1) {
    const auto [lo, hi] = std::minmax_element(best.begin(), best.end());
    const auto [rlo, rhi] = std::minmax_element(round_spread.begin(), round_spread.end());
    std::printf("; spread %.0f %% (target <= 20 %%; rounds %.0f-%.0f %%)",
                100.0 * (*hi / *lo - 1.0), *rlo, *rhi);
  }
  std::printf("\n");
  return 0;
}

// The busy processes of --load: stopped (SIGSTOP) for the quiet runs, killed at the end or on
// SIGINT / SIGTERM (and by the kernel should the bench die: PR_SET_PDEATHSIG).
std::vector<pid_t> g_busy;

void kill_busy() {
  for (pid_t p : g_busy) kill(p, SIGKILL);
  for (pid_t p : g_busy) waitpid(p, nullptr, 0);
  g_busy.clear();
}

void on_signal(int sig) {
  for (pid_t p : g_busy) kill(p, SIGKILL);  // async-signal-safe; the kernel reaps them on exit
  signal(sig, SIG_DFL);
  raise(sig);
}

void start_busy(int count) {
  const pid_t parent = getpid();
  for (int k = 0; k < count; ++k) {
    const pid_t p = fork();
    if (p < 0) throw std::runtime_error("fork failed: cannot start the busy processes");
    if (p == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(0);
      volatile unsigned long spin = 0;
      for (;;) spin = spin + 1;
    }
    g_busy.push_back(p);
  }
}

void signal_busy(int sig) {
  for (pid_t p : g_busy) kill(p, sig);
}

int usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
  return std::max(1, CPU_COUNT(&set));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// 1 and 2 threads, quiet and beside `busy` busy processes, in interleaved rounds: each round
// runs the four in an order rotated from the last, so a slow minute of a shared machine falls on
// each alike. Wall-clock rates, since a thread count's cost under load is the wall time.
int load(int busy, int count, int steps, int rounds, double settle_s) {
  Engine e = settled_bed(count, 2, settle_s, 0.1);
  std::printf("bed: %zu particles, %zu contacts; %d busy processes on %d cores, %d steps a run\n",
              e.particle_count(), e.contact_count(), busy, usable_cores(), steps);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  start_busy(busy);
  signal_busy(SIGSTOP);
  struct Case {
    const char* name;
    int threads;
    bool loaded;
    std::vector<double> rates;
  };
  std::vector<Case> cases = {{"quiet, 1 thread ", 1, false, {}},
                             {"quiet, 2 threads", 2, false, {}},
                             {"load,  1 thread ", 1, true, {}},
                             {"load,  2 threads", 2, true, {}}};
  for (int r = 0; r < rounds; ++r) {
    std::printf("round %d:", r + 1);
    for (std::size_t q = 0; q < cases.size(); ++q) {
      Case& c = cases[(q + static_cast<std::size_t>(r)) % cases.size()];
      signal_busy(c.loaded ? SIGCONT : SIGSTOP);
      if (c.loaded) usleep(20000);  // let the scheduler spread the busy processes
      e.set_threads(c.threads);
      const auto t0 = std::chrono::steady_clock::now();
      e.run_steps(steps);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      c.rates.push_back(static_cast<double>(e.particle_count()) * steps / s);
      std::printf("  %s %.3g", c.name, c.rates.back());
      std::fflush(stdout);
    }
    std::printf("  (load average %.1f)\n", [] {
      double avg[1] = {0.0};
      return getloadavg(avg, 1) == 1 ? avg[0] : 0.0;
    }());
  }
  kill_busy();
  std::printf("particle-steps/s over %d rounds, best and median:\n", rounds);
  for (const Case& c : cases) {
    std::printf("  %s  best %.3g  median %.3g\n", c.name,
                *std::max_element(c.rates.begin(), c.rates.end()), median(c.rates));
  }
  auto ratio = [&](std::size_t a, std::size_t b) {
    std::vector<double> per_round(cases[a].rates.size());
    for (std::size_t k = 0; k < per_round.size(); ++k)
      per_round[k] = cases[a].rates[k] / cases[b].rates[k];
    return median(per_round);
  };
  std::printf(
      "median of the rounds' ratios: 2 threads / 1 thread %.2f quiet, %.2f beside %d busy; "
      "loaded / quiet %.2f on 1 thread, %.2f on 2\n",
      ratio(1, 0), ratio(3, 2), busy, ratio(2, 0), ratio(3, 1));
  return 0;
}

constexpr const char* kUsage =
    "usage: dem_throughput [PARTICLES] [STEPS] [SETTLE_THREADS] [SETTLE_S]\n"
    "       dem_throughput --scaling [STEPS] [SETTLE_S] [ROUNDS] [ONLY_TILES: 1, 2 or 4]\n"
    "       dem_throughput --load [BUSY] [PARTICLES] [STEPS] [ROUNDS] [SETTLE_S]\n";

// argv[k] as a positive number, or `fallback` when absent; anything else is a usage error.
double positive_arg(int argc, char** argv, int k, double fallback, const char* what) {
  if (argc <= k) return fallback;
  char* end = nullptr;
  const double v = std::strtod(argv[k], &end);
  if (end == argv[k] || *end != '\0' || !(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string(what) + " must be a positive number, not \"" + argv[k] +
                                "\"");
  return v;
}

// argv[k] as a whole count of at least 1 (up to 1e9), or `fallback` when absent: 0.5 steps must
// be a usage error, not a run of zero steps that divides by zero.
int count_arg(int argc, char** argv, int k, int fallback, const char* what) {
  const double v = positive_arg(argc, argv, k, fallback, what);
  if (v != std::floor(v) || v > 1e9)
    throw std::invalid_argument(std::string(what) +
                                " must be a whole number from 1 to 1e9, not \"" + argv[k] + "\"");
  return static_cast<int>(v);
}

int run(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--scaling") {
    const int rounds = count_arg(argc, argv, 4, 3, "ROUNDS");
    const double only = positive_arg(argc, argv, 5, 0, "ONLY_TILES");
    if (argc > 5 && only != 1 && only != 2 && only != 4)
      throw std::invalid_argument("ONLY_TILES must be 1, 2 or 4, not \"" + std::string(argv[5]) +
                                  "\"");
    return scaling(count_arg(argc, argv, 2, 500, "STEPS"),
                   positive_arg(argc, argv, 3, 0.15, "SETTLE_S"), rounds, static_cast<int>(only));
  }
  if (argc > 1 && std::string(argv[1]) == "--load") {
    return load(count_arg(argc, argv, 2, usable_cores(), "BUSY"),
                count_arg(argc, argv, 3, 5000, "PARTICLES"), count_arg(argc, argv, 4, 500, "STEPS"),
                count_arg(argc, argv, 5, 5, "ROUNDS"),
                positive_arg(argc, argv, 6, 0.15, "SETTLE_S"));
  }
  const int count = count_arg(argc, argv, 1, 20000, "PARTICLES");
  const int steps = count_arg(argc, argv, 2, 2000, "STEPS");
  const int settle_threads = count_arg(argc, argv, 3, 2, "SETTLE_THREADS");
  const double settle_s = positive_arg(argc, argv, 4, 0.3, "SETTLE_S");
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
              settle_s,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              e.mechanical_ratio(), e.max_overlap_ratio());
  // Throughput of the dynamic phase: viscous damping only, as during discharge.
  e.set_local_damping(0.0);
  const double r1 = rate(e, 1, steps).wall;
  const double r2 = rate(e, 2, steps).wall;
  std::printf("speed-up 2 threads / 1 thread: %.2f\n", r2 / r1);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  try {
    return run(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
