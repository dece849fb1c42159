// silosense demo: the whole chain on the embedded small presets. Each stage runs as a child
// `silosense` process with the same arguments a user would type, so the demo exercises exactly
// the command line it documents (and prints those commands).
#include <fmt/core.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "command.h"
#include "embedded_scenarios.h"
#include "run_settings_options.h"
#include "silosense/io/errors.h"

namespace silosense::app {

namespace {
namespace fs = std::filesystem;

struct DemoArgs {
  std::string out = "silosense-demo";
  int threads = 0;
  int max_sensors = 4;
};

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs `silosense ARGS...`; a failing stage stops the demo with its exit code.
void stage(const std::string& title, const std::vector<std::string>& args, int& step) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  std::string cmd = quote(self);
  std::string shown = "silosense";
  for (const auto& a : args) {
    cmd += " " + quote(a);
    shown += " " + a;
  }
  fmt::print("\n== step {}: {}\n$ {}\n", ++step, title, shown);
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
    throw io::RuntimeFailure(
        fmt::format("demo step {} ({}) failed with exit code {}; its "
                    "messages are above",
                    step, title, code));
  }
  fmt::print("   ({:.1f} s)\n", s);
}

int run_demo(const DemoArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path out = fs::absolute(a.out);
  for (const char* sub : {"scenarios", "runs", "surfaces"}) fs::create_directories(out / sub);
  std::vector<std::string> runs, surfaces;
  int step = 0;
  const std::string threads = std::to_string(a.threads);
  for (const auto& sc : embedded_scenarios()) {
    const fs::path toml = out / "scenarios" / (std::string(sc.name) + ".toml");
    std::ofstream(toml) << sc.text;
    const std::string run = (out / "runs" / (std::string(sc.name) + ".h5")).string();
    stage(fmt::format("fill, settle and discharge {}", sc.name),
          {"simulate", toml.string(), "-o", run, "--threads", threads}, step);
    const std::string surf = (out / "surfaces" / (std::string(sc.name) + ".h5")).string();
    stage(fmt::format("free surface and true volume of every frame of {}", sc.name),
          {"volume", run, "-o", surf}, step);
    runs.push_back(run);
    surfaces.push_back(surf);
  }
  // Train on the centre and side discharges, each also presented at four gate angles; judge on
  // the held-out discharge (another fill and another gate position).
  const std::string holdout = surfaces.back();
  std::vector<std::string> train(surfaces.begin(), surfaces.end() - 1);
  const std::string layouts = (out / "layouts.json").string();
  std::vector<std::string> evaluate = {"evaluate"};
  evaluate.insert(evaluate.end(), surfaces.begin(), surfaces.end());
  for (const char* l : {"1/6D", "1/6D-pair", "center", "thesis-3", "thesis-18"}) {
    evaluate.push_back("--layout");
    evaluate.push_back(l);
  }
  stage("the rules of thumb on every discharge", evaluate, step);
  std::vector<std::string> optimize = {"optimize"};
  optimize.insert(optimize.end(), train.begin(), train.end());
  for (const auto& x :
       std::vector<std::string>{"--test", holdout, "--sensors", fmt::format("1-{}", a.max_sensors),
                                "--gate-angle-count", "4", "-o", layouts})
    optimize.push_back(x);
  stage(fmt::format("optimal layouts for 1 to {} sensors", a.max_sensors), optimize, step);
  std::vector<std::string> report = {"report"};
  report.insert(report.end(), runs.begin(), runs.end());
  for (const auto& x :
       std::vector<std::string>{"--layouts", layouts, "-o", (out / "report").string()})
    report.push_back(x);
  stage("the error report", report, step);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("\ndemo finished in {:.0f} s. Report: {}\n", s,
             (out / "report" / "index.html").string());
  return kExitOk;
}
}  // namespace

void add_demo_command(CLI::App& app, CommandAction& action) {
  auto args = std::make_shared<DemoArgs>();
  auto* cmd = app.add_subcommand(
      "demo",
      "Run the whole chain on the embedded small scenarios (centre and side discharge and a "
      "held-out side discharge): simulate, volume, evaluate the rules of thumb, optimize 1-4 "
      "sensors, report");
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  add_dem_threads_option(*cmd, args->threads, "DEM threads of the simulate steps");
  cmd->add_option("--max-sensors", args->max_sensors, "Largest sensor count searched")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->callback([&action, args] { action = [args] { return run_demo(*args); }; });
}

}  // namespace silosense::app
