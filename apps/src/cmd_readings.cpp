// silosense readings: synthetic plant readings from one DEM member, as the layout's sensors hung
// in the plant's silo would log them, with the true volume of each instant beside them
// (docs/inventory.md, "Synthetic readings"). To test `silosense inventory` end to end and to
// show a user what their plant would log, faults included.
#include <fmt/core.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "command.h"
#include "run_settings_options.h"
#include "silosense/inventory/inventory.h"
#include "silosense/inventory/mounts.h"
#include "silosense/inventory/readings.h"
#include "silosense/inventory/silo_file.h"
#include "silosense/inventory/synthesize.h"
#include "silosense/io/atomic_file.h"
#include "silosense/optimize/layout_file.h"
#include "silosense/optimize/member_set.h"
#include "silosense/optimize/run_settings.h"
#include "silosense/surface/surface_file.h"

namespace silosense::app {
namespace {

// The surface file's discharge gate may differ from the silo file's by this much [deg].
constexpr double kGateToleranceDeg = 1.0;

struct ReadingsArgs {
  std::string layouts;
  std::string name;
  std::string surfaces;
  std::string silo;
  std::string output;
  std::string truth;
  std::string kind = "distance";
  std::optional<double> noise_m;
  std::string start = "2026-01-01T00:00:00Z";
  std::vector<std::string> die;
  std::vector<std::string> stick;
  inventory::SynthesisOptions options;
};

// The sensor model as the layout file's settings describe it (else the layout's model name and
// the optimizer's defaults).
surface::SensorSpec sensor_model(const optimize::LayoutDocument& doc,
                                 const optimize::Layout& layout) {
  const optimize::RunSettings s = doc.header.settings.value_or(optimize::RunSettings{});
  surface::SensorSpec model;
  model.type = surface::parse_sensor_type(doc.header.settings ? s.sensor : layout.sensor_model);
  model.footprint_radius_m = s.footprint_radius_m;
  model.beam_half_angle_rad = s.beam_half_angle_deg * std::numbers::pi / 180.0;
  return model;
}

// The surfaces are in their run's silo frame, the mounts in the plant's: the two agree when the
// discharge gates point the same way.
void check_surfaces(const std::string& path, const std::vector<io::HeightField>& fields,
                    const inventory::SiloFile& silo) {
  io::Problems p;
  if (fields.empty()) p.add(fmt::format("{}: the surface file holds no frames", path));
  const double radius = fields.empty() ? 0.0 : fields.front().silo_radius_m;
  if (!fields.empty() && std::abs(2.0 * radius - silo.diameter_m) > 1e-3) {
    p.add(
        fmt::format("{}: the run's silo has diameter {} m, {} says {} m; give a member of this "
                    "silo",
                    path, 2.0 * radius, silo.diameter_where, silo.diameter_m));
  }
  if (const auto geometry = surface::read_surface_silo(path)) {
    const io::Gate* g = optimize::discharge_gate(*geometry);
    if (g && std::hypot(g->center_x_m, g->center_y_m) >= optimize::kCentreGateFraction * radius) {
      const double gate_deg = std::atan2(g->center_y_m, g->center_x_m) * 180.0 / std::numbers::pi;
      const double off = std::remainder(gate_deg - silo.gate_theta_deg, 360.0);
      if (std::abs(off) > kGateToleranceDeg) {
        p.add(fmt::format(
            "{}: the run's discharge gate '{}' is at theta = {:.2f} deg, but {} has "
            "[silo] gate_theta_deg = {}; set gate_theta_deg = {:.2f} (the surfaces are in the "
            "run's frame) or give a member discharged through this silo's gate",
            path, g->name, gate_deg, silo.path, silo.gate_theta_deg, gate_deg));
      }
    }
  }
  p.throw_if_any();
}

int run_readings(ReadingsArgs& a) {
  inventory::SynthesisOptions& o = a.options;
  o.noise_m = a.noise_m;
  if (a.kind != "distance" && a.kind != "level")
    throw io::InputError(fmt::format("--kind {}: expected distance or level", a.kind));
  o.kind = a.kind == "level" ? inventory::ReadingKind::kLevel : inventory::ReadingKind::kDistance;
  o.start_s = inventory::parse_iso8601(a.start, "--start", &o.zoned);
  for (const std::string& d : a.die)
    o.die.push_back(inventory::parse_sensor_fault(d, "--die", false));
  for (const std::string& s : a.stick)
    o.stick.push_back(inventory::parse_sensor_fault(s, "--stick", true));

  for (const auto& [option, path] : {std::pair{"-o", a.output}, {"--truth", a.truth}})
    io::refuse_output_over_input(path, option, {a.layouts, a.surfaces, a.silo});
  if (!a.truth.empty()) io::refuse_output_over_input(a.truth, "--truth", {a.output});
  const optimize::LayoutDocument doc = optimize::read_layout_document(a.layouts);
  const optimize::Layout& layout = doc.layouts[inventory::pick_layout(doc, a.name, a.layouts)];
  const inventory::SiloFile silo = inventory::read_silo_file(a.silo);
  const std::vector<inventory::Mount> mounts =
      inventory::resolve_mounts(layout, doc.header.frame, silo);
  const std::vector<io::HeightField> fields = surface::read_surface_file(a.surfaces);
  check_surfaces(a.surfaces, fields, silo);

  const inventory::SyntheticReadings r =
      inventory::synthesize_readings(fields, mounts, sensor_model(doc, layout), silo.height_m, o);
  io::write_file_atomically(a.output, inventory::readings_csv(r), "the readings file");
  if (!a.truth.empty())
    io::write_file_atomically(a.truth, inventory::truth_csv(r), "the truth file");
  fmt::print("{}: {} readings of layout '{}' ({} sensors, {} frames, {}_{}){}\n", a.output,
             r.rows.size(), layout.name, mounts.size(), r.frames.size(), a.kind, o.unit,
             a.truth.empty() ? "" : fmt::format("; true volumes in {}", a.truth));
  return kExitOk;
}

}  // namespace

void add_readings_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand(
      "readings", "Synthetic plant readings of a layout's sensors over one DEM member");
  auto args = std::make_shared<ReadingsArgs>();
  inventory::SynthesisOptions& o = args->options;
  cmd->add_option("--layout", args->layouts, "layouts.json (positions in its frame)")->required();
  cmd->add_option("--name", args->name,
                  "Layout to hang (default: the chosen optimized-kN, else the first)");
  cmd->add_option("--surfaces", args->surfaces, "Surface file of one member (SURFACES.h5)")
      ->required();
  cmd->add_option("--silo", args->silo, "The plant's silo file (SILO.toml)")->required();
  cmd->add_option("-o,--output", args->output, "Readings file to write (READINGS.csv)")->required();
  cmd->add_option("--truth", args->truth,
                  "Also write the true volume and the faults of each instant (TRUTH.csv)");
  cmd->add_option("--kind", args->kind, "What the device reports: distance or level")
      ->capture_default_str();
  cmd->add_option("--unit", o.unit, "Its unit: m, cm, mm, ft, in")->capture_default_str();
  cmd->add_option("--noise", args->noise_m,
                  "1-sigma noise of every sensor [m] (default: the silo file's per sensor)")
      ->check(number_in(length_rule()));
  cmd->add_option("--resolution", o.resolution_m, "Device quantum [m]")
      ->check(number_in(length_rule()))
      ->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed of noise and faults")
      ->check(non_negative_integer())
      ->capture_default_str();
  cmd->add_option("--start", args->start, "Plant time of the first frame (ISO 8601)")
      ->capture_default_str();
  cmd->add_option("--time-scale", o.time_scale, "Plant seconds per DEM second")
      ->check(number_in({0.0, 1e9, true, "", "plant seconds per DEM second"}))
      ->capture_default_str();
  cmd->add_option("--die", args->die,
                  "NAME@FRACTION: the sensor writes no row after that fraction of the frames");
  cmd->add_option("--stick", args->stick,
                  "NAME@FRACTION[:LENGTH]: the sensor repeats its last value from there, for "
                  "LENGTH frames or to the end");
  cmd->add_option("--spikes", o.spikes,
                  "Single-reading spikes on random readings, half roof reflections, half dust")
      ->check(integer_in(0, 1000000))
      ->capture_default_str();
  cmd->add_option("--drop-rows", o.drop_rows, "Fraction of rows removed at random")
      ->check(number_in({0.0, 1.0, false, "", "a fraction"}))
      ->capture_default_str();
  cmd->callback([&action, args] { action = [args] { return run_readings(*args); }; });
}

}  // namespace silosense::app
