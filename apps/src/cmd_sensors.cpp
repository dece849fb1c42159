// silosense sensors: simulated readings of level sensors per frame, from a run file (exact rays
// on the spheres) or a surface file (the height grid the optimizer sees). A 3D scanner gives a
// point cloud per frame: its point count and heights are printed, the points with --json.
#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "command.h"
#include "number_options.h"
#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/silo_shape.h"
#include "silosense/io/snapshot_file.h"
#include "silosense/surface/particle_bed.h"
#include "silosense/surface/sensors.h"
#include "silosense/surface/surface_file.h"

namespace silosense::app {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// A scanner's fan: 1 + azimuths x rings rays per frame, at most about 520,000 (a ray every quarter
// degree both ways), so that a frame's scan stays a fraction of a second.
constexpr int kMaxScanAzimuths = 1440;
constexpr int kMaxScanRings = 360;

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
  // Scanner: the fan of rays (defaults from surface::ScannerSpec).
  double max_polar_deg = surface::ScannerSpec{}.max_polar_angle_rad / kDegree;
  int azimuths = surface::ScannerSpec{}.azimuth_count;
  int rings = surface::ScannerSpec{}.polar_count;
  bool json = false;
};

constexpr const char* kScanner = "scanner";

// r,theta of one --at (metres, degrees) inside a silo of radius `radius_m`; nullopt after adding
// a problem. A sensor beyond the wall would read the floor outside, or nothing, as if valid.
std::optional<std::pair<double, double>> parse_at(const std::string& text, double radius_m,
                                                  io::Problems& problems) {
  const auto comma = text.find(',');
  double r = 0.0, theta = 0.0;
  const auto number = [](std::string_view t, double& v) {
    if (t.size() > 1 && t.front() == '+') t.remove_prefix(1);
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && end == t.data() + t.size();
  };
  if (comma == std::string::npos || !number(std::string_view(text).substr(0, comma), r) ||
      !number(std::string_view(text).substr(comma + 1), theta)) {
    problems.add(
        fmt::format("--at '{}': expected r,theta in metres and degrees, e.g. "
                    "--at 0.5,30",
                    text));
    return std::nullopt;
  }
  if (!std::isfinite(r) || !std::isfinite(theta) || !(r >= 0.0) ||
      !(std::abs(theta) <= kMaxAngleDeg)) {
    problems.add(fmt::format(
        "--at '{}': r and theta must be finite, r >= 0 m and theta in [-{:g}, {:g}] deg, e.g. "
        "--at 0.5,30",
        text, kMaxAngleDeg, kMaxAngleDeg));
    return std::nullopt;
  }
  if (radius_m > 0.0 && r > radius_m * (1.0 + 1e-9)) {
    problems.add(
        fmt::format("--at '{}': r = {:g} m is outside the silo wall (radius {:g} m); give r in "
                    "[0, {:g}] m",
                    text, r, radius_m, radius_m));
    return std::nullopt;
  }
  return std::pair{r, theta};
}

// The command's types are surface's level sensors and the scanner.
surface::SensorType sensor_type(const std::string& name) {
  try {
    return surface::parse_sensor_type(name);
  } catch (const io::InputError&) {
    throw io::InputError(fmt::format(
        "--type '{}' is unknown; valid types: laser, plumb-bob, radar (alias ultrasonic), {}", name,
        kScanner));
  }
}

// Where a sensor at (x, y) hangs: --mount-height when given, else on the roof: the lid at
// `lid_m`, or a conical roof of `roof_angle_deg` rising to the axis (io::mount_height_at).
double roof_mount_m(const SensorsArgs& a, double lid_m, double radius_m, double roof_angle_deg,
                    double x, double y) {
  if (a.mount_height_m > 0.0) return a.mount_height_m;
  io::SiloGeometry roof;
  roof.radius_m = radius_m;
  roof.height_m = lid_m;
  roof.roof_angle_deg = roof_angle_deg;
  return io::mount_height_at(roof, x, y);
}

