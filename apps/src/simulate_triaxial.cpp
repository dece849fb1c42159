#include "simulate_triaxial.h"

#include <fmt/core.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "silosense/io/atomic_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/run_output.h"
#include "silosense/report/gnuplot.h"
#include "silosense/scenario/triaxial.h"

namespace silosense::app {
namespace {

namespace fs = std::filesystem;

fs::path output_stem(const std::string& output) {
  fs::path p(output);
  const auto ext = p.extension().string();
  if (ext == ".csv" || ext == ".json" || ext == ".h5" || ext == ".png") p.replace_extension();
  return p;
}

// Whole or not at all: a failed write leaves the previous file as it was.
void write_file(const fs::path& path, const std::string& text, const std::string& what) {
  io::write_file_atomically(path.string(), text, what);
}

std::string samples_csv(const scenario::TriaxialResult& r) {
  std::string out =
      "time_s,segment,axial_strain,radial_strain,volumetric_strain,axial_stress_pa,"
      "radial_stress_pa,deviatoric_stress_pa\n";
  for (const auto& s : r.samples)
    out += fmt::format("{:.9g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.time_s, s.segment,
                       s.axial_strain, s.radial_strain, s.volumetric_strain, s.axial_stress_pa,
                       s.radial_stress_pa, s.deviatoric_stress_pa());
  return out;
}

std::string summary_json(const scenario::TriaxialScenario& s, const scenario::TriaxialResult& r) {
  const nlohmann::ordered_json doc{
      {"scenario", s.name},
      {"particles", r.particles},
      {"radius_scale", r.radius_scale},
      {"sample_porosity", r.sample_porosity},
      {"confining_stress_pa", s.loading.confining_stress_pa},
      {"consolidated", r.consolidated},
      {"consolidation_time_s", r.consolidation_time_s},
      {"axial_stress_consolidated_pa", r.axial_stress_consolidated_pa},
      {"radial_stress_consolidated_pa", r.radial_stress_consolidated_pa},
      {"length0_m", r.length0_m},
      {"radius0_m", r.radius0_m},
      {"young_modulus_pa", r.young_modulus_pa},
      {"young_modulus_reload_pa", r.young_modulus_reload_pa},
      {"poisson_ratio", r.poisson_ratio},
      {"loading_fit_window", {s.loading.loading_fit_from, s.loading.loading_fit_to}},
      {"young_modulus_loading_pa", r.young_modulus_loading_pa},
      {"poisson_ratio_loading", r.poisson_ratio_loading},
      {"peak_deviatoric_stress_pa", r.peak_deviatoric_stress_pa},
      {"max_confining_error", r.max_confining_error},
      {"bonds_formed", r.bonds_formed},
      {"bonds_intact", r.bonds_intact},
      {"time_step_s", r.time_step_s},
      {"steps", r.steps},
      {"wall_time_s", r.wall_time_s}};
  return io::json_text(doc);
}

// Two panels as in the thesis' figures 6.19 and 6.20.
report::Figure stress_strain_figure(const std::string& id, const std::string& csv_name,
                                    const scenario::TriaxialResult& r) {
  report::Figure f;
  f.id = id;
  f.width_px = 1000;
  f.height_px = 800;
  const std::string data = report::gp_quote(csv_name);
  // Without an unloading segment the figures come from the first-loading window.
  const bool unloaded = r.young_modulus_pa != 0.0;
  const std::string e_title =
      unloaded ? fmt::format("E = {:.4g} GPa (unloading)", 1e-9 * r.young_modulus_pa)
               : fmt::format("E = {:.4g} GPa (first loading)", 1e-9 * r.young_modulus_loading_pa);
  const std::string nu_title =
      unloaded ? fmt::format("nu = {:.3f} from the unloading slope", r.poisson_ratio)
               : fmt::format("nu = {:.3f} from the first loading", r.poisson_ratio_loading);
  f.script = fmt::format(
      "set datafile separator ','\n"
      "set multiplot layout 2,1\n"
      "set xlabel 'axial strain [%]'\nset ylabel 'deviatoric stress [kPa]'\n"
      "set title 'Triaxial test: {}, peak {:.4g} kPa'\n"
      "plot {} using ($3*100):($8/1000) every ::1 with lines title 'sigma_a - sigma_r'\n"
      "set ylabel 'volumetric strain [%] (compression > 0)'\n"
      "set title '{}'\n"
      "plot {} using ($3*100):($5*100) every ::1 with lines lt 2 title 'eps_v'\n"
      "unset multiplot\n",
      e_title, 1e-3 * r.peak_deviatoric_stress_pa, data, nu_title, data);
  return f;
}

}  // namespace

int simulate_triaxial(const io::TomlDocument& doc, const std::string& output, int threads,
                      bool quiet) {
  const auto scenario = scenario::parse_triaxial_scenario(doc.text, doc.path);
  const fs::path stem = output_stem(output);
  const fs::path dir = stem.has_parent_path() ? stem.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw io::InputError(
        fmt::format("-o {}: folder {} does not exist; create it first", output, dir.string()));
  const std::string id = stem.filename().string();
  for (const char* ext : {".csv", ".json", ".png", ".gp"})
    io::refuse_output_over_input((dir / (id + ext)).string(), "-o", {doc.path});
  const io::OutputLock lock((dir / id).string(), "-o",
                            fmt::format("silosense simulate {} -o {}", doc.path, output));
  scenario::TriaxialOptions options;
  options.threads = threads;
  auto last = std::chrono::steady_clock::now();
  if (!quiet)
    options.progress = [&](const scenario::TriaxialProgress& p) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last).count() < 2.0) return;
      last = now;
      fmt::print(stderr, "[{}] {} {:.1f} %, {:.0f} s\n", scenario.name, p.phase, 100.0 * p.fraction,
                 p.wall_time_s);
      std::fflush(stderr);
    };
  const auto r = scenario::run_triaxial(scenario, options);
  write_file(dir / (id + ".csv"), samples_csv(r), "the triaxial samples");
  write_file(dir / (id + ".json"), summary_json(scenario, r), "the triaxial summary");
  std::string figure = "no figure";
  try {
    figure = report::render_figure(report::find_gnuplot(), dir.string(),
                                   stress_strain_figure(id, id + ".csv", r));
  } catch (const io::RuntimeFailure& e) {
    fmt::print(stderr, "warning: figure skipped: {}\n", e.what());
  }
  fmt::print("{}\n", r.message);
  fmt::print(
      "E (unload) = {:.4g} GPa, E (reload) = {:.4g} GPa, nu = {:.3f}; first loading "
      "{:.3g}-{:.3g} %: E = {:.4g} GPa, nu = {:.3f}; peak deviatoric "
      "stress = {:.4g} kPa; porosity {:.3f}; {} steps of {:.3g} s in {:.1f} s wall time\n",
      1e-9 * r.young_modulus_pa, 1e-9 * r.young_modulus_reload_pa, r.poisson_ratio,
      100.0 * scenario.loading.loading_fit_from, 100.0 * scenario.loading.loading_fit_to,
      1e-9 * r.young_modulus_loading_pa, r.poisson_ratio_loading,
      1e-3 * r.peak_deviatoric_stress_pa, r.sample_porosity, r.steps, r.time_step_s, r.wall_time_s);
  fmt::print("-> {}.csv, {}.json, {}\n", (dir / id).string(), (dir / id).string(), figure);
  return r.consolidated ? kExitOk : kExitFailure;
}

}  // namespace silosense::app
