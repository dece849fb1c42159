#include "command.h"

namespace silosense::app {

void add_demo_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("demo", "Run the whole chain on the embedded small scenarios");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("demo", "7"); }; });
}

}  // namespace silosense::app
