#include "command.h"

namespace silosense::app {

void add_optimize_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("optimize", "Search sensor count and positions for the least volume error");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("optimize", "6"); }; });
}

}  // namespace silosense::app
