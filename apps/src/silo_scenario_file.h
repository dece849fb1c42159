#pragma once
// A silo scenario read from its file for the commands that need one beside a run (export,
// import): InputError naming the file when it has no [silo] table.
#include <string>

#include "silosense/scenario/silo_run.h"

namespace silosense::app {

scenario::SiloScenario read_silo_scenario(const std::string& path, const std::string& option);

}  // namespace silosense::app
