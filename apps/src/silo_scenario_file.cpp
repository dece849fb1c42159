#include "silo_scenario_file.h"

#include <fmt/core.h>

#include "silosense/io/errors.h"
#include "silosense/io/toml_reader.h"

namespace silosense::app {

scenario::SiloScenario read_silo_scenario(const std::string& path, const std::string& option) {
  const auto doc = io::parse_toml_file(path);
  if (!doc.root.contains("silo"))
    throw io::InputError(fmt::format(
        "{} {}: not a silo scenario (no [silo] table); give the scenario the run was made from",
        option, path));
  return scenario::parse_silo_scenario(doc.text, doc.path);
}

}  // namespace silosense::app
