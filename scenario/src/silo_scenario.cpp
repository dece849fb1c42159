#include "silosense/scenario/scenario.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::scenario {

SiloScenario parse_silo_scenario(const std::string& text, const std::string& path) {
  const auto doc = io::parse_toml_text(text, path);
  io::Problems problems;
  io::TableReader root(doc.root, doc.path, "", problems);
  SiloScenario s;
  s.text = doc.text;
  s.name = root.string("name", "silo");
  s.system.run = read_run_settings(root);
  s.system.materials = read_materials(root);
  std::vector<std::string> names;
  for (const auto& m : s.system.materials) names.push_back(m.name);
  s.silo = parse_silo_spec(root, names);
  root.finish();
  problems.throw_if_any();
  return s;
}

}  // namespace silosense::scenario
