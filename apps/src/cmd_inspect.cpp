// silosense inspect: what a snapshot file holds, for people (a table) and programs (--json; strings
// that are not UTF-8 are written with U+FFFD in their place).
// A damaged frame is listed with its problem rather than hiding the rest; the exit code is 2.
#include <fmt/core.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "command.h"
#include "silosense/io/display.h"
#include "silosense/io/ensemble_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/surface/surface_file.h"

namespace silosense::app {

namespace {

// What inspect reports about one frame.
struct FrameSummary {
  io::FrameMeta meta;
  std::optional<std::array<io::Vec3, 2>> bounds;  // spheres' min and max corner; none if empty
  std::string error;                              // why the frame could not be read
};

struct FileSummary {
  std::string path;
  io::RunInfo info;
  std::vector<FrameSummary> frames;
  std::size_t history_length = 0;
  std::string history_error;
};

FileSummary summarize(const std::string& path) {
  io::SnapshotReader reader(path);
  FileSummary s;
  s.path = path;
  s.info = reader.info();
  for (std::size_t i = 0; i < reader.frame_count(); ++i) {
    FrameSummary f;
    f.meta = reader.frames()[i];
    try {
      const io::Frame fr = reader.frame(i);
      if (fr.size() > 0) {
        constexpr double inf = std::numeric_limits<double>::infinity();
        std::array<io::Vec3, 2> b{io::Vec3{inf, inf, inf}, io::Vec3{-inf, -inf, -inf}};
        for (std::size_t k = 0; k < fr.size(); ++k)
          for (std::size_t c = 0; c < 3; ++c) {
            b[0][c] = std::min(b[0][c], fr.position[k][c] - fr.radius[k]);
            b[1][c] = std::max(b[1][c], fr.position[k][c] + fr.radius[k]);
          }
        f.bounds = b;
      }
    } catch (const io::InputError& e) {
      f.error = e.what();
    } catch (const io::RuntimeFailure& e) {
      f.error = e.what();
    }
    s.frames.push_back(std::move(f));
  }
  try {
    s.history_length = reader.history().size();
  } catch (const io::InputError& e) {
    s.history_error = e.what();
  } catch (const io::RuntimeFailure& e) {
    s.history_error = e.what();
  }
  return s;
}

void write_json(const FileSummary& s) {
  using Json = nlohmann::ordered_json;
  Json doc{{"file", s.path},
           {"xdmf", io::xdmf_path_for(s.path)},
           {"format", io::kSnapshotFormat},
           {"version", s.info.format_version},
           {"scenario_name", s.info.scenario_name},
           {"scenario", s.info.scenario_text},
           {"tool_version", s.info.tool_version},
           {"silo", nullptr}};
  if (s.info.silo) {
    const auto& silo = *s.info.silo;
    Json gates = Json::array();
    for (const auto& g : silo.gates) {
      gates.push_back({{"name", g.name},
                       {"shape", g.shape},
                       {"center_x_m", g.center_x_m},
                       {"center_y_m", g.center_y_m},
                       {"size_x_m", g.size_x_m},
                       {"size_y_m", g.size_y_m},
                       {"radius_m", g.radius_m},
                       {"area_m2", g.area_m2()},
                       {"open_time_s", g.open_time_s}});
    }
    doc["silo"] = {{"radius_m", silo.radius_m},
                   {"height_m", silo.height_m},
                   {"floor_z_m", silo.floor_z_m},
                   {"gates", std::move(gates)}};
  }
  Json materials = Json::array();
  for (const auto& m : s.info.materials) {
    Json properties = Json::object();
    for (const auto& [k, v] : m.properties) properties[k] = v;
    materials.push_back({{"name", m.name}, {"properties", std::move(properties)}});
  }
  doc["materials"] = std::move(materials);
  doc["history_length"] = s.history_length;
  if (!s.history_error.empty()) doc["history_error"] = s.history_error;
  doc["frame_count"] = s.frames.size();
  Json frames = Json::array();
  for (const auto& f : s.frames) {
    Json frame{{"name", f.meta.name},
               {"time_s", f.meta.time_s},
               {"step", f.meta.step},
               {"particle_count", f.meta.particle_count},
               {"discharged_mass_kg", f.meta.discharged_mass_kg},
               {"bounding_box_m", nullptr}};
    if (f.bounds) {
      const auto& [lo, hi] = *f.bounds;
      frame["bounding_box_m"] = {{"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}};
    }
    if (!f.error.empty()) frame["error"] = f.error;
    frames.push_back(std::move(frame));
  }
  doc["frames"] = std::move(frames);
  fmt::print("{}", io::json_text(doc));
}

void write_text(const FileSummary& s) {
  const auto& info = s.info;
  fmt::print("file          {} (ParaView: {})\n", s.path, io::xdmf_path_for(s.path));
  fmt::print("format        {}, version {}\n", io::kSnapshotFormat, info.format_version);
  const auto lines = std::count(info.scenario_text.begin(), info.scenario_text.end(), '\n');
  fmt::print("scenario      {} (scenario text: {} lines)\n",
             info.scenario_name.empty() ? "(unnamed)" : info.scenario_name, lines);
  fmt::print("tool version  {}\n", info.tool_version.empty() ? "(unknown)" : info.tool_version);
  if (info.silo) {
    const auto& silo = *info.silo;
    fmt::print(
        "silo          radius {:g} m (diameter {:g} m), height {:g} m, floor at z = {:g} "
        "m, {} gate{}\n",
        silo.radius_m, 2 * silo.radius_m, silo.height_m, silo.floor_z_m, silo.gates.size(),
        silo.gates.size() == 1 ? "" : "s");
    for (const auto& g : silo.gates) {
      const std::string size = g.shape == "circle"
                                   ? fmt::format("circle r = {:g} m", g.radius_m)
                                   : fmt::format("{:g} x {:g} m", g.size_x_m, g.size_y_m);
      const auto [x, y] = io::tidy_xy(g.center_x_m, g.center_y_m);
      fmt::print("  gate        {}: {} at ({:g}, {:g}) m, {:.4g} m2, opens at t = {:g} s\n", g.name,
                 size, x, y, g.area_m2(), g.open_time_s);
    }
  } else {
    fmt::print("silo          none (no /silo group)\n");
  }
  if (info.materials.empty()) fmt::print("materials     none\n");
  for (const auto& m : info.materials) {
    std::string props;
    for (const auto& [k, v] : m.properties)
      props += fmt::format("{}{} = {:g}", props.empty() ? "" : ", ", k, v);
    fmt::print("material      {}: {}\n", m.name, props.empty() ? "(no properties)" : props);
  }
  fmt::print("history       {} samples{}\n", s.history_length,
             s.history_error.empty() ? "" : " (unreadable: " + s.history_error + ")");
  fmt::print("frames        {}\n", s.frames.size());
  if (s.frames.empty()) return;
  fmt::print("  {:<8} {:>12} {:>10} {:>10} {:>14}  {}\n", "frame", "time_s", "step", "particles",
             "discharged_kg", "bounding box of the spheres [m]");
  for (const auto& f : s.frames) {
    std::string box = "(empty)";
    if (f.bounds) {
      const auto& [lo, hi] = *f.bounds;
      box = fmt::format("x {:.4g}..{:.4g}  y {:.4g}..{:.4g}  z {:.4g}..{:.4g}", lo[0], hi[0], lo[1],
                        hi[1], lo[2], hi[2]);
    }
    if (!f.error.empty()) box = "DAMAGED: " + f.error;
    fmt::print("  {:<8} {:>12.6g} {:>10} {:>10} {:>14.6g}  {}\n", f.meta.name, f.meta.time_s,
               f.meta.step, f.meta.particle_count, f.meta.discharged_mass_kg, box);
  }
}

// An ensemble directory: its members, what each varies, their status and files.
int inspect_ensemble(const std::string& path, bool json) {
  const io::Ensemble e = io::read_ensemble_file(path);
  if (json) {
    std::ifstream in(std::filesystem::path(e.directory) / io::kEnsembleFileName);
    std::stringstream text;
    text << in.rdbuf();
    fmt::print("{}", text.str());
    return kExitOk;
  }
  std::size_t done = 0, failed = 0;
  for (const auto& m : e.members) {
    done += m.status == io::MemberStatus::kDone;
    failed += m.status == io::MemberStatus::kFailed;
  }
  fmt::print("ensemble {} ({}), base {}, {}\n", e.name, e.directory, e.base_scenario,
             e.tool_version);
  fmt::print("axes: {}; {} members, {} done, {} failed\n", fmt::join(e.axes, ", "),
             e.members.size(), done, failed);
  for (const auto& m : e.members) {
    std::vector<std::string> params;
    for (const auto& [axis, value] : m.parameters) params.push_back(axis + "=" + value);
    fmt::print("  {:<44} {:<8} {:>7.1f} s  {}{}\n", m.name, io::member_status_name(m.status),
               m.wall_time_s, fmt::join(params, " "), m.error.empty() ? "" : "  " + m.error);
  }
  return kExitOk;
}

// A surface file: its silo and gates, and per frame the time, the reference volume and the
// bed-top range.
int inspect_surfaces(const std::string& path, bool json) {
  const std::vector<io::HeightField> fields = surface::read_surface_file(path);
  const std::optional<io::SiloGeometry> silo = surface::read_surface_silo(path);
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const io::HeightField& f : fields) {
    double lo = INFINITY, hi = -INFINITY;
    for (double h : f.height_m)
      if (std::isfinite(h)) lo = std::min(lo, h), hi = std::max(hi, h);
    frames.push_back({{"frame", f.frame_name},
                      {"time_s", f.time_s},
                      {"reference_volume_m3", f.reference_volume_m3},
                      {"bed_top_min_m", std::isfinite(lo) ? lo : NAN},
                      {"bed_top_max_m", std::isfinite(hi) ? hi : NAN},
                      {"grid", fmt::format("{} x {} at {} m", f.nx, f.ny, f.spacing_m)}});
  }
  if (json) {
    nlohmann::ordered_json doc{{"file", path},
                               {"format", "silosense-surfaces"},
                               {"scenario", fields.empty() ? "" : fields.front().scenario_name},
                               {"silo_radius_m", silo ? silo->radius_m : NAN},
                               {"gates", silo ? silo->gates.size() : 0},
                               {"frames", frames}};
    fmt::print("{}", io::json_text(doc));
    return kExitOk;
  }
  fmt::print("surface file {} ({}), {} frames", path,
             fields.empty() ? "" : fields.front().scenario_name, fields.size());
  if (silo) fmt::print(", silo radius {:.3f} m, {} gate(s)", silo->radius_m, silo->gates.size());
  fmt::print("\n  {:<12} {:>9} {:>12} {:>12} {:>12}\n", "frame", "t [s]", "volume [m3]",
             "top min [m]", "top max [m]");
  for (const auto& f : frames)
    fmt::print("  {:<12} {:>9.3f} {:>12.5g} {:>12.4f} {:>12.4f}\n", f["frame"].get<std::string>(),
               f["time_s"].get<double>(), f["reference_volume_m3"].get<double>(),
               f["bed_top_min_m"].is_number() ? f["bed_top_min_m"].get<double>() : NAN,
               f["bed_top_max_m"].is_number() ? f["bed_top_max_m"].get<double>() : NAN);
  return kExitOk;
}

int run_inspect(const std::string& path, bool json) {
  if (io::is_ensemble_path(path)) return inspect_ensemble(path, json);
  if (surface::is_surface_file(path)) return inspect_surfaces(path, json);
  const FileSummary s = summarize(path);
  if (json)
    write_json(s);
  else
    write_text(s);
  io::Problems problems;
  for (const auto& f : s.frames)
    if (!f.error.empty()) problems.add(f.error);
  if (!s.history_error.empty())
    problems.add(s.history_error.starts_with(path) ? s.history_error
                                                   : path + ": /history: " + s.history_error);
  problems.throw_if_any();
  return kExitOk;
}

}  // namespace

void add_inspect_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand(
      "inspect",
      "Show what a snapshot file holds (silo, materials, frames, history), a surface file's "
      "frames and volumes, or an ensemble directory's members");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("file", *path, "Snapshot file (RUN.h5), surface file or ensemble directory")
      ->required();
  cmd->add_flag("--json", *json, "One JSON object on stdout instead of the table");
  cmd->footer(
      "Exit code 2 when the file or one of its frames is damaged (each is named on "
      "stderr; the frame is still listed).");
  cmd->callback(
      [&action, path, json] { action = [path, json] { return run_inspect(*path, *json); }; });
}

}  // namespace silosense::app
