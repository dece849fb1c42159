#pragma once
#include "command.h"

namespace silosense::app {
// Runs a command, turning silosense's error kinds into stderr lines and exit codes.
int run_guarded(const CommandAction& action);
}  // namespace silosense::app
