#include "silosense/calibrate/silo_evaluator.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/scenario/triaxial.h"
#include "silosense/surface/heap_angle.h"
#include "silosense/surface/particle_bed.h"

namespace silosense::calibrate {

namespace fs = std::filesystem;

scenario::SiloScenario substituted_scenario(const CalibrationSpec& spec,
                                            const std::vector<double>& values) {
  auto s = scenario::parse_silo_scenario(spec.scenario_text, spec.scenario_path);
  const std::string& grain = s.silo.fill.material;
  const std::string& wall = s.silo.wall_material;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const std::string& name = spec.parameters[k].name;
    const double v = values[k];
    for (auto& m : s.system.materials) {
      const bool is_grain = m.name == grain, is_wall = m.name == wall;
      if (name == "particle_friction" && is_grain) m.friction = v;
      if (name == "wall_friction" && is_wall) m.friction = v;
      if (name == "damping_ratio" && (is_grain || is_wall)) m.damping_normal = m.damping_shear = v;
      if (name == "rolling_resistance" && (is_grain || is_wall)) m.rolling_friction = v;
    }
  }
  if (spec.target.kind == Target::Kind::kSurfaceLevels) {
    auto& times = s.silo.discharge.snapshot_times_s;
    times.insert(times.end(), spec.target.times_s.begin(), spec.target.times_s.end());
    std::sort(times.begin(), times.end());
    s.silo.discharge.max_time_s =
        std::max(s.silo.discharge.max_time_s, *std::max_element(times.begin(), times.end()) + 0.1);
  }
  return s;
}

surface::SensorSpec level_sensor(const LevelPoint& point, double footprint_m) {
  surface::SensorSpec s;
  s.type = footprint_m > 0.0 ? surface::SensorType::kPlumbBob : surface::SensorType::kLaser;
  s.x_m = point.x_m;
  s.y_m = point.y_m;
  s.footprint_radius_m = footprint_m;
  return s;
}

SiloEvaluator::SiloEvaluator(const CalibrationSpec& spec, std::string runs_dir, int threads,
                             bool keep_runs)
    : spec_(spec), runs_dir_(std::move(runs_dir)), threads_(threads), keep_runs_(keep_runs) {}

namespace {

// The frame whose time is closest to t.
std::size_t nearest_frame(const io::SnapshotReader& reader, double t) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < reader.frame_count(); ++k)
    if (std::abs(reader.frames()[k].time_s - t) < std::abs(reader.frames()[best].time_s - t))
      best = k;
  return best;
}

// Mean flow rate: least-squares slope of the mass inside against time over the samples taken
// while 20 % to 60 % of the initial mass had left (the window of the run summary's rate). The
// summary's 0.4 M / (t60 - t20) rounds both times to the 0.01 s sample clock, which makes the
// misfit a staircase in the parameters; the fit does not.
double fitted_flow_rate(const std::vector<io::HistorySample>& history, double initial_mass,
                        double fallback) {
  std::vector<double> t, m;
  for (const auto& h : history) {
    const double gone = (initial_mass - h.mass_inside_kg) / initial_mass;
    if (h.time_s >= 0.0 && gone >= 0.2 && gone <= 0.6) {
      t.push_back(h.time_s);
      m.push_back(h.mass_inside_kg);
    }
  }
  return t.size() >= 3 ? -scenario::fitted_slope(t, m) : fallback;
}

// What one run gives, before the misfit: {rate}, {angle} or the levels (point-major, then
// time). Runs of several seeds are averaged element by element.
struct Measurement {
  std::vector<double> values;
  std::string status = "ok";
};

