// silosense evaluate: the volume error of given layouts (a layouts.json, or the gate-oriented
// rules of thumb 1/6D, 1/6D-pair, ..., random:N) over a set of discharges, with the same
// objective the optimizer uses; a layouts file's own settings and frame are used, so its layouts
// are judged as they were optimised. random:N reports the distribution over N random layouts.
#include <fmt/core.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "command.h"
#include "run_settings_options.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/version.h"
#include "silosense/optimize/findings.h"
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
  std::vector<std::string> layouts{"1/6D",      "1/6D-across",      "1/6D-away",
                                   "1/6D-pair", "1/6D-pair-across", "center",
                                   "thesis-3",  "thesis-18"};
  std::string frame = "gate";
  const CLI::App* cmd = nullptr;
  std::string sensors = "1";  // k of random:N layouts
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
  // Layout files first: their settings and frame decide how every layout is judged.
  std::vector<std::pair<std::string, optimize::LayoutDocument>> files;
  for (const std::string& name : a.layouts) {
    if (optimize::is_heuristic_name(name) || !std::filesystem::exists(name)) continue;
    optimize::LayoutDocument doc = optimize::read_layout_document(name);
    if (doc.header.settings) apply_layout_file_settings(*a.cmd, *doc.header.settings, name, a.run);
    // A version 1 file reads as frame "absolute": its positions are as simulated.
    if (a.cmd->count("--frame") && a.frame != doc.header.frame) {
      throw io::InputError(
          fmt::format("--frame {}: the layouts in {} are in the {} frame; drop --frame", a.frame,
                      name, doc.header.frame));
    }
    if (!files.empty() && files.front().second.header.frame != doc.header.frame) {
      throw io::InputError(fmt::format(
          "--layout {}: its layouts are in the {} frame, those of {} in the {} frame; judge them "
          "in two runs of evaluate",
          name, doc.header.frame, files.front().first, files.front().second.header.frame));
    }
    a.frame = doc.header.frame;
    files.emplace_back(name, std::move(doc));
  }
  if (a.frame != "gate" && a.frame != "absolute")
    throw io::InputError(fmt::format("--frame '{}': expected gate or absolute", a.frame));
  optimize::PreparedMembers members = optimize::prepare_members(a.run, a.frame == "gate");
  const optimize::MountConstraints& constraints = members.constraints;
  const optimize::Objective objective(members.train.fields_of(members.train.all()), members.sampler,
                                      members.objective);
  std::vector<std::size_t> test_member_of;
  const std::vector<io::HeightField> test_fields =
      members.test.fields_of(members.test.all(), &test_member_of);
  constraints.check(objective.silo_radius_m(), "evaluate").throw_if_any();
  const double radius = objective.silo_radius_m();
  std::vector<std::string> quoted;  // the file's headline of each report, "" for others

  std::vector<optimize::LayoutReport> reports;
  std::vector<RandomGroup> groups;
  auto judge = [&](const optimize::Layout& l) {
    l.check(l.name).throw_if_any();
    if (std::abs(l.silo_radius_m - radius) > 1e-9 * radius) {
      throw io::InputError(
          fmt::format("layout '{}' is for a silo of radius {} m, the runs have {} m", l.name,
                      l.silo_radius_m, radius));
    }
    optimize::LayoutReport r;
    r.layout = l;
    r.layout.sensor_model = a.run.sensor;
    r.violation_m = constraints.violation_m(l);
    r.feasible = r.violation_m <= 1e-12;
    r.train = objective.evaluate(l);
    if (held_out) r.test = objective.evaluate_on(l, test_fields, test_member_of);
    return r;
  };
  for (const std::string& name : a.layouts) {
    if (name.rfind("random:", 0) == 0) {
      const int draws = static_cast<int>(optimize::heuristic_layouts(name, radius, 1, 1).size());
      for (int k = k_lo; k <= k_hi; ++k) {
        groups.push_back({fmt::format("{} (k={})", name, k),
                          optimize::random_layout_study(objective, k, draws, a.run.seed,
                                                        constraints, test_fields)});
      }
    } else if (optimize::is_heuristic_name(name)) {
      for (const auto& l : optimize::heuristic_layouts(name, radius, 1, a.run.seed, constraints))
        reports.push_back(judge(l));
      quoted.resize(reports.size());
    } else if (std::filesystem::exists(name)) {
      for (const auto& [file, doc] : files) {
        if (file != name) continue;
        for (std::size_t i = 0; i < doc.layouts.size(); ++i) {
          reports.push_back(judge(doc.layouts[i]));
          quoted.resize(reports.size());
          if (i < doc.reports.size() && doc.reports[i].train)
            quoted.back() = optimize::headline_text(doc.reports[i]);
        }
      }
    } else {
      throw io::InputError(fmt::format("--layout '{}': neither a layout file nor one of {}", name,
                                       fmt::join(optimize::heuristic_names(), ", ")));
    }
  }

  const char* judged = held_out ? "held-out runs" : "the fitting runs (in-sample)";
  if (a.json) {
    optimize::LayoutFileHeader h;
    h.tool_version = io::version_string();
    h.estimator = a.run.estimator;
    h.objective = a.run.objective;
    h.scale = a.run.scale;
    h.train_snapshots = objective.size();
    h.test_snapshots = test_fields.size();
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
  fmt::print(
      "{} |e| relative to {} volume, estimator {}, sensor {}, judged on {} ({} members, {} "
      "snapshots); theta {}\n{}\n",
      a.run.objective, a.run.scale, a.run.estimator, a.run.sensor, judged,
      held_out ? members.test.members.size() : members.train.members.size(),
      held_out ? test_fields.size() : objective.size(),
      a.frame == "gate" ? "from each discharge's gate" : "from +x", members.settings_note);
  fmt::print("{:<16} {:>3} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>11}\n", "layout", "k", "mean %",
             "rms %", "max %", "p95 %", "bias %", "scatter %", "max %cap");
  for (const auto& r : reports) {
    const optimize::Evaluation& ev = held_out ? *r.test : *r.train;
    fmt::print("{:<16} {:>3} {:9.3f} {:9.3f} {:9.3f} {:9.3f} {:+9.3f} {:9.3f} {:11.3f}{}\n",
               r.layout.name, r.layout.size(), 100 * ev.current.mean_abs, 100 * ev.current.rms,
               100 * ev.current.max_abs, 100 * ev.current.p95, 100 * ev.current.bias,
               100 * ev.current.scatter, 100 * ev.capacity.max_abs,
               r.feasible ? "" : "  (infeasible)");
  }
  for (std::size_t i = 0; i < reports.size() && i < quoted.size(); ++i) {
    if (!quoted[i].empty())
      fmt::print("{}: quoted in its layouts file as {}\n", reports[i].layout.name, quoted[i]);
  }
  for (const auto& g : groups) {
    const auto& st = g.study;
    fmt::print(
        "{}: {} draws, {} |e| P5 {:.3f} %, median {:.3f} %, P95 {:.3f} % (best {:.3f} %, worst "
        "{:.3f} %)\n",
        g.name, st.values.size(), a.run.objective, 100 * st.p5, 100 * st.median, 100 * st.p95,
        100 * st.values.front(), 100 * st.values.back());
  }
  return kExitOk;
}

}  // namespace

