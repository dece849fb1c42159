#include "command.h"

namespace silosense::app {

void add_report_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("report", "Error report (HTML, Markdown, CSV/JSON)");
  cmd->allow_extras();
  cmd->callback([&action] { action = [] { return not_yet_available("report", "7"); }; });
}

}  // namespace silosense::app
