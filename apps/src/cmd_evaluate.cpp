// silosense evaluate: the volume error of given layouts (a layouts.json, or the heuristics 1/6D,
// 1/6D-pair, center, thesis-3, thesis-18, random:N) over a set of runs, with the same objective
// the optimizer uses. random:N reports the distribution of the error over N random layouts.
#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "command.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/version.h"
#include "silosense/optimize/heuristics.h"
#include "silosense/optimize/layout_file.h"
#include "silosense/optimize/random_study.h"
#include "silosense/optimize/run_settings.h"

namespace silosense::app {
namespace {

struct EvaluateArgs {
  optimize::RunSettings run;
  std::vector<std::string> surfaces;
  std::vector<std::string> train;
  std::vector<std::string> layouts{"1/6D", "1/6D-pair", "center", "thesis-3", "thesis-18"};
  std::string sensors = "1";  // k of random:N layouts
  double clearance_m = 0.0;
  double spacing_m = 0.0;
  bool json = false;
  bool per_snapshot = false;
};

struct RandomGroup {
  std::string name;
  optimize::RandomStudy study;
};

int run_evaluate(EvaluateArgs& a) {
  // With --train the learned estimators are fitted there and the positional runs are held out;
  // without it they are fitted and judged on the same runs (in-sample, said in the output).
  const bool held_out = !a.train.empty();
  a.run.train_files = held_out ? a.train : a.surfaces;
  a.run.test_files = held_out ? a.surfaces : std::vector<std::string>{};
  const auto [k_lo, k_hi] = optimize::parse_sensor_range(a.sensors);
  optimize::MountConstraints constraints;
  constraints.wall_clearance_m = a.clearance_m;
  constraints.min_spacing_m = a.spacing_m;
  optimize::PreparedRun prepared = optimize::prepare_run(a.run);
  const optimize::Objective& objective = *prepared.objective;
  constraints.check(objective.silo_radius_m(), "evaluate").throw_if_any();
  const double radius = objective.silo_radius_m();

  std::vector<optimize::LayoutReport> reports;
  std::vector<RandomGroup> groups;
  auto judge = [&](const optimize::Layout& l) {
    l.check(l.name).throw_if_any();
    if (std::abs(l.silo_radius_m - radius) > 1e-9 * radius) {
      throw io::InputError(fmt::format("layout '{}' is for a silo of radius {} m, the runs have {} m",
                                       l.name, l.silo_radius_m, radius));
    }
    optimize::LayoutReport r;
    r.layout = l;
    r.layout.sensor_model = a.run.sensor;
    r.violation_m = constraints.violation_m(l);
    r.feasible = r.violation_m <= 1e-12;
    r.train = objective.evaluate(l);
    if (held_out) r.test = objective.evaluate_on(l, prepared.test.fields);
    return r;
  };
  for (const std::string& name : a.layouts) {
    if (name.rfind("random:", 0) == 0) {
      const int draws = static_cast<int>(optimize::heuristic_layouts(name, radius, 1, 1).size());
      for (int k = k_lo; k <= k_hi; ++k) {
        groups.push_back({fmt::format("{} (k={})", name, k),
                          optimize::random_layout_study(objective, k, draws, a.run.seed, constraints,
                                                        prepared.test.fields)});
      }
    } else if (optimize::is_heuristic_name(name)) {
      for (const auto& l : optimize::heuristic_layouts(name, radius, 1, a.run.seed, constraints)) reports.push_back(judge(l));
    } else if (std::filesystem::exists(name)) {
      for (const auto& l : optimize::read_layout_file(name)) reports.push_back(judge(l));
    } else {
      throw io::InputError(fmt::format("--layout '{}': neither a layout file nor one of {}", name,
                                       fmt::join(optimize::heuristic_names(), ", ")));
    }
  }

  const char* judged = held_out ? "held-out runs" : "the fitting runs (in-sample)";
  if (a.json) {
    optimize::LayoutFileHeader h{io::version_string(), a.run.estimator, a.run.objective, a.run.scale,
                                 objective.size(), prepared.test.fields.size(), "", ""};
    // Same document as layouts.json, with the random distributions appended.
    nlohmann::ordered_json doc = optimize::layouts_json(h, reports, a.per_snapshot);
    nlohmann::ordered_json random = nlohmann::ordered_json::array();
    for (const auto& g : groups) {
      const auto& st = g.study;
      random.push_back({{"name", g.name},
                        {"sensor_count", st.sensors},
                        {"draws", st.values.size()},
                        {"value_p5", st.p5},
                        {"value_median", st.median},
                        {"value_p95", st.p95},
                        {"value_min", st.values.front()},
                        {"value_max", st.values.back()}});
    }
    doc["random"] = std::move(random);
    fmt::print("{}", io::json_text(doc));
    return kExitOk;
  }
  fmt::print("{} |e| relative to {} volume, estimator {}, sensor {}, judged on {} ({} snapshots)\n",
             a.run.objective, a.run.scale, a.run.estimator, a.run.sensor, judged,
             held_out ? prepared.test.fields.size() : objective.size());
  fmt::print("{:<16} {:>3} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>11}\n", "layout", "k", "mean %",
             "rms %", "max %", "p95 %", "bias %", "scatter %", "max %cap");
  for (const auto& r : reports) {
    const optimize::Evaluation& ev = held_out ? *r.test : *r.train;
    fmt::print("{:<16} {:>3} {:9.3f} {:9.3f} {:9.3f} {:9.3f} {:+9.3f} {:9.3f} {:11.3f}{}\n",
               r.layout.name, r.layout.size(), 100 * ev.current.mean_abs, 100 * ev.current.rms,
               100 * ev.current.max_abs, 100 * ev.current.p95, 100 * ev.current.bias,
               100 * ev.current.scatter, 100 * ev.capacity.max_abs, r.feasible ? "" : "  (infeasible)");
  }
  for (const auto& g : groups) {
    const auto& st = g.study;
    fmt::print("{}: {} draws, {} |e| P5 {:.3f} %, median {:.3f} %, P95 {:.3f} % (best {:.3f} %, worst {:.3f} %)\n",
               g.name, st.values.size(), a.run.objective, 100 * st.p5, 100 * st.median, 100 * st.p95,
               100 * st.values.front(), 100 * st.values.back());
  }
  return kExitOk;
}

}  // namespace

void add_evaluate_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("evaluate", "Volume error of given layouts and heuristics");
  auto args = std::make_shared<EvaluateArgs>();
  cmd->add_option("surfaces", args->surfaces, "Surface or snapshot files (.h5) of the runs to judge on")->required();
  cmd->add_option("--train", args->train, "Fit learned estimators on these runs (the others are held out)");
  cmd->add_option("--layout", args->layouts,
                  "layouts.json, 1/6D, 1/6D-pair, center, thesis-3, thesis-18 or random:N (repeatable)");
  cmd->add_option("--sensors", args->sensors, "Sensor count (or range) of random:N layouts")->capture_default_str();
  cmd->add_option("--estimator", args->run.estimator, "mean, voronoi, tin, cone, learned, pod")->capture_default_str();
  cmd->add_option("--objective", args->run.objective, "Aggregate: mean, rms, max, p95")->capture_default_str();
  cmd->add_option("--scale", args->run.scale, "current or capacity")->capture_default_str();
  cmd->add_option("--silo-height", args->run.silo_height_m, "Capacity height H [m]; default from the runs");
  cmd->add_option("--sensor", args->run.sensor, "Sensor model: laser, plumb-bob, radar")->capture_default_str();
  cmd->add_option("--footprint", args->run.footprint_radius_m, "Plumb-bob disc radius [m]")->capture_default_str();
  cmd->add_option("--beam-deg", args->run.beam_half_angle_deg, "Radar beam half-angle [deg]")->capture_default_str();
  cmd->add_option("--mount-height", args->run.mount_height_m, "Radar mount height [m]; default the silo height");
  cmd->add_option("--noise-sigma", args->run.noise_sigma_m, "Sensor noise [m]")->capture_default_str();
  cmd->add_option("--noise-bias", args->run.noise_bias_m, "Sensor bias [m]")->capture_default_str();
  cmd->add_option("--seed", args->run.seed, "Seed of noise and random layouts")->capture_default_str();
  cmd->add_option("--gate-angles", args->run.gate_angles_deg, "Also present every run turned by these angles [deg]")->delimiter(',');
  cmd->add_option("--gate-angle-count", args->run.gate_angle_count, "Present every run at N evenly spaced gate angles");
  cmd->add_option("--threads", args->run.threads, "Threads reading the snapshots (footprint sensors)")->capture_default_str();
  cmd->add_option("--frame-stride", args->run.frame_stride, "Use every N-th frame")->capture_default_str();
  cmd->add_option("--repose-deg", args->run.repose_angle_deg, "Angle of repose for the cone estimator")->capture_default_str();
  cmd->add_option("--tin-wall", args->run.tin_wall, "TIN wall model: nearest or cone")->capture_default_str();
  cmd->add_option("--clearance", args->clearance_m, "Wall clearance for random layouts and feasibility [m]");
  cmd->add_option("--spacing", args->spacing_m, "Minimum sensor spacing for random layouts [m]");
  cmd->add_flag("--json", args->json, "Machine-readable output");
  cmd->add_flag("--per-snapshot", args->per_snapshot, "Include every snapshot's error in the JSON");
  cmd->callback([&action, args] { action = [args] { return run_evaluate(*args); }; });
}

}  // namespace silosense::app
