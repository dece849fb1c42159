#include "command.h"

namespace silosense::app {

void add_import_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("import", "Fit material parameters to measured data");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("import", "2"); }; });
}

}  // namespace silosense::app
