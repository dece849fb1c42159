#pragma once
// Runaway guards checked before a run starts: the particle count against the machine's memory
// and the projected work (steps x particles) against run.max_particle_steps, so that a scenario
// whose numbers make a run endless or too big to hold is refused (exit 2) naming the keys that
// set them, instead of running for days or dying in an allocation.
#include <optional>
#include <string>

#include "silosense/dem/system_spec.h"
#include "silosense/io/errors.h"

namespace silosense::scenario {

// A step of a few particles still costs the loop's fixed overhead: counted as this many
// particles, so that a one-grain run of 1e13 steps is refused as well as a big one.
inline constexpr double kStepOverheadParticles = 100.0;
// The most frames a run may write (run.output_every_s, discharge.snapshot_every_s): each is an
// HDF5 group flushed to disk, 10-60 ms, so 1e5 frames are already hours.
inline constexpr double kMaxFrames = 1e5;

// Bytes of memory available to this process now: MemAvailable of /proc/meminfo, else
// sysconf's available pages; nullopt when neither can be read.
std::optional<double> available_memory_bytes();

// Adds a problem when `particles` grains need more memory than is available. `keys` names
// what sets the count (e.g. "fill.particles").
void check_particle_memory(io::Problems& problems, double particles, const std::string& keys);

// Adds a problem when steps x (particles + overhead) exceeds `max_particle_steps`. `steps` may
// be non-finite (a step that leaves no finite count). `what` says which time the steps cover,
// `step_keys` which keys set the time step.
void check_run_cost(io::Problems& problems, double particles, double steps, double time_step_s,
                    double max_particle_steps, const std::string& what,
                    const std::string& step_keys);

// The time step a run of `material` grains with radii in [r_min, r_max] against walls of
// `wall_material` takes: run.time_step_s when given (checked against the stable step), else the
// "auto" step, from an engine holding the smallest and the largest grain over a plane. A bad
// material throws io::InputError, its lines prefixed with `context`.
double probe_time_step(const dem::SystemSpec& base, const std::string& material,
                       const std::string& wall_material, double r_min, double r_max,
                       const std::string& context);

// The largest count of grains a fill or a sample may hold (the cap of fill.particles).
inline constexpr double kMaxGrains = 50e6;

}  // namespace silosense::scenario
