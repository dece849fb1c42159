#include "run_limits.h"

#include <fmt/core.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "silosense/dem/engine.h"

namespace silosense::scenario {

std::optional<double> available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream fields(line.substr(13));
    double kib = 0.0;
    if (fields >> kib) return kib * 1024.0;
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES);
  const long page = sysconf(_SC_PAGESIZE);
  if (pages > 0 && page > 0) return static_cast<double>(pages) * static_cast<double>(page);
  return std::nullopt;
}

void check_particle_memory(io::Problems& problems, double particles, const std::string& keys) {
  const auto available = available_memory_bytes();
  if (!available) return;
  const double need = particles * dem::kBytesPerParticle;
  if (need <= *available) return;
  problems.add(fmt::format(
      "{} give {:.4g} grains, which need about {:.3g} GB ({:.0f} bytes per grain) while this "
      "machine has {:.3g} GB available; lower the count ({}) to at most {:.4g} grains",
      keys, particles, need / 1e9, dem::kBytesPerParticle, *available / 1e9, keys,
      std::floor(*available / dem::kBytesPerParticle)));
}

void check_run_cost(io::Problems& problems, double particles, double steps, double time_step_s,
                    double max_particle_steps, const std::string& what,
                    const std::string& step_keys) {
  const double work = steps * (particles + kStepOverheadParticles);
  if (std::isfinite(work) && work <= max_particle_steps) return;
  problems.add(fmt::format(
      "the run would take {:.3g} steps of {:.3g} s ({}) for {:.4g} grains, {:.3g} particle-steps, "
      "above run.max_particle_steps = {:.3g} (about a day of CPU per 1e12); the time step is set "
      "by {}: lower kn, raise density or the smallest radius, shorten the simulated time, or raise "
      "run.max_particle_steps",
      steps, time_step_s, what, particles, work, max_particle_steps, step_keys));
}

double probe_time_step(const dem::SystemSpec& base, const std::string& material,
                       const std::string& wall_material, double r_min, double r_max,
                       const std::string& context) {
  dem::SystemSpec probe;
  probe.materials = base.materials;
  probe.run = base.run;
  for (double r : {r_min, r_max}) {
    dem::ParticleSpec q;
    q.radius = r;
    q.material = material;
    q.position = dem::Vec3(probe.particles.empty() ? 0.0 : 4.0 * r_max, 0.0, 2.0 * r_max);
    probe.particles.push_back(q);
  }
  dem::WallSpec floor;
  floor.name = "probe";
  floor.material = wall_material;
  floor.geometry = dem::PlaneWall{};
  probe.walls.push_back(floor);
  try {
    return dem::Engine(probe).time_step_s();
  } catch (const io::InputError& e) {
    throw io::InputError(fmt::format("{}: {}", context, e.what()));
  }
}

}  // namespace silosense::scenario
