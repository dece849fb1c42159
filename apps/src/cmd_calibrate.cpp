// silosense calibrate CALIBRATION.toml -o DIR: fits material parameters of a silo scenario to a
// measured discharge rate, surface levels or angle of repose (NLopt, derivative-free). Every
// evaluation goes to DIR/evaluations.csv as it finishes; --resume replays that log.
#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "command.h"
#include "run_settings_options.h"
#include "silosense/calibrate/calibrator.h"
#include "silosense/calibrate/silo_evaluator.h"
#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"

namespace silosense::app {
namespace {

namespace fs = std::filesystem;

struct CalibrateArgs {
  std::string config;
  std::string output;
  int threads = 0;
  bool resume = false;
  bool keep_runs = false;
  bool quiet = false;
};

std::string summary_json(const calibrate::CalibrationSpec& spec,
                         const calibrate::CalibrationResult& r) {
  nlohmann::ordered_json out{{"calibration", spec.path},
                             {"scenario", spec.scenario_path},
                             {"target", calibrate::to_string(spec.target.kind)},
                             {"algorithm", spec.algorithm},
                             {"termination", r.termination},
                             {"evaluations", r.evaluations.size()},
                             {"replayed", r.replayed}};
  if (r.best >= 0) {
    const auto& b = r.evaluations[static_cast<std::size_t>(r.best)];
    out["best_evaluation"] = b.index;
    nlohmann::ordered_json fitted = nlohmann::ordered_json::object();
    for (std::size_t k = 0; k < spec.parameters.size(); ++k)
      fitted[spec.parameters[k].name] = b.parameters[k];
    out["fitted"] = std::move(fitted);
    out["measured"] = b.measured;
    out["misfit"] = b.misfit;
  }
  out["log"] = "evaluations.csv";
  return io::json_text(out);
}

const char* unit_of(calibrate::Target::Kind k) {
  switch (k) {
    case calibrate::Target::Kind::kDischargeRate:
      return "kg/s";
    case calibrate::Target::Kind::kSurfaceLevels:
      return "m RMS";
    case calibrate::Target::Kind::kAngleOfRepose:
      return "deg";
  }
  return "";
}

int run_calibrate(const CalibrateArgs& a) {
  const auto spec = calibrate::read_calibration_spec(a.config);
  const fs::path dir(a.output);
  const fs::path log = dir / "evaluations.csv";
  std::vector<calibrate::Evaluation> previous;
  if (fs::exists(log)) {
    if (!a.resume)
      throw io::InputError(
          fmt::format("{} exists: pass --resume to continue that calibration, or "
                      "choose another -o folder",
                      log.string()));
    previous = calibrate::read_log(log.string(), spec);
  } else if (a.resume && !a.quiet) {
    fmt::print(stderr, "note: --resume: no {} yet; starting a new calibration\n", log.string());
  }
  fs::create_directories(dir / "runs");
  // Rewrite the log with the rows that will be replayed (a row cut short is dropped).
  {
    std::ofstream os(log, std::ios::trunc);
    os << calibrate::log_header(spec);
    for (const auto& e : previous) os << calibrate::log_row(e);
    if (!os) throw io::InputError(fmt::format("{}: cannot write (-o)", log.string()));
  }
  const char* unit = unit_of(spec.target.kind);
  auto print = [&](const calibrate::Evaluation& e, const char* how) {
    if (a.quiet) return;
    std::string values;
    for (std::size_t k = 0; k < spec.parameters.size(); ++k)
      values +=
          fmt::format("{}{} = {:.4g}", k ? ", " : "", spec.parameters[k].name, e.parameters[k]);
    fmt::print(stderr,
               "[calibrate] {} {:3d}: {} -> measured {:.4g} {}, misfit {:.4g} ({:.1f} s){}\n", how,
               e.index, values, e.measured, unit, e.misfit, e.wall_time_s,
               e.status == "ok" ? "" : " " + e.status);
    std::fflush(stderr);
  };
  for (const auto& e : previous) print(e, "replayed");
  const calibrate::SiloEvaluator evaluator(spec, (dir / "runs").string(), a.threads, a.keep_runs);
  const auto result = calibrate::run_calibration(
      spec, previous, [&](int i, const std::vector<double>& p) { return evaluator(i, p); },
      [&](const calibrate::Evaluation& e) {
        std::ofstream os(log, std::ios::app);
        os << calibrate::log_row(e);
        print(e, "evaluation");
      });
  {
    std::ofstream os(dir / "calibration.json", std::ios::trunc);
    os << summary_json(spec, result);
  }
  if (!a.keep_runs) {
    std::error_code ec;
    fs::remove(dir / "runs", ec);
  }
  if (result.best < 0) {
    fmt::print("calibration stopped before any evaluation ({})\n", result.termination);
    return kExitFailure;
  }
  const auto& b = result.evaluations[static_cast<std::size_t>(result.best)];
  std::string fitted;
  for (std::size_t k = 0; k < spec.parameters.size(); ++k)
    fitted += fmt::format("{}{} = {:.4g}", k ? ", " : "", spec.parameters[k].name, b.parameters[k]);
  fmt::print(
      "calibrated {} by {} ({}; {} evaluations, {} replayed from the log): {}; measured "
      "{:.4g} {}, misfit {:.4g} (evaluation {})\n",
      calibrate::to_string(spec.target.kind), spec.algorithm, result.termination,
      result.evaluations.size(), result.replayed, fitted, b.measured, unit, b.misfit, b.index);
  fmt::print("-> {}, {}\n", log.string(), (dir / "calibration.json").string());
  return kExitOk;
}

}  // namespace

void add_calibrate_command(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<CalibrateArgs>();
  auto* cmd = app.add_subcommand(
      "calibrate",
      "Fit material parameters (particle_friction, wall_friction, damping_ratio, "
      "rolling_resistance) of a silo scenario to a measured discharge rate, surface levels at lid "
      "points, or an angle of repose, with NLopt (bobyqa, cobyla, neldermead). Each evaluation "
      "reruns the silo; all are logged in DIR/evaluations.csv (see docs/validation.md).");
  cmd->add_option("calibration", args->config, "calibration TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output,
                  "folder for evaluations.csv and calibration.json (created)")
      ->required();
  cmd->add_flag("--resume", args->resume,
                "continue the calibration logged in the folder: logged evaluations are replayed, "
                "not rerun");
  cmd->add_flag("--keep-runs", args->keep_runs, "keep each evaluation's snapshot file in DIR/runs");
  add_dem_threads_option(*cmd, args->threads, "OpenMP threads per run");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress lines");
  cmd->callback([&action, args] { action = [args] { return run_calibrate(*args); }; });
}

}  // namespace silosense::app
