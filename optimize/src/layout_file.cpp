#include "silosense/optimize/layout_file.h"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <sstream>

#include "json_value.h"

namespace silosense::optimize {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
using detail::json_quote;

// JSON has no NaN or infinity: write null.
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "null"; }

std::string stats_json(const ErrorStats& s) {
  return fmt::format(
      "{{\"count\": {}, \"mean_abs\": {}, \"rms\": {}, \"max_abs\": {}, \"p95\": {}, \"bias\": {}, "
      "\"scatter\": {}}}",
      s.count, num(s.mean_abs), num(s.rms), num(s.max_abs), num(s.p95), num(s.bias), num(s.scatter));
}

double need_number(const detail::JsonValue& obj, const std::string& key, const std::string& where) {
  const detail::JsonValue* v = obj.find(key);
  if (v == nullptr || !v->is_number()) {
    throw io::InputError(fmt::format("{}: key '{}' is missing or not a number", where, key));
  }
  return v->number();
}

}  // namespace

std::string evaluation_to_json(const Evaluation& ev, bool per_snapshot) {
  std::string out = fmt::format("{{\"value\": {}, \"relative_to_current\": {}, \"relative_to_capacity\": {}",
                                num(ev.value), stats_json(ev.current), stats_json(ev.capacity));
  std::vector<std::string> w;
  for (Eigen::Index i = 0; i < ev.estimator.weights_m2.size(); ++i) w.push_back(num(ev.estimator.weights_m2(i)));
  out += fmt::format(", \"estimator\": {{\"offset_m3\": {}, \"weights_m2\": [{}]}}",
                     num(ev.estimator.offset_m3), fmt::join(w, ", "));
  if (per_snapshot) {
    std::vector<std::string> rows;
    for (const SnapshotError& s : ev.snapshots) {
      rows.push_back(fmt::format("{{\"estimate_m3\": {}, \"reference_m3\": {}, \"relative_to_current\": {}, "
                                 "\"relative_to_capacity\": {}}}",
                                 num(s.estimate_m3), num(s.reference_m3), num(s.relative_to_current),
                                 num(s.relative_to_capacity)));
    }
    out += fmt::format(", \"snapshots\": [{}]", fmt::join(rows, ", "));
  }
  return out + "}";
}

std::string layout_report_to_json(const LayoutReport& r, bool per_snapshot) {
  const Layout& l = r.layout;
  std::vector<std::string> sensors;
  for (const SensorPosition& s : l.sensors) {
    sensors.push_back(fmt::format(
        "{{\"r_m\": {}, \"theta_deg\": {}, \"x_m\": {}, \"y_m\": {}, \"r_over_R\": {}}}",
        num(s.r_m), num(s.theta_rad * kDeg), num(s.x_m()), num(s.y_m()),
        num(s.r_over_radius(l.silo_radius_m))));
  }
  std::string out = fmt::format(
      "{{\"name\": {}, \"sensor_count\": {}, \"sensor_model\": {}, \"silo_radius_m\": {}, "
      "\"feasible\": {}, \"violation_m\": {},\n     \"sensors\": [{}]",
      json_quote(l.name), l.size(), json_quote(l.sensor_model), num(l.silo_radius_m),
      r.feasible ? "true" : "false", num(r.violation_m), fmt::join(sensors, ", "));
  if (r.evaluations > 0) {
    out += fmt::format(",\n     \"evaluations\": {}, \"wall_time_s\": {}, \"termination\": {}",
                       r.evaluations, num(r.wall_time_s), json_quote(r.termination));
  }
  if (r.train) out += ",\n     \"train\": " + evaluation_to_json(*r.train, per_snapshot);
  if (r.test) out += ",\n     \"test\": " + evaluation_to_json(*r.test, per_snapshot);
  return out + "}";
}

std::string layouts_to_json(const LayoutFileHeader& h, const std::vector<LayoutReport>& layouts,
                            bool per_snapshot) {
  std::string out = fmt::format(
      "{{\n  \"format\": {}, \"version\": {}, \"tool_version\": {},\n  \"estimator\": {}, "
      "\"objective\": {}, \"scale\": {}, \"train_snapshots\": {}, \"test_snapshots\": {},\n"
      "  \"global_algorithm\": {}, \"local_algorithm\": {},\n  \"layouts\": [",
      json_quote(kLayoutFormat), kLayoutFormatVersion, json_quote(h.tool_version),
      json_quote(h.estimator), json_quote(h.objective), json_quote(h.scale), h.train_snapshots,
      h.test_snapshots, json_quote(h.global_algorithm), json_quote(h.local_algorithm));
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    out += (i == 0 ? "\n    " : ",\n    ") + layout_report_to_json(layouts[i], per_snapshot);
  }
  return out + "\n  ]\n}\n";
}

std::vector<Layout> parse_layouts_json(const std::string& text, const std::string& where) {
  detail::JsonValue doc;
  try {
    doc = detail::parse_json(text);
  } catch (const detail::JsonError& e) {
    throw io::InputError(fmt::format("{}: not valid JSON: {}", where, e.what()));
  }
  const detail::JsonValue* format = doc.find("format");
  if (format == nullptr || !format->is_string() || format->string() != kLayoutFormat) {
    throw io::InputError(fmt::format("{}: not a layout file (key 'format' must be \"{}\")", where,
                                     kLayoutFormat));
  }
  if (need_number(doc, "version", where) > kLayoutFormatVersion) {
    throw io::InputError(fmt::format("{}: layout file version {} is newer than this silosense reads "
                                     "({})", where, need_number(doc, "version", where),
                                     kLayoutFormatVersion));
  }
  const detail::JsonValue* list = doc.find("layouts");
  if (list == nullptr || !list->is_array() || list->array().empty()) {
    throw io::InputError(fmt::format("{}: key 'layouts' must be a non-empty array", where));
  }
  std::vector<Layout> out;
  io::Problems problems;
  for (std::size_t i = 0; i < list->array().size(); ++i) {
    const detail::JsonValue& item = list->array()[i];
    const std::string at = fmt::format("{}: layouts[{}]", where, i);
    Layout l;
    l.silo_radius_m = need_number(item, "silo_radius_m", at);
    if (const auto* n = item.find("name"); n != nullptr && n->is_string()) l.name = n->string();
    if (const auto* m = item.find("sensor_model"); m != nullptr && m->is_string()) l.sensor_model = m->string();
    const detail::JsonValue* sensors = item.find("sensors");
    if (sensors == nullptr || !sensors->is_array()) {
      throw io::InputError(fmt::format("{}: key 'sensors' must be an array", at));
    }
    for (std::size_t s = 0; s < sensors->array().size(); ++s) {
      const detail::JsonValue& p = sensors->array()[s];
      const std::string sat = fmt::format("{}.sensors[{}]", at, s);
      // Polar keys win; x_m, y_m alone are accepted for hand-written layouts.
      if (p.find("r_m") != nullptr) {
        l.sensors.push_back({need_number(p, "r_m", sat), need_number(p, "theta_deg", sat) / kDeg});
      } else {
        l.sensors.push_back(SensorPosition::from_xy(need_number(p, "x_m", sat), need_number(p, "y_m", sat)));
      }
    }
    problems.append(l.check(at));
    out.push_back(std::move(l));
  }
  problems.throw_if_any();
  return out;
}

std::vector<Layout> read_layout_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw io::InputError(fmt::format("{}: cannot open the layout file", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_layouts_json(buffer.str(), path);
}

}  // namespace silosense::optimize
