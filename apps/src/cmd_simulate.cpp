#include "command.h"

namespace silosense::app {

void add_simulate_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("simulate", "Simulate a scenario with the DEM engine and write a snapshot file");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("simulate", "3"); }; });
}

}  // namespace silosense::app