Measurement measure_run(const CalibrationSpec& spec, const scenario::SiloScenario& scenario,
                        const std::string& run, int threads) {
  Measurement m;
  const Target& t = spec.target;
  scenario::SiloRunSummary summary;
  {
    io::SnapshotWriter writer(run, scenario::silo_run_info(scenario));
    scenario::SiloRunOptions options;
    options.threads = threads;
    summary = scenario::run_silo(scenario, writer, options);
  }
  const io::SiloGeometry& silo = scenario.silo.geometry;
  io::SnapshotReader reader(run);
  if (t.kind == Target::Kind::kDischargeRate) {
    m.values = {
        fitted_flow_rate(reader.history(), summary.initial_mass_kg, summary.mean_flow_rate_kg_s)};
    if (summary.end == scenario::DischargeEnd::kJammed) m.status = "jammed";
  } else if (t.kind == Target::Kind::kAngleOfRepose) {
    const auto frame = reader.frame(t.surface == "settled" ? 0 : reader.frame_count() - 1);
    // "rings": a bed that fills the silo (a cone-up fill, the crater of a centre discharge),
    // fitted between 0.1 R and 0.9 R about the silo's axis; "heap": a free heap's flank. Both fit
    // the bed's height field, the surface a measured angle of repose is read from, rather than
    // the highest grain top of each polar bin: with a few grains per bin those maxima ride on
    // single grains, and atan(|slope|) of their scatter read a level settled bed as a slope.
    surface::HeapAngleOptions options;
    options.in_silo = t.fit == "rings";
    double angle = 0.0;
    try {
      angle = surface::measure_heap_angle(frame, silo, options).angle_deg;
    } catch (const io::InputError& err) {
      m.status = fmt::format("{} frame: {}", t.surface, err.what());
    }
    m.values = {angle};
  } else {
    // The lid sensors read the bed of the surface module, as a measured level does: grains below
    // the floor (leaving through a gate) and in flight are not bed, and a plumb-bob's footprint
    // straddling the wall is clipped to it, since a disc cannot rest beyond the wall.
    const std::size_t times = t.times_s.size();
    m.values.assign(t.points.size() * times, 0.0);
    for (std::size_t j = 0; j < times; ++j) {
      const std::size_t k = nearest_frame(reader, t.times_s[j]);
      if (std::abs(reader.frames()[k].time_s - t.times_s[j]) > 0.05)
        m.status = fmt::format("no frame near t = {:g} s (the discharge ended at {:.3g} s)",
                               t.times_s[j], summary.discharge_time_s);
      const auto frame = reader.frame(k);
      if (frame.size() == 0) continue;  // every grain has left: the sensors read the floor, 0
      std::optional<surface::ParticleBed> bed;
      try {
        bed.emplace(frame, silo);
      } catch (const io::InputError& err) {  // the run let grains through the wall
        throw io::RuntimeFailure(err.what());
      }
      for (std::size_t p = 0; p < t.points.size(); ++p)
        m.values[p * times + j] =
            surface::read_sensor(level_sensor(t.points[p], t.footprint_m), *bed).true_level_m;
    }
  }
  return m;
}

}  // namespace

Evaluation SiloEvaluator::operator()(int index, const std::vector<double>& values) const {
  const auto start = std::chrono::steady_clock::now();
  Evaluation e;
  e.index = index;
  e.parameters = values;
  const auto base = substituted_scenario(spec_, values);
  const Target& t = spec_.target;
  // One run per fill seed (the scenario's own when none are listed).
  std::vector<std::uint64_t> seeds = spec_.seeds;
  if (seeds.empty()) seeds.push_back(base.silo.fill.seed);
  std::vector<double> mean;
  std::vector<std::string> runs;
  try {
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      auto scenario = base;
      scenario.silo.fill.seed = seeds[k];
      runs.push_back((fs::path(runs_dir_) /
                      (spec_.seeds.empty() ? fmt::format("eval_{:03d}.h5", index)
                                           : fmt::format("eval_{:03d}_seed{}.h5", index, seeds[k])))
                         .string());
      const Measurement m = measure_run(spec_, scenario, runs.back(), threads_);
      if (m.status != "ok" && e.status == "ok")
        e.status = seeds.size() > 1 ? fmt::format("seed {}: {}", seeds[k], m.status) : m.status;
      if (mean.empty()) mean.assign(m.values.size(), 0.0);
      for (std::size_t q = 0; q < mean.size(); ++q)
        mean[q] += m.values[q] / static_cast<double>(seeds.size());
    }
    if (t.kind == Target::Kind::kDischargeRate) {
      e.measured = mean[0];
      e.misfit = std::abs(e.measured - t.discharge_rate_kg_s) / t.discharge_rate_kg_s;
    } else if (t.kind == Target::Kind::kAngleOfRepose) {
      e.measured = mean[0];
      e.misfit = std::abs(e.measured - t.angle_deg);
    } else {
      double sum = 0.0;
      std::size_t q = 0;
      for (std::size_t p = 0; p < t.points.size(); ++p)
        for (std::size_t j = 0; j < t.times_s.size(); ++j, ++q) {
          const double d = mean[q] - t.levels_m[p][j];
          sum += d * d;
        }
      e.measured = q ? std::sqrt(sum / static_cast<double>(q)) : 0.0;
      e.misfit = e.measured;
    }
  } catch (const io::RuntimeFailure& failure) {
    // A parameter set the engine cannot run (a guard tripped): a penalty, and the search goes on.
    e.status = fmt::format("run failed: {}", failure.what());
    e.measured = std::nan("");
    e.misfit = 1e6;
  }
  if (!keep_runs_) {
    std::error_code ec;
    for (const auto& run : runs) {
      fs::remove(run, ec);
      fs::remove(fs::path(run).replace_extension(".xmf"), ec);
    }
  }
  e.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

}  // namespace silosense::calibrate
