#include "command.h"

namespace silosense::app {

void add_volume_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("volume", "Free surface and reference volume of every frame of a run");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("volume", "5"); }; });
}

}  // namespace silosense::app
