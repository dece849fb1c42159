// silosense sensors: simulated readings of level sensors per frame, from a run file (exact rays
// on the spheres) or a surface file (the height grid the optimizer sees).
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "command.h"
#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/surface/particle_bed.h"
#include "silosense/surface/sensors.h"
#include "silosense/surface/surface_file.h"

namespace silosense::app {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

struct SensorsArgs {
  std::string input;
  std::vector<std::string> at;
  // Defaults from surface::SensorSpec and NoiseSpec; the beam half-angle is the command's own
  // (SensorSpec's is 0; a test keeps it equal to optimize::RunSettings').
  std::string type{surface::to_string(surface::SensorSpec{}.type)};
  double footprint_m = surface::SensorSpec{}.footprint_radius_m;
  double mount_height_m = 0.0;  // 0: the silo height
  double half_angle_deg = 5.0;
  double sigma_m = surface::NoiseSpec{}.sigma_m;
  double bias_m = surface::NoiseSpec{}.bias_m;
  std::uint64_t seed = surface::NoiseSpec{}.seed;  // sensor k draws with seed + k
  bool json = false;
};

std::vector<surface::SensorSpec> parse_specs(const SensorsArgs& a, double default_mount) {
  io::Problems problems;
  std::vector<surface::SensorSpec> specs;
  const surface::SensorType type = surface::parse_sensor_type(a.type);
  if (a.at.empty()) problems.add("--at: give at least one sensor position as r,theta (m, degrees)");
  for (std::size_t k = 0; k < a.at.size(); ++k) {
    const std::string& text = a.at[k];
    const auto comma = text.find(',');
    double r = NAN, theta = NAN;
    try {
      if (comma == std::string::npos) throw std::invalid_argument("no comma");
      std::size_t used = 0;
      r = std::stod(text.substr(0, comma), &used);
      theta = std::stod(text.substr(comma + 1), &used);
      if (comma + 1 + used != text.size()) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      problems.add(
          fmt::format("--at '{}': expected r,theta in metres and degrees, e.g. "
                      "--at 0.5,30",
                      text));
      continue;
    }
    surface::SensorSpec s = surface::SensorSpec::at_polar(type, r, theta * kDegree);
    s.footprint_radius_m = a.footprint_m;
    s.mount_height_m = a.mount_height_m > 0.0 ? a.mount_height_m : default_mount;
    s.beam_half_angle_rad = a.half_angle_deg * kDegree;
    s.noise = {a.sigma_m, a.bias_m, a.seed + k};  // each sensor its own noise stream
    s.validate(fmt::format("sensor {} (--at {})", k, text), problems);
    specs.push_back(s);
  }
  problems.throw_if_any();
  return specs;
}

struct FrameReadings {
  std::string name;
  double time_s = 0.0;
  double reference_volume_m3 = NAN;
  std::vector<surface::Reading> readings;
};

void print(const SensorsArgs& a, const std::vector<surface::SensorSpec>& specs,
           const std::vector<FrameReadings>& frames, const char* source) {
  if (a.json) {
    using Json = nlohmann::ordered_json;
    Json sensors = Json::array();
    for (const surface::SensorSpec& spec : specs)
      sensors.push_back({{"x_m", spec.x_m}, {"y_m", spec.y_m}, {"seed", spec.noise.seed}});
    Json rows = Json::array();
    for (const FrameReadings& f : frames) {
      Json readings = Json::array();
      for (const surface::Reading& r : f.readings) {
        readings.push_back({{"level_m", r.level_m},
                            {"true_level_m", r.true_level_m},
                            {"echo_x_m", r.echo_x_m},
                            {"echo_y_m", r.echo_y_m},
                            {"echo_height_m", r.echo_height_m},
                            {"valid", r.valid}});
      }
      rows.push_back({{"frame", f.name},
                      {"time_s", f.time_s},
                      {"reference_volume_m3", f.reference_volume_m3},
                      {"readings", std::move(readings)}});
    }
    fmt::print("{}", io::json_text(Json{{"input", a.input},
                                        {"source", source},
                                        {"type", a.type},
                                        {"sensors", std::move(sensors)},
                                        {"frames", std::move(rows)}}));
    return;
  }
  fmt::print("{}: {} {} sensor(s), readings in m above the floor ({})\n", a.input, specs.size(),
             a.type, source);
  fmt::print("{:>8} {:>9}", "frame", "time_s");
  for (const std::string& at : a.at) fmt::print(" {:>14}", at);
  fmt::print("\n");
  for (const FrameReadings& f : frames) {
    fmt::print("{:>8} {:>9.4f}", f.name, f.time_s);
    for (const surface::Reading& r : f.readings)
      fmt::print(" {:>14}", r.valid ? fmt::format("{:.5f}", r.level_m) : "-");
    fmt::print("\n");
  }
}

int run_sensors(const SensorsArgs& a) {
  std::vector<FrameReadings> frames;
  if (surface::is_surface_file(a.input)) {
    const std::vector<io::HeightField> fields = surface::read_surface_file(a.input);
    if (surface::parse_sensor_type(a.type) == surface::SensorType::kRadar &&
        !(a.mount_height_m > 0.0))
      throw io::InputError(
          fmt::format("{} is a surface file, which does not know the silo "
                      "height: give the radar's --mount-height",
                      a.input));
    const auto specs = parse_specs(a, a.mount_height_m);
    for (std::size_t i = 0; i < fields.size(); ++i) {
      frames.push_back({fields[i].frame_name, fields[i].time_s, fields[i].reference_volume_m3,
                        surface::read_sensors(specs, fields[i], i)});
    }
    print(a, specs, frames, "surface file: height grid");
    return kExitOk;
  }
  const io::SnapshotReader reader(a.input);
  if (!reader.info().silo)
    throw io::InputError(
        fmt::format("{}: no silo geometry (/silo); sensors need the wall", a.input));
  const io::SiloGeometry& silo = *reader.info().silo;
  const auto specs = parse_specs(a, silo.height_m);
  for (std::size_t i = 0; i < reader.frame_count(); ++i) {
    const surface::ParticleBed bed(reader.frame(i), silo);
    frames.push_back(
        {reader.frames()[i].name, bed.time_s(), NAN, surface::read_sensors(specs, bed, i)});
  }
  print(a, specs, frames, "run file: exact rays on the spheres");
  return kExitOk;
}

}  // namespace

void add_sensors_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand("sensors", "Simulated sensor readings over the frames of a run");
  auto args = std::make_shared<SensorsArgs>();
  cmd->add_option("input", args->input, "Run file (RUN.h5) or surface file (SURFACES.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--at", args->at, "Sensor position r,theta (metres, degrees); repeat for more")
      ->required();
  cmd->add_option("--type", args->type, "laser, plumb-bob or radar (alias ultrasonic)")
      ->capture_default_str();
  cmd->add_option("--footprint", args->footprint_m, "Plumb-bob disc radius [m]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mount-height", args->mount_height_m,
                  "Radar antenna height above the floor [m] (default: the silo height)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--half-angle", args->half_angle_deg, "Radar beam half-angle [degrees]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 89.0));
  cmd->add_option("--sigma", args->sigma_m, "Gaussian noise standard deviation [m]")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--bias", args->bias_m, "Constant bias added to every reading [m]")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Noise seed (sensor k uses seed + k, frame i draw i)")
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Machine-readable output on stdout");
  cmd->callback([&action, args] { action = [args] { return run_sensors(*args); }; });
}

}  // namespace silosense::app