void add_evaluate_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("evaluate", "Volume error of given layouts and heuristics");
  auto args = std::make_shared<EvaluateArgs>();
  cmd->add_option("surfaces", args->surfaces,
                  "Surface or snapshot files (.h5) of the runs to judge on")
      ->required();
  cmd->add_option("--train", args->train,
                  "Fit learned estimators on these runs (the others are held out)");
  cmd->add_option(
         "--layout", args->layouts,
         "layouts.json, 1/6D, 1/6D-across, 1/6D-away, 1/6D-pair, 1/6D-pair-across, center, "
         "thesis-3, thesis-18 or random:N (repeatable)")
      ->check(random_layout_limit());
  cmd->add_option("--sensors", args->sensors, "Sensor count (or range) of random:N layouts")
      ->check(sensor_count_limit())
      ->capture_default_str();
  add_run_settings_options(
      *cmd, args->run,
      {.mount = true, .robust = true, .seed_help = "Seed of noise and random layouts"});
  cmd->add_option("--frame", args->frame,
                  "gate: theta from each discharge's gate; absolute: as simulated (a layouts "
                  "file's own frame wins)")
      ->capture_default_str();
  args->cmd = cmd;
  cmd->add_flag("--json", args->json, "Machine-readable output");
  cmd->add_flag("--per-snapshot", args->per_snapshot, "Include every snapshot's error in the JSON");
  cmd->callback([&action, args] { action = [args] { return run_evaluate(*args); }; });
}

}  // namespace silosense::app
