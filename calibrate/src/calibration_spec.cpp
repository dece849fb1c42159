#include "silosense/calibrate/calibration_spec.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "silosense/io/errors.h"
#include "silosense/io/toml_reader.h"
#include "silosense/scenario/silo_run.h"

namespace silosense::calibrate {

namespace fs = std::filesystem;
using io::Range;

const std::vector<std::string>& parameter_names() {
  static const std::vector<std::string> names = {"particle_friction", "wall_friction",
                                                 "damping_ratio", "rolling_resistance"};
  return names;
}

const char* to_string(Target::Kind kind) {
  switch (kind) {
    case Target::Kind::kDischargeRate:
      return "discharge_rate";
    case Target::Kind::kSurfaceLevels:
      return "surface_levels";
    case Target::Kind::kAngleOfRepose:
      return "angle_of_repose";
  }
  return "";
}

namespace {

// One CSV line split at commas outside double quotes; quotes removed.
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted)
      out.emplace_back();
    else if (c != '\r')
      out.back() += c;
  }
  return out;
}

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // file line of each row
};

// '#' lines are comments (as in shared/reference/*.csv); the first other line is the header.
bool read_csv(const std::string& path, CsvTable& t, io::Problems& problems,
              const std::string& key) {
  std::ifstream is(path);
  if (!is) {
    problems.add(
        fmt::format("{}: cannot open (target.{}); give a path relative to the "
                    "calibration file",
                    path, key));
    return false;
  }
  std::string line;
  int n = 0;
  while (std::getline(is, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    if (t.header.empty())
      t.header = split_csv(line);
    else {
      t.rows.push_back(split_csv(line));
      t.lines.push_back(n);
    }
  }
  return true;
}

bool parse_double(const std::string& s, double& v) {
  std::istringstream is(s);
  is >> v;
  return !is.fail() && is.eof() && std::isfinite(v);
}

std::string resolve(const fs::path& base, const std::string& p) {
  const fs::path q(p);
  return (q.is_absolute() ? q : base / q).lexically_normal().string();
}

// Measured levels: columns PREFIX_<t>s (e.g. sim_9.92s) of the named prefix, rows per point.
void read_levels(io::TableReader& t, const fs::path& base, Target& target) {
  const std::string csv = t.string("levels_csv", "");
  const std::string points_csv = t.string("points_csv", "");
  const std::string prefix = t.string("levels_column", "sim");
  target.footprint_m = t.number("footprint_radius", 0.0, Range::non_negative(), "m");
  if (csv.empty())
    t.problem("levels_csv", "missing; the CSV of measured levels (point,PREFIX_<t>s,...)");
  if (points_csv.empty())
    t.problem("points_csv",
              "missing; a CSV point,x_m,y_m giving each lid point's position (silo axis at 0, 0)");
  if (csv.empty() || points_csv.empty()) return;
  io::Problems local;
  CsvTable levels, points;
  const std::string lpath = resolve(base, csv), ppath = resolve(base, points_csv);
  if (!read_csv(lpath, levels, local, "levels_csv") |
      !read_csv(ppath, points, local, "points_csv")) {
    for (const auto& l : local.lines()) t.problem("levels_csv", l);
    return;
  }
  const std::regex column("^" + prefix + "_([0-9.eE+-]+)s$");
  std::vector<std::size_t> cols;
  std::vector<std::string> prefixes;
  for (std::size_t c = 1; c < levels.header.size(); ++c) {
    std::smatch m;
    double time = 0.0;
    if (std::regex_match(levels.header[c], m, column) && parse_double(m[1].str(), time)) {
      cols.push_back(c);
      target.times_s.push_back(time);
    } else if (auto u = levels.header[c].find('_'); u != std::string::npos) {
      prefixes.push_back(levels.header[c].substr(0, u));
    }
  }
  if (cols.empty()) {
    t.problem("levels_column", fmt::format("{}: no column named {}_<time>s; columns present: {}",
                                           lpath, prefix, fmt::join(levels.header, ", ")));
    return;
  }
  std::map<std::string, std::pair<double, double>> xy;
  if (points.header.size() < 3 || points.header[0] != "point")
    t.problem("points_csv", fmt::format("{}: header must be point,x_m,y_m", ppath));
  for (std::size_t r = 0; r < points.rows.size(); ++r) {
    const auto& row = points.rows[r];
    double x = 0, y = 0;
    if (row.size() < 3 || !parse_double(row[1], x) || !parse_double(row[2], y))
      t.problem("points_csv",
                fmt::format("{}:{}: expected point,x_m,y_m with numbers", ppath, points.lines[r]));
    else
      xy[row[0]] = {x, y};
  }
  for (std::size_t r = 0; r < levels.rows.size(); ++r) {
    const auto& row = levels.rows[r];
    const auto it = xy.find(row[0]);
    if (it == xy.end()) {
      t.problem("points_csv", fmt::format("{}: point \"{}\" (from {}:{}) has no coordinates; add a "
                                          "row \"{},x_m,y_m\"",
                                          ppath, row[0], lpath, levels.lines[r], row[0]));
      continue;
    }
    std::vector<double> values;
    for (std::size_t c : cols) {
      double v = 0.0;
      if (c >= row.size() || !parse_double(row[c], v)) {
        t.problem("levels_csv", fmt::format("{}:{}: column {} of point \"{}\" is not a number",
                                            lpath, levels.lines[r], levels.header[c], row[0]));
        v = 0.0;
      }
      values.push_back(v);
    }
    target.points.push_back({row[0], it->second.first, it->second.second});
    target.levels_m.push_back(values);
  }
  if (target.points.empty()) t.problem("levels_csv", fmt::format("{}: no data rows", lpath));
}

}  // namespace

