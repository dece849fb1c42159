#pragma once
// Progress and throughput of a silo run: the Reporter counts grain steps and calls the user's
// progress callback at most every progress_every_s of wall time, with an ETA for the phase.
#include <chrono>
#include <cstdint>

#include "silosense/dem/engine.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::scenario {

using Clock = std::chrono::steady_clock;

class Reporter {
 public:
  explicit Reporter(const SiloRunOptions& o) : options_(o), start_(Clock::now()), last_(start_) {}
  // A resumed run counts the wall time and grain steps of the processes before it.
  void carry_over(double wall_s, double particle_steps) {
    wall_before_ = wall_s;
    particle_steps_ = particle_steps;
  }
  void maybe(const dem::Engine& e, SiloPhase phase, double phase_time, double limit,
             double fraction, bool force = false) {
    if (!options_.progress) return;
    const auto now = Clock::now();
    if (!force && std::chrono::duration<double>(now - last_).count() < options_.progress_every_s)
      return;
    last_ = now;
    SiloProgress p;
    p.phase = phase;
    p.phase_time_s = phase_time;
    p.phase_limit_s = limit;
    p.particles = e.particle_count();
    p.discharged_fraction = fraction;
    p.mechanical_ratio = e.mechanical_ratio();
    const double wall = wall_before_ + std::chrono::duration<double>(now - start_).count();
    p.particle_steps_per_s = wall > 0 ? particle_steps_ / wall : 0.0;
    p.wall_time_s = wall;
    if (phase != phase_) {
      phase_ = phase;
      phase_start_ = now;
      phase_time_at_start_ = phase_time;  // > 0 when this process resumed mid-phase
    }
    const double phase_wall = std::chrono::duration<double>(now - phase_start_).count();
    if (phase != SiloPhase::kFill && phase != SiloPhase::kDone)
      p.eta_s = phase_eta_s(phase_wall, phase_time - phase_time_at_start_, phase_time, limit);
    options_.progress(p);
  }
  void count(const dem::Engine& e, std::int64_t steps) {
    particle_steps_ += static_cast<double>(e.particle_count()) * static_cast<double>(steps);
  }
  double wall_time() const {
    return wall_before_ + std::chrono::duration<double>(Clock::now() - start_).count();
  }
  double particle_steps() const { return particle_steps_; }

 private:
  const SiloRunOptions& options_;
  Clock::time_point start_, last_, phase_start_;
  SiloPhase phase_ = SiloPhase::kDone;
  double phase_time_at_start_ = 0.0;
  double particle_steps_ = 0.0;
  double wall_before_ = 0.0;
};

// Steps `e` for `seconds` of simulated time, counting throughput.
void advance_counted(dem::Engine& e, double seconds, Reporter& rep);

}  // namespace silosense::scenario
