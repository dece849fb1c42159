#pragma once
// Each subcommand lives in its own file and registers itself on the CLI11 app. The callback
// returns the process exit code: 0 ok, 1 runtime failure, 2 bad input or usage.
#include <CLI/CLI.hpp>
#include <functional>
#include <memory>

namespace silosense::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;

// Set by the subcommand that ran; main() returns it.
using CommandAction = std::function<int()>;

void add_simulate_command(CLI::App& app, CommandAction& action);
void add_volume_command(CLI::App& app, CommandAction& action);
void add_sensors_command(CLI::App& app, CommandAction& action);
void add_optimize_command(CLI::App& app, CommandAction& action);
void add_evaluate_command(CLI::App& app, CommandAction& action);
void add_report_command(CLI::App& app, CommandAction& action);
void add_demo_command(CLI::App& app, CommandAction& action);
void add_import_command(CLI::App& app, CommandAction& action);
void add_inspect_command(CLI::App& app, CommandAction& action);
void add_calibrate_command(CLI::App& app, CommandAction& action);
void add_ensemble_command(CLI::App& app, CommandAction& action);
void add_inventory_command(CLI::App& app, CommandAction& action);
void add_readings_command(CLI::App& app, CommandAction& action);
void add_export_command(CLI::App& app, CommandAction& action);
void add_flow_command(CLI::App& app, CommandAction& action);

// For a subcommand whose issue has not landed: says so on stderr, returns kExitFailure.
int not_yet_available(const char* command, const char* issue);

}  // namespace silosense::app
