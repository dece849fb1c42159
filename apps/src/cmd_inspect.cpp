#include "command.h"

namespace silosense::app {

void add_inspect_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("inspect", "Fit material parameters to measured data");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("inspect", "2"); }; });
}

}  // namespace silosense::app
