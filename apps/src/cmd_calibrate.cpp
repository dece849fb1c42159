#include "command.h"

namespace silosense::app {

void add_calibrate_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("calibrate", "Fit material parameters to measured data");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("calibrate", "9"); }; });
}

}  // namespace silosense::app