std::vector<surface::SensorSpec> parse_specs(const SensorsArgs& a, double default_mount,
                                             double radius_m, double roof_angle_deg = 0.0) {
  io::Problems problems;
  std::vector<surface::SensorSpec> specs;
  const surface::SensorType type = sensor_type(a.type);
  if (a.at.empty()) problems.add("--at: give at least one sensor position as r,theta (m, degrees)");
  for (std::size_t k = 0; k < a.at.size(); ++k) {
    const std::string& text = a.at[k];
    const auto at = parse_at(text, radius_m, problems);
    if (!at) continue;
    const auto [r, theta] = *at;
    surface::SensorSpec s = surface::SensorSpec::at_polar(type, r, theta * kDegree);
    s.footprint_radius_m = a.footprint_m;
    s.mount_height_m = roof_mount_m(a, default_mount, radius_m, roof_angle_deg, s.x_m, s.y_m);
    s.beam_half_angle_rad = a.half_angle_deg * kDegree;
    s.noise = {a.sigma_m, a.bias_m, a.seed + k};  // each sensor its own noise stream
    s.validate(fmt::format("sensor {} (--at {})", k, text), problems);
    specs.push_back(s);
  }
  problems.throw_if_any();
  return specs;
}

// One scanner per --at, mounted at `mount_m` above the floor.
std::vector<surface::ScannerSpec> parse_scanners(const SensorsArgs& a, double mount_m,
                                                 double radius_m, double roof_angle_deg = 0.0) {
  io::Problems problems;
  std::vector<surface::ScannerSpec> specs;
  if (a.at.empty())
    problems.add("--at: give at least one scanner position as r,theta (m, degrees)");
  for (std::size_t k = 0; k < a.at.size(); ++k) {
    const auto at = parse_at(a.at[k], radius_m, problems);
    if (!at) continue;
    const auto [r, theta] = *at;
    surface::ScannerSpec s;
    s.x_m = r * std::cos(theta * kDegree);
    s.y_m = r * std::sin(theta * kDegree);
    s.mount_height_m = roof_mount_m(a, mount_m, radius_m, roof_angle_deg, s.x_m, s.y_m);
    s.max_polar_angle_rad = a.max_polar_deg * kDegree;
    s.azimuth_count = a.azimuths;
    s.polar_count = a.rings;
    s.noise = {a.sigma_m, a.bias_m, a.seed + k};
    s.validate(fmt::format("scanner {} (--at {})", k, a.at[k]), problems);
    specs.push_back(s);
  }
  problems.throw_if_any();
  return specs;
}

