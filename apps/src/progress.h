#pragma once
// One-line progress on stderr for long runs: phase, simulated time, rate and ETA.
#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "silosense/scenario/silo_run.h"

namespace silosense::app {

inline const char* phase_name(scenario::SiloPhase p) {
  switch (p) {
    case scenario::SiloPhase::kFill:
      return "fill";
    case scenario::SiloPhase::kSettle:
      return "settle";
    case scenario::SiloPhase::kDischarge:
      return "discharge";
    case scenario::SiloPhase::kDone:
      return "done";
  }
  return "";
}

// Progress goes to a terminal as one line rewritten in place; to a file or pipe (a log, the
// demo's children) as plain lines, less often.
inline bool progress_to_terminal() { return isatty(fileno(stderr)) != 0; }
inline double progress_period_s() { return progress_to_terminal() ? 1.0 : 10.0; }

// Prints a progress line; `label` names the run (several runs share a terminal in the demo).
inline void print_silo_progress(const std::string& label, const scenario::SiloProgress& p) {
  std::string detail;
  if (p.phase == scenario::SiloPhase::kFill)
    detail = fmt::format("stage {:.0f}/{:.0f}", p.phase_time_s, p.phase_limit_s);
  else if (p.phase == scenario::SiloPhase::kSettle)
    detail = fmt::format("t = {:.2f} s (max {:.3g} s), mechanical ratio {:.2e}", p.phase_time_s,
                         p.phase_limit_s, p.mechanical_ratio);
  else
    detail = fmt::format("t = {:.2f} s (max {:.3g} s), {:.1f} % discharged", p.phase_time_s,
                         p.phase_limit_s, 100.0 * p.discharged_fraction);
  const std::string eta = p.eta_s >= 0 ? fmt::format(", ETA {:.0f} s at most", p.eta_s) : "";
  const bool tty = progress_to_terminal();
  fmt::print(stderr, "{}[{}] {:9} {:6} grains  {}  {:.2e} particle-steps/s, {:.0f} s elapsed{}{}",
             tty ? "\r\033[K" : "", label, phase_name(p.phase), p.particles, detail,
             p.particle_steps_per_s, p.wall_time_s, eta,
             tty && p.phase != scenario::SiloPhase::kDone ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace silosense::app
