#include "run_settings_options.h"

#include <fmt/core.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <charconv>
#include <cmath>
#include <system_error>
#include <tuple>

namespace silosense::app {

void add_run_settings_options(CLI::App& cmd, optimize::RunSettings& s,
                              const RunSettingsOptionSet& which) {
  cmd.add_option("--estimator", s.estimator, "mean, voronoi, tin, cone, learned, pod")
      ->capture_default_str();
  cmd.add_option("--objective", s.objective, "Aggregate: mean, rms, max, p95")
      ->capture_default_str();
  if (which.scale) {
    cmd.add_option("--scale", s.scale,
                   "Errors relative to the current volume or the capacity: current or capacity")
        ->capture_default_str();
  }
  cmd.add_option("--silo-height", s.silo_height_m, "Capacity height H [m]; default from the runs")
      ->check(number_in(length_rule()));
  cmd.add_option("--repose-deg", s.repose_angle_deg, "Angle of repose for the cone estimator")
      ->check(number_in({0.0, 89.0, false, "deg", "an angle of repose"}))
      ->capture_default_str();
  cmd.add_option("--ridge", s.ridge_lambda, "Relative ridge penalty of learned/pod")
      ->check(number_in({0.0, 1e6, false, "", "relative to the fit's own scale"}))
      ->capture_default_str();
  cmd.add_option("--pod-modes", s.pod_modes, "Surface modes of the pod estimator")
      ->check(integer_in(1, 1000, "modes of the surfaces, at most one per snapshot"))
      ->capture_default_str();
  cmd.add_option("--tin-wall", s.tin_wall, "TIN wall model: nearest or cone")
      ->capture_default_str();
  cmd.add_option("--sensor", s.sensor, "Sensor model: laser, plumb-bob, radar")
      ->capture_default_str();
  cmd.add_option("--footprint", s.footprint_radius_m, "Plumb-bob disc radius [m]")
      ->check(number_in(length_rule(true)))
      ->capture_default_str();
  cmd.add_option("--beam-deg", s.beam_half_angle_deg, "Radar beam half-angle [deg]")
      ->check(number_in({0.0, 89.0, false, "deg", "a half-angle from vertical"}))
      ->capture_default_str();
  cmd.add_option("--mount-height", s.mount_height_m,
                 "Radar mount height [m]; default the silo height")
      ->check(number_in(length_rule()));
  cmd.add_option("--noise-sigma", s.noise_sigma_m, "Sensor noise [m]")
      ->check(number_in(length_rule()))
      ->capture_default_str();
  cmd.add_option("--noise-bias", s.noise_bias_m, "Sensor bias [m]")
      ->check(number_in(signed_length_rule()))
      ->capture_default_str();
  cmd.add_option("--seed", s.seed, which.seed_help)
      ->check(non_negative_integer())
      ->capture_default_str();
  if (which.gate_angles) {
    cmd.add_option("--gate-angles", s.gate_angles_deg,
                   "Also present every run turned by these angles [deg]")
        ->delimiter(',')
        ->check(number_in({-kMaxAngleDeg, kMaxAngleDeg, false, "deg", "within a turn each way"}));
    cmd.add_option("--gate-angle-count", s.gate_angle_count,
                   "Present every run at N evenly spaced gate angles (0: only as recorded)")
        ->check(integer_in(0, kMaxGateAngleCount,
                           "one per degree; each angle adds a copy of every run to the search"))
        ->capture_default_str();
  }
  cmd.add_option("--frame-stride", s.frame_stride, "Use every N-th frame")
      ->check(integer_in(1, kMaxFrameStride))
      ->capture_default_str();
  cmd.add_option("--threads", s.threads, "Threads reading the snapshots (footprint sensors)")
      ->check(integer_in(1, kMaxThreads))
      ->capture_default_str();
  if (which.mount) {
    cmd.add_option("--clearance", s.clearance,
                   "Minimum distance of a sensor from the wall [m]; auto: max(D/20, the "
                   "sensor's footprint at the floor)")
        ->check(word_or_number_in("auto", length_rule()))
        ->capture_default_str();
    cmd.add_option("--spacing", s.spacing,
                   "Minimum distance between sensors [m]; auto: twice the auto clearance")
        ->check(word_or_number_in("auto", length_rule()))
        ->capture_default_str();
  }
  if (which.robust) {
    cmd.add_option(
           "--robust", s.robust,
           "Robust objective: none, or any of member, mount, failed-sensor (comma-separated)")
        ->capture_default_str();
    cmd.add_option("--mount-tolerance", s.mount_tolerance,
                   "Mount error d of --robust mount [m]; auto: 0.05 m x D / 6 m")
        ->check(word_or_number_in("auto", length_rule()))
        ->capture_default_str();
  }
}

std::vector<optimize::ForbiddenZone> forbidden_zones(const std::vector<std::string>& texts) {
  std::vector<optimize::ForbiddenZone> zones;
  for (const std::string& z : texts) zones.push_back(optimize::parse_forbidden_zone(z));
  return zones;
}

std::string SearchArgs::sensor_range_text(const optimize::SearchOptions& o) {
  return o.min_sensors == o.max_sensors ? fmt::format("{}", o.min_sensors)
                                        : fmt::format("{}-{}", o.min_sensors, o.max_sensors);
}

void add_search_options(CLI::App& cmd, SearchArgs& a) {
  optimize::SearchOptions& o = a.options;
  cmd.add_option("--sensors", a.sensors, "Sensor count or range, e.g. 1-4")
      ->check(sensor_count_limit())
      ->capture_default_str();
  cmd.add_option("--global", a.global, "Global algorithm: direct-l, crs2, isres, mlsl, none")
      ->capture_default_str();
  cmd.add_option("--local", a.local, "Local algorithm: bobyqa, cobyla, none")
      ->capture_default_str();
  cmd.add_option("--global-restarts", o.global_restarts,
                 "Independent runs of a stochastic global algorithm (crs2, isres)")
      ->check(integer_in(1, 1000, "each restart repeats the whole global search"))
      ->capture_default_str();
  cmd.add_option("--global-evaluations", o.global_evaluations_per_dim,
                 "Budget of one global run per search dimension")
      ->check(integer_in(1, 1000000, "objective evaluations per dimension"))
      ->capture_default_str();
  cmd.add_option("--local-evaluations", o.local_evaluations, "Budget per local polish")
      ->check(integer_in(1, 1000000, "objective evaluations per polish"))
      ->capture_default_str();
  cmd.add_option("--random-starts", o.random_starts, "Local polishes from random layouts")
      ->check(integer_in(0, 10000, "each start is one more local polish"))
      ->capture_default_str();
  cmd.add_option("--symmetry", o.rotational_symmetry,
                 "Rotational symmetry of the set: 1 none, n n-fold, 0 axisymmetric")
      ->check(integer_in(0, 360))
      ->capture_default_str();
  cmd.add_option("--forbid", a.forbidden, "Forbidden zone x,y,radius [m] (repeatable)");
}

optimize::SearchOptions search_options(const SearchArgs& a) {
  optimize::SearchOptions o = a.options;
  std::tie(o.min_sensors, o.max_sensors) = optimize::parse_sensor_range(a.sensors);
  o.global = optimize::parse_global_algorithm(a.global);
  o.local = optimize::parse_local_algorithm(a.local);
  for (const auto& z : forbidden_zones(a.forbidden)) o.constraints.forbidden.push_back(z);
  return o;
}

void add_dem_threads_option(CLI::App& cmd, int& threads, const std::string& what) {
  cmd.add_option("--threads", threads,
                 what + " (0: the scenario's run.threads, whose default 0 is all cores)")
      ->check(integer_in(0, kMaxThreads));
}

CLI::Validator sensor_count_limit() {
  return CLI::Validator(
      [](std::string& text) {
        const std::string_view t(text);
        const std::string_view hi =
            t.substr(t.find('-') == std::string_view::npos ? 0 : t.find('-') + 1);
        long long n = 0;
        const auto [end, ec] = std::from_chars(hi.data(), hi.data() + hi.size(), n);
        if (end != hi.data() + hi.size()) return std::string();  // malformed: parse_sensor_range
        if (ec == std::errc() && n <= kMaxSensors) return std::string();
        return fmt::format(
            "'{}' asks for more than {} sensors; the search has two dimensions per sensor and its "
            "budget and running time grow with them, and a silo roof rarely carries more than a "
            "dozen: give at most {}, e.g. 1-4",
            text, kMaxSensors, kMaxSensors);
      },
      fmt::format("COUNT or RANGE up to {}", kMaxSensors));
}

CLI::Validator random_layout_limit() {
  return CLI::Validator(
      [](std::string& text) {
        if (text.rfind("random:", 0) != 0) return std::string();
        const std::string_view n(text.c_str() + 7);
        long long count = 0;
        const auto [end, ec] = std::from_chars(n.data(), n.data() + n.size(), count);
        if (end != n.data() + n.size()) return std::string();  // malformed: its own message
        if (ec == std::errc() && count <= kMaxRandomLayouts) return std::string();
        return fmt::format(
            "{} draws more than {} random layouts; each is scored on every snapshot, and 1000 "
            "already give the distribution's P5 to P95: give random:N with N at most {}",
            text, kMaxRandomLayouts, kMaxRandomLayouts);
      },
      "");
}

namespace {

// One setting: its option, and how to copy and compare it.
template <class T>
void take(const CLI::App& cmd, const char* option, const T& from_file, T& value,
          const std::string& file_name, io::Problems& problems) {
  const bool given = cmd.get_option_no_throw(option) && cmd.count(option) > 0;
  if (given && !(value == from_file)) {
    problems.add(fmt::format(
        "{} {}: the layouts in {} were optimised with {} {}; judged otherwise a layout would "
        "get a second error figure. Drop {} or re-optimise with it",
        option, fmt::format("{}", value), file_name, option, fmt::format("{}", from_file), option));
    return;
  }
  value = from_file;
}

}  // namespace

void apply_layout_file_settings(const CLI::App& cmd, const optimize::RunSettings& f,
                                const std::string& file_name, optimize::RunSettings& s) {
  io::Problems p;
  take(cmd, "--estimator", f.estimator, s.estimator, file_name, p);
  take(cmd, "--objective", f.objective, s.objective, file_name, p);
  take(cmd, "--scale", f.scale, s.scale, file_name, p);
  take(cmd, "--silo-height", f.silo_height_m, s.silo_height_m, file_name, p);
  take(cmd, "--repose-deg", f.repose_angle_deg, s.repose_angle_deg, file_name, p);
  take(cmd, "--ridge", f.ridge_lambda, s.ridge_lambda, file_name, p);
  take(cmd, "--pod-modes", f.pod_modes, s.pod_modes, file_name, p);
  take(cmd, "--tin-wall", f.tin_wall, s.tin_wall, file_name, p);
  take(cmd, "--sensor", f.sensor, s.sensor, file_name, p);
  take(cmd, "--footprint", f.footprint_radius_m, s.footprint_radius_m, file_name, p);
  take(cmd, "--beam-deg", f.beam_half_angle_deg, s.beam_half_angle_deg, file_name, p);
  take(cmd, "--mount-height", f.mount_height_m, s.mount_height_m, file_name, p);
  take(cmd, "--noise-sigma", f.noise_sigma_m, s.noise_sigma_m, file_name, p);
  take(cmd, "--noise-bias", f.noise_bias_m, s.noise_bias_m, file_name, p);
  take(cmd, "--seed", f.seed, s.seed, file_name, p);
  take(cmd, "--frame-stride", f.frame_stride, s.frame_stride, file_name, p);
  take(cmd, "--gate-angle-count", f.gate_angle_count, s.gate_angle_count, file_name, p);
  take(cmd, "--clearance", f.clearance, s.clearance, file_name, p);
  take(cmd, "--spacing", f.spacing, s.spacing, file_name, p);
  take(cmd, "--robust", f.robust, s.robust, file_name, p);
  take(cmd, "--mount-tolerance", f.mount_tolerance, s.mount_tolerance, file_name, p);
  const bool angles_given = cmd.get_option_no_throw("--gate-angles") && cmd.count("--gate-angles");
  if (angles_given && s.gate_angles_deg != f.gate_angles_deg) {
    p.add(
        fmt::format("--gate-angles: the layouts in {} were optimised with gate angles [{}]; "
                    "drop --gate-angles or re-optimise with it",
                    file_name, fmt::join(f.gate_angles_deg, ", ")));
  } else {
    s.gate_angles_deg = f.gate_angles_deg;
  }
  p.throw_if_any();
}

}  // namespace silosense::app