// The wall radius of a surface file without /silo: its height fields' (0, unknown, when none).
double surface_radius(const std::vector<io::HeightField>& fields) {
  return fields.empty() ? 0.0 : fields.front().silo_radius_m;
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

struct FrameScans {
  std::string name;
  double time_s = 0.0;
  double reference_volume_m3 = NAN;
  std::vector<std::vector<surface::ScanPoint>> clouds;  // one per scanner
};

struct HeightSummary {
  double mean_m = NAN, min_m = NAN, max_m = NAN;
};

HeightSummary summarise(const std::vector<surface::ScanPoint>& cloud) {
  HeightSummary s;
  if (cloud.empty()) return s;
  double sum = 0.0;
  s.min_m = s.max_m = cloud.front().height_m;
  for (const surface::ScanPoint& p : cloud) {
    sum += p.height_m;
    s.min_m = std::min(s.min_m, p.height_m);
    s.max_m = std::max(s.max_m, p.height_m);
  }
  s.mean_m = sum / static_cast<double>(cloud.size());
  return s;
}

void print_scans(const SensorsArgs& a, const std::vector<surface::ScannerSpec>& specs,
                 const std::vector<FrameScans>& frames, const char* source) {
  if (a.json) {
    using Json = nlohmann::ordered_json;
    Json scanners = Json::array();
    for (const surface::ScannerSpec& spec : specs)
      scanners.push_back({{"x_m", spec.x_m},
                          {"y_m", spec.y_m},
                          {"mount_height_m", spec.mount_height_m},
                          {"max_polar_angle_deg", spec.max_polar_angle_rad / kDegree},
                          {"azimuth_count", spec.azimuth_count},
                          {"polar_count", spec.polar_count},
                          {"rays", 1 + spec.azimuth_count * spec.polar_count},
                          {"seed", spec.noise.seed}});
    Json rows = Json::array();
    for (const FrameScans& f : frames) {
      Json scans = Json::array();
      for (const auto& cloud : f.clouds) {
        const HeightSummary h = summarise(cloud);
        Json points = Json::array();
        for (const surface::ScanPoint& p : cloud)
          points.push_back(
              {{"x_m", p.x_m}, {"y_m", p.y_m}, {"height_m", p.height_m}, {"range_m", p.range_m}});
        scans.push_back({{"point_count", cloud.size()},
                         {"mean_height_m", h.mean_m},
                         {"min_height_m", h.min_m},
                         {"max_height_m", h.max_m},
                         {"points", std::move(points)}});
      }
      rows.push_back({{"frame", f.name},
                      {"time_s", f.time_s},
                      {"reference_volume_m3", f.reference_volume_m3},
                      {"scans", std::move(scans)}});
    }
    fmt::print("{}", io::json_text(Json{{"input", a.input},
                                        {"source", source},
                                        {"type", kScanner},
                                        {"scanners", std::move(scanners)},
                                        {"frames", std::move(rows)}}));
    return;
  }
  const surface::ScannerSpec& first = specs.front();
  fmt::print(
      "{}: {} scanner(s), {} rays each (up to {:.3g} deg from vertical), mounted {:g} m above the "
      "floor ({})\n",
      a.input, specs.size(), 1 + first.azimuth_count * first.polar_count,
      first.max_polar_angle_rad / kDegree, first.mount_height_m, source);
  fmt::print(
      "point cloud per frame: points that hit the bed inside the wall, their heights in m "
      "above the floor\n");
  fmt::print("{:>8} {:>9} {:>14} {:>7} {:>9} {:>9} {:>9}\n", "frame", "time_s", "scanner", "points",
             "mean_m", "min_m", "max_m");
  const auto level = [](double v) {
    return std::isnan(v) ? std::string("-") : fmt::format("{:.5f}", v);
  };
  for (const FrameScans& f : frames) {
    for (std::size_t k = 0; k < f.clouds.size(); ++k) {
      const HeightSummary h = summarise(f.clouds[k]);
      fmt::print("{:>8} {:>9.4f} {:>14} {:>7} {:>9} {:>9} {:>9}\n", f.name, f.time_s, a.at[k],
                 f.clouds[k].size(), level(h.mean_m), level(h.min_m), level(h.max_m));
    }
  }
}

int run_scanners(const SensorsArgs& a) {
  std::vector<FrameScans> frames;
  if (surface::is_surface_file(a.input)) {
    const std::vector<io::HeightField> fields = surface::read_surface_file(a.input);
    const auto silo = surface::read_surface_silo(a.input);
    const double mount = a.mount_height_m > 0.0 ? a.mount_height_m : silo ? silo->height_m : 0.0;
    if (!(mount > 0.0))
      throw io::InputError(
          fmt::format("{} is a surface file without the silo's geometry (/silo; written by an "
                      "older silosense), so it does not know the silo height: give the "
                      "scanner's --mount-height",
                      a.input));
    const auto specs = parse_scanners(a, mount, silo ? silo->radius_m : surface_radius(fields),
                                      silo ? silo->roof_angle_deg : 0.0);
    for (std::size_t i = 0; i < fields.size(); ++i) {
      FrameScans f{fields[i].frame_name, fields[i].time_s, fields[i].reference_volume_m3, {}};
      for (const surface::ScannerSpec& spec : specs)
        f.clouds.push_back(surface::scan(spec, fields[i], i));
      frames.push_back(std::move(f));
    }
    print_scans(a, specs, frames, "surface file: height grid");
    return kExitOk;
  }
  const io::SnapshotReader reader(a.input);
  if (!reader.info().silo)
    throw io::InputError(
        fmt::format("{}: no silo geometry (/silo); the scanner needs the wall", a.input));
  const io::SiloGeometry& silo = *reader.info().silo;
  const auto specs = parse_scanners(a, silo.height_m, silo.radius_m, silo.roof_angle_deg);
  for (std::size_t i = 0; i < reader.frame_count(); ++i) {
    const surface::ParticleBed bed(reader.frame(i), silo);
    FrameScans f{reader.frames()[i].name, bed.time_s(), NAN, {}};
    for (const surface::ScannerSpec& spec : specs) f.clouds.push_back(surface::scan(spec, bed, i));
    frames.push_back(std::move(f));
  }
  print_scans(a, specs, frames, "run file: exact rays on the spheres");
  return kExitOk;
}

int run_sensors(const SensorsArgs& a) {
  if (a.type == kScanner) return run_scanners(a);
  std::vector<FrameReadings> frames;
  if (surface::is_surface_file(a.input)) {
    const std::vector<io::HeightField> fields = surface::read_surface_file(a.input);
    const auto silo = surface::read_surface_silo(a.input);
    const double mount = a.mount_height_m > 0.0 ? a.mount_height_m : silo ? silo->height_m : 0.0;
    if (sensor_type(a.type) == surface::SensorType::kRadar && !(mount > 0.0))
      throw io::InputError(
          fmt::format("{} is a surface file without the silo's geometry (/silo; written by an "
                      "older silosense), so it does not know the silo height: give the radar's "
                      "--mount-height",
                      a.input));
    const auto specs = parse_specs(a, mount, silo ? silo->radius_m : surface_radius(fields),
                                   silo ? silo->roof_angle_deg : 0.0);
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
  const auto specs = parse_specs(a, silo.height_m, silo.radius_m, silo.roof_angle_deg);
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
  cmd->add_option("--type", args->type,
                  "laser, plumb-bob, radar (alias ultrasonic) or scanner (a 3D scanner: a point "
                  "cloud per frame)")
      ->capture_default_str();
  cmd->add_option("--footprint", args->footprint_m, "Plumb-bob disc radius [m]")
      ->capture_default_str()
      ->check(number_in(length_rule(true)));
  cmd->add_option("--mount-height", args->mount_height_m,
                  "Radar or scanner height above the floor [m] (default: the silo height)")
      ->check(number_in(length_rule(true)));
  cmd->add_option("--max-polar-angle", args->max_polar_deg,
                  "Scanner: angle of the outermost ring of rays from vertical [degrees]")
      ->capture_default_str()
      ->check(number_in({0.0, 89.0, false, "deg", "from vertical"}));
  cmd->add_option("--azimuths", args->azimuths, "Scanner: rays per ring")
      ->capture_default_str()
      ->check(integer_in(1, kMaxScanAzimuths, "a ray every quarter degree"));
  cmd->add_option("--rings", args->rings, "Scanner: rings of rays besides the one straight down")
      ->capture_default_str()
      ->check(integer_in(0, kMaxScanRings, "a ring every quarter degree"));
  cmd->add_option("--half-angle", args->half_angle_deg, "Radar beam half-angle [degrees]")
      ->capture_default_str()
      ->check(number_in({0.0, 89.0, false, "deg", "from vertical"}));
  cmd->add_option("--sigma", args->sigma_m, "Gaussian noise standard deviation [m]")
      ->capture_default_str()
      ->check(number_in(length_rule()));
  cmd->add_option("--bias", args->bias_m, "Constant bias added to every reading [m]")
      ->capture_default_str()
      ->check(number_in(signed_length_rule()));
  cmd->add_option("--seed", args->seed, "Noise seed (sensor k uses seed + k, frame i draw i)")
      ->check(non_negative_integer())
      ->capture_default_str();
  cmd->add_flag("--json", args->json, "Machine-readable output on stdout");
  cmd->callback([&action, args] { action = [args] { return run_sensors(*args); }; });
}

}  // namespace silosense::app
