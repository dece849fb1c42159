// silosense inventory: plant level readings to volume and tonnes with a 90 % band, from a layout
// and the error models `silosense optimize -o` wrote beside it (docs/inventory.md).
#include <fmt/core.h>
#include <fmt/format.h>

#include "command.h"
#include "number_options.h"
#include "silosense/inventory/inventory.h"
#include "silosense/io/atomic_file.h"
#include "silosense/report/inventory_figure.h"

namespace silosense::app {
namespace {

struct InventoryArgs {
  std::string layouts;
  std::string name;
  std::string errors;
  std::string readings;
  std::string silo;
  std::string output;
  std::string json;
  std::string plot;
  double rest_rate_percent_per_hour = 0.5;
  inventory::InventoryOptions options;
  bool quiet = false;
};

int run_inventory(InventoryArgs& a) {
  a.options.rest_rate_per_hour = a.rest_rate_percent_per_hour / 100.0;
  a.options.check("--band/--rest-rate").throw_if_any();
  const optimize::LayoutDocument doc = optimize::read_layout_document(a.layouts);
  const std::size_t index = inventory::pick_layout(doc, a.name, a.layouts);
  const optimize::Layout& layout = doc.layouts[index];
  const std::string errors = a.errors.empty() ? optimize::error_models_path(a.layouts) : a.errors;
  for (const auto& [option, path] :
       {std::pair{"-o", a.output}, {"--json", a.json}, {"--plot", a.plot}})
    io::refuse_output_over_input(path, option, {a.layouts, errors, a.readings, a.silo});
  io::refuse_output_over_input(a.json, "--json", {a.output});
  const std::vector<optimize::ErrorModel> models = optimize::read_error_models(errors);
  const optimize::ErrorModel* model = nullptr;
  for (const auto& m : models)
    if (m.layout == layout.name) model = &m;
  if (!model)
    throw io::InputError(
        fmt::format("{}: holds no error model of layout '{}'; give the "
                    ".errors.json that `silosense optimize -o {}` wrote",
                    errors, layout.name, a.layouts));
  const inventory::SiloFile silo = inventory::read_silo_file(a.silo);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < layout.size(); ++i) names.push_back(optimize::sensor_name(i));
  const inventory::ReadingsFile readings = inventory::read_readings(a.readings, names);
  inventory::Inventory inv =
      inventory::compute_inventory(doc, index, *model, silo, readings, a.options);
  inv.layouts_path = a.layouts;
  inv.models_path = errors;
  // Every output whole or not at all; the plot last, as it needs gnuplot.
  if (!a.output.empty())
    io::write_file_atomically(a.output, inventory::inventory_csv(inv), "the inventory");
  if (!a.json.empty())
    io::write_file_atomically(a.json, inventory::inventory_json_text(inv), "the inventory");
  if (!a.plot.empty()) report::write_inventory_plot(inv, a.plot);
  if (a.quiet) return kExitOk;

  std::size_t estimated = 0, degraded = 0;
  for (const auto& r : inv.rows) {
    estimated += r.estimated;
    degraded += r.estimated && !r.dropped.empty();
  }
  fmt::print("Inventory of {} from {} ({} instants), layout {} ({} sensors), estimator {}\n",
             silo.path, readings.path, inv.rows.size(), inv.layout, layout.size(), inv.estimator);
  fmt::print(
      "  material {} at {} density; {:.0f} % band from the residuals of {} simulated members",
      inv.solid.name, inv.density == inventory::DensityModel::kJanssen ? "Janssen" : "constant",
      100 * a.options.band, inv.model_members);
  if (inv.optimism_factor > 1.0)
    fmt::print(", residuals x{:.2f} (the layout's cross-validated error over its residuals' own)",
               inv.optimism_factor);
  fmt::print("\n  {} of {} instants estimated, {} with fewer sensors\n", estimated, inv.rows.size(),
             degraded);
  for (auto it = inv.rows.rbegin(); it != inv.rows.rend(); ++it) {
    if (!it->estimated) continue;
    fmt::print("  latest: {}  {:.3f} t ({:.3f} to {:.3f} t), {:.4g} m3, {:.1f} % full, {}\n",
               it->instant.text, it->mass_kg / 1000, it->mass_lo_kg / 1000, it->mass_hi_kg / 1000,
               it->volume_m3, 100 * it->fill_fraction, optimize::bed_state_name(it->state));
    break;
  }
  for (const auto& e : inv.events)
    fmt::print("  {:<12} {} from {} to {} ({} instants)\n", e.kind, e.what,
               inv.rows[e.first].instant.text, inv.rows[e.last].instant.text, e.last - e.first + 1);
  if (!a.output.empty()) fmt::print("inventory written to {}\n", a.output);
  return kExitOk;
}

}  // namespace

void add_inventory_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand(
      "inventory", "Plant readings to volume and tonnes with a 90 % band (docs/inventory.md)");
  auto args = std::make_shared<InventoryArgs>();
  cmd->add_option("--layout", args->layouts, "layouts.json written by silosense optimize -o")
      ->required();
  cmd->add_option("--name", args->name,
                  "Layout installed (default: the chosen optimized-kN, else the first)");
  cmd->add_option("--errors", args->errors,
                  "Error models (default: LAYOUTS.errors.json beside the layouts file)");
  cmd->add_option("--readings", args->readings,
                  "Readings CSV: timestamp,sensor,distance_UNIT or level_UNIT")
      ->required();
  cmd->add_option("--silo", args->silo, "Silo file (TOML): geometry, mounts, material")->required();
  cmd->add_option("-o,--output", args->output, "Write the inventory CSV here");
  cmd->add_option("--json", args->json, "Write the inventory JSON (rows, events, settings) here");
  cmd->add_option("--plot", args->plot, "Draw mass against time with its band (PNG, gnuplot)");
  cmd->add_option("--band", args->options.band, "Central probability of the band")
      ->check(number_in({0.0, 1.0, true, "", "a probability, e.g. 0.9"}))
      ->capture_default_str();
  cmd->add_option("--rest-rate", args->rest_rate_percent_per_hour,
                  "At rest below this change, per cent of capacity per hour")
      ->check(number_in({0.0, 10000.0, false, "%/h", "of capacity per hour"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing");
  cmd->callback([&action, args] { action = [args] { return run_inventory(*args); }; });
}

}  // namespace silosense::app
