// silosense volume: per frame the free surface and the reference volume of a run, optionally
// written as a surface file (the optimizer's input) and as PLY meshes for ParaView.
#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "number_options.h"
#include "silosense/io/atomic_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/surface/frame_volume.h"
#include "silosense/surface/mesh_export.h"
#include "silosense/surface/surface_file.h"

namespace silosense::app {
namespace {

struct VolumeArgs {
  std::string run;
  std::string output;
  std::string mesh_dir;
  bool json = false;
  surface::VolumeOptions options;  // grid spacing and smoothing scale bound to the options
  bool keep_in_flight = false;
  bool ignore_outside = false;
};

nlohmann::ordered_json frame_json(const std::string& name, const std::string& stage,
                                  const surface::FrameVolume& v) {
  return {{"frame", name},
          {"time_s", v.time_s},
          {"stage", stage.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(stage)},
          {"tin_volume_m3", v.tin_volume_m3},
          {"envelope_volume_m3", v.envelope_volume_m3},
          {"smoothed_volume_m3", v.smoothed_volume_m3},
          {"smoothing_scale_m", v.smoothing_scale_m},
          {"particle_volume_m3", v.particle_volume_m3},
          {"solid_volume_m3", v.solid_volume_m3},
          {"porosity", v.porosity},
          {"porosity_note", v.porosity_note.empty() ? nlohmann::ordered_json()
                                                    : nlohmann::ordered_json(v.porosity_note)},
          {"measurement_spheres", v.measurement_spheres},
          {"fill_fraction", v.fill_fraction},
          {"surface_min_m", v.heights.min_m},
          {"surface_max_m", v.heights.max_m},
          {"surface_mean_m", v.heights.mean_m},
          {"surface_std_m", v.heights.std_m},
          {"particles_used", v.bed.used},
          {"particles_below_floor", v.bed.below_floor},
          {"particles_in_flight", v.bed.in_flight},
          {"particles_outside", v.bed.outside_wall}};
}

int run_volume(const VolumeArgs& a) {
  io::refuse_output_over_input(a.output, "-o", {a.run});
  const io::SnapshotReader reader(a.run);
  const io::RunInfo& info = reader.info();
  if (!info.silo) {
    throw io::InputError(
        fmt::format("{}: no silo geometry (/silo); the volume inside the wall "
                    "needs the silo radius and floor height",
                    a.run));
  }
  surface::VolumeOptions options = a.options;
  if (a.keep_in_flight) options.bed.exclude_in_flight = false;
  if (a.ignore_outside) options.bed.reject_outside = false;

  std::unique_ptr<surface::SurfaceWriter> writer;
  if (!a.output.empty())
    writer =
        std::make_unique<surface::SurfaceWriter>(a.output, info.scenario_name, a.run, info.silo);
  if (!a.mesh_dir.empty()) std::filesystem::create_directories(a.mesh_dir);

  // With --json the document is printed once every frame is measured.
  nlohmann::ordered_json doc{{"run", a.run},
                             {"scenario", info.scenario_name},
                             {"silo_radius_m", info.silo->radius_m},
                             {"silo_height_m", info.silo->height_m},
                             {"frames", nlohmann::ordered_json::array()}};
  if (!a.json) {
    fmt::print("{}: scenario '{}', silo radius {:g} m, {} frames\n", a.run, info.scenario_name,
               info.silo->radius_m, reader.frame_count());
    fmt::print("{:>8} {:>9} {:>12} {:>12} {:>12} {:>8} {:>7} {:>8} {:>8} {:>8} {:>8}\n", "frame",
               "time_s", "tin_m3", "envelope_m3", "particle_m3", "poros.", "fill_%", "min_m",
               "max_m", "mean_m", "std_m");
  }
  std::vector<std::string> unmeasured;  // frames without a porosity
  std::string first_note;
  for (std::size_t i = 0; i < reader.frame_count(); ++i) {
    const std::string& name = reader.frames()[i].name;
    const io::Frame frame = reader.frame(i);  // its errors name the file and the frame
    surface::FrameSurface s;
    try {
      s = surface::analyse_frame(frame, info, options);
    } catch (const io::InputError& e) {
      std::vector<std::string> lines;
      for (const auto& p : e.problems())
        lines.push_back(fmt::format("{} frame {}: {}", a.run, name, p));
      throw io::InputError(lines);
    }
    s.field.frame_name = name;
    s.field.stage = frame.stage;
    const surface::FrameVolume& v = s.volume;
    if (writer) writer->write_frame(s.field, v);
    if (!a.mesh_dir.empty()) {
      surface::write_ply(
          (std::filesystem::path(a.mesh_dir) / fmt::format("frame_{}.ply", name)).string(), s.mesh,
          info.silo->floor_z_m);
    }
    if (a.json) {
      doc["frames"].push_back(frame_json(name, frame.stage, v));
    } else {
      // Without a porosity the particle-based volume is unknown: "-", and a note below says why.
      const auto or_dash = [](double x, const char* spec) {
        return std::isnan(x) ? std::string("-") : fmt::format(fmt::runtime(spec), x);
      };
      fmt::print(
          "{:>8} {:>9.4f} {:>12.6g} {:>12.6g} {:>12} {:>8} {:>7.2f} {:>8.4f} {:>8.4f} "
          "{:>8.4f} {:>8.4f}\n",
          name, v.time_s, v.tin_volume_m3, v.envelope_volume_m3,
          or_dash(v.particle_volume_m3, "{:.6g}"), or_dash(v.porosity, "{:.4f}"),
          100.0 * v.fill_fraction, v.heights.min_m, v.heights.max_m, v.heights.mean_m,
          v.heights.std_m);
      if (!v.porosity_note.empty()) {
        if (unmeasured.empty()) first_note = v.porosity_note;
        unmeasured.push_back(name);
      }
    }
  }
  if (writer) writer->close();
  if (!unmeasured.empty())
    fmt::print("particle_m3, poros.: - in {} of {} frames ({}{}): {} (frame {})\n",
               unmeasured.size(), reader.frame_count(), unmeasured.front(),
               unmeasured.size() > 1 ? " to " + unmeasured.back() : std::string(), first_note,
               unmeasured.front());
  if (a.json)
    fmt::print("{}", io::json_text(doc));
  else if (writer)
    fmt::print("surface file: {} ({} frames)\n", a.output, writer->frame_count());
  return kExitOk;
}

}  // namespace

void add_volume_command(CLI::App& app, CommandAction& action) {
  auto* cmd =
      app.add_subcommand("volume", "Free surface and reference volume of every frame of a run");
  auto args = std::make_shared<VolumeArgs>();
  cmd->add_option("run", args->run, "Run file written by `silosense simulate` (RUN.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output,
                  "Write the height fields to this surface file (docs/surface.md)");
  cmd->add_option("--mesh-dir", args->mesh_dir,
                  "Write each frame's TIN as DIR/frame_NNNNNN.ply (ParaView, CloudCompare)");
  cmd->add_flag("--json", args->json, "Machine-readable output on stdout");
  cmd->add_option("--spacing", args->options.grid.spacing_m,
                  "Grid spacing [m] (default: a fraction of the "
                  "smallest radius)")
      ->check(number_in(length_rule(true)));
  cmd->add_option("--spacing-fraction", args->options.grid.spacing_fraction,
                  "Grid spacing as a fraction of the smallest radius")
      ->capture_default_str()
      ->check(number_in({0.01, 10.0, false, "", "of the smallest radius"}));
  cmd->add_option("--smoothing", args->options.smoothing_scale_m,
                  "Scale [m] of the smoothed-surface volume (default: one mean diameter)")
      ->check(number_in(length_rule(true)));
  cmd->add_flag("--keep-in-flight", args->keep_in_flight,
                "Count fast particles touching nothing as surface too");
  cmd->add_flag("--ignore-outside", args->ignore_outside,
                "Skip particles outside the wall instead of rejecting the frame");
  cmd->callback([&action, args] { action = [args] { return run_volume(*args); }; });
}

}  // namespace silosense::app
