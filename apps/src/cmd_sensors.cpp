#include "command.h"

namespace silosense::app {

void add_sensors_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("sensors", "Simulated sensor readings over the frames of a run");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("sensors", "5"); }; });
}

}  // namespace silosense::app