CalibrationSpec read_calibration_spec(const std::string& path) {
  const auto doc = io::parse_toml_file(path);
  io::Problems problems;
  io::TableReader root(doc.root, doc.path, "", problems);
  CalibrationSpec spec;
  spec.path = path;
  const fs::path base = fs::path(path).parent_path();
  const std::string scenario = root.string("scenario", "");
  spec.algorithm = root.choice("algorithm", "bobyqa", {"bobyqa", "cobyla", "neldermead"});
  spec.max_evaluations = static_cast<int>(root.integer("max_evaluations", 10, 1, 100000));
  spec.initial_step = root.number("initial_step", 0.25, Range{0.0, 1.0, true, false});
  spec.xtol = root.number("xtol", 1e-3, Range::open(0.0, 1.0));
  if (auto seeds = root.numbers("seeds", Range::closed(0.0, 9007199254740992.0))) {
    for (double v : *seeds) {
      if (v != std::floor(v)) {
        root.problem("seeds", fmt::format("{:g} is not a whole number; seeds are fill seeds, e.g. "
                                          "[1, 2, 3]",
                                          v));
        continue;
      }
      const auto seed = static_cast<std::uint64_t>(v);
      if (std::find(spec.seeds.begin(), spec.seeds.end(), seed) != spec.seeds.end())
        root.problem("seeds", fmt::format("seed {} is listed twice", seed));
      spec.seeds.push_back(seed);
    }
    if (seeds->empty()) root.problem("seeds", "is empty; leave it out to use the scenario's seed");
  }
  auto params = root.array_of_tables("parameter");
  if (params.empty())
    root.problem("parameter", fmt::format("no [[parameter]]; name at least one of: {}",
                                          fmt::join(parameter_names(), ", ")));
  for (auto& t : params) {
    Parameter p;
    p.name = t.choice("name", "", parameter_names());
    p.min = t.required_number("min", Range::non_negative());
    p.max = t.required_number("max", Range::non_negative());
    if (!(p.max > p.min))
      t.problem("max", fmt::format("max = {:g} must exceed min = {:g}", p.max, p.min));
    p.start = t.number("start", 0.5 * (p.min + p.max), Range::non_negative());
    if (p.start < p.min || p.start > p.max)
      t.problem("start", fmt::format("start = {:g} lies outside [min, max] = [{:g}, {:g}]", p.start,
                                     p.min, p.max));
    if ((p.name == "damping_ratio") && p.max >= 1.0)
      t.problem("max", "damping_ratio is a fraction of critical damping; max must be < 1");
    for (const auto& q : spec.parameters)
      if (q.name == p.name && !p.name.empty())
        t.problem("name", fmt::format("\"{}\" is listed twice", p.name));
    t.finish();
    spec.parameters.push_back(p);
  }
  if (auto t = root.table("target")) {
    const auto kind =
        t->choice("kind", "", {"discharge_rate", "surface_levels", "angle_of_repose"});
    Target& g = spec.target;
    if (kind == "discharge_rate") {
      g.kind = Target::Kind::kDischargeRate;
      g.discharge_rate_kg_s =
          t->required_number("discharge_rate_kg_s", Range::positive(), "kg/s", 1.0);
    } else if (kind == "surface_levels") {
      g.kind = Target::Kind::kSurfaceLevels;
      read_levels(*t, base, g);
    } else if (kind == "angle_of_repose") {
      g.kind = Target::Kind::kAngleOfRepose;
      g.angle_deg = t->required_number("angle_deg", Range::open(0.0, 90.0), "deg", 30.0);
      g.surface = t->choice("surface", "settled", {"settled", "final"});
      g.fit = t->choice("fit", "rings", {"rings", "heap"});
    }
    t->finish();
  } else {
    root.problem("target",
                 "missing table [target] (kind = \"discharge_rate\", \"surface_levels\" "
                 "or \"angle_of_repose\")");
  }
  root.finish();
  if (scenario.empty()) {
    problems.add(
        fmt::format("{}: key \"scenario\" is missing; give the silo scenario file to rerun "
                    "(relative to this file)",
                    path));
  } else {
    spec.scenario_path = resolve(base, scenario);
    std::ifstream is(spec.scenario_path, std::ios::binary);
    if (!is) {
      problems.add(
          fmt::format("{}: scenario = \"{}\": cannot open {}", path, scenario, spec.scenario_path));
    } else {
      std::stringstream ss;
      ss << is.rdbuf();
      spec.scenario_text = ss.str();
    }
  }
  problems.throw_if_any();
  // A bad scenario is reported now, before any evaluation.
  const auto silo = scenario::parse_silo_scenario(spec.scenario_text, spec.scenario_path);
  // A lid sensor outside the wall reads no bed.
  const double radius = silo.silo.geometry.radius_m;
  for (const auto& p : spec.target.points)
    if (std::hypot(p.x_m, p.y_m) > radius)
      problems.add(
          fmt::format("{}: point \"{}\" at ({:g}, {:g}) m lies outside the silo wall "
                      "(radius {:g} m in {}); give points_csv in the silo frame, axis at "
                      "x = y = 0",
                      path, p.name, p.x_m, p.y_m, radius, spec.scenario_path));
  problems.throw_if_any();
  for (const auto& p : spec.parameters)
    if (p.name == "rolling_resistance" &&
        silo.system.run.contact_model.find("rolling") == std::string::npos)
      throw io::InputError(fmt::format(
          "{}: parameter rolling_resistance needs a rolling model, but {} has run.contact_model = "
          "\"{}\"; use \"{}+rolling_epsd\" there",
          path, spec.scenario_path, silo.system.run.contact_model, silo.system.run.contact_model));
  return spec;
}

}  // namespace silosense::calibrate
