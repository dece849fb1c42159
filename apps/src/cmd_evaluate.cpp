#include "command.h"

namespace silosense::app {

void add_evaluate_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("evaluate", "Volume error of given layouts and heuristics");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("evaluate", "6"); }; });
}

}  // namespace silosense::app
