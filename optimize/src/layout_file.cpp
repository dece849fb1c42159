#include "silosense/optimize/layout_file.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "silosense/io/json_reader.h"

namespace silosense::optimize {
namespace {

// Bounds on what a layout file may hold, so that a damaged or hand-edited value is refused by key
// rather than cast: lengths within 1 km (ten times the largest silos), angles within a turn each
// way, counts within 10^9.
constexpr double kMaxLengthM = 1000.0;
constexpr double kMaxAngleDeg = 360.0;
constexpr std::int64_t kMaxCount = 1'000'000'000;

constexpr double kDeg = 180.0 / std::numbers::pi;
using Json = nlohmann::ordered_json;

Json stats_json(const ErrorStats& s) {
  return {{"count", s.count},     {"mean_abs", s.mean_abs}, {"rms", s.rms},
          {"max_abs", s.max_abs}, {"p95", s.p95},           {"bias", s.bias},
          {"scatter", s.scatter}};
}

ErrorStats stats_from(const io::JsonNode& n) {
  auto num = [&](const char* key) {
    const io::JsonNode v = n.at(key, "a number or null");
    return v.json().is_null() ? NAN : v.number();
  };
  ErrorStats s;
  s.count = static_cast<std::size_t>(n.integer_at("count", 0, kMaxCount));
  s.mean_abs = num("mean_abs");
  s.rms = num("rms");
  s.max_abs = num("max_abs");
  s.p95 = num("p95");
  s.bias = num("bias");
  s.scatter = num("scatter");
  return s;
}

Evaluation evaluation_from(const io::JsonNode& n) {
  Evaluation ev;
  const io::JsonNode v = n.at("value", "a number or null");
  ev.value = v.json().is_null() ? NAN : v.number();
  ev.current = stats_from(n.at("relative_to_current", "an object"));
  ev.capacity = stats_from(n.at("relative_to_capacity", "an object"));
  return ev;
}

Json interval_json(const Interval& i) {
  return {{"value", i.value},
          {"lo", i.lo},
          {"hi", i.hi},
          {"decimals", interval_decimals(i)},
          {"text", percent_with_interval(i)}};
}

Interval interval_from(const io::JsonNode& n) {
  auto num = [&](const char* key) {
    const io::JsonNode v = n.at(key, "a number or null");
    return v.json().is_null() ? NAN : v.number();
  };
  return {num("value"), num("lo"), num("hi")};
}

// The document is an object whose "format" is ours; anything else is some other file.
void check_format(const nlohmann::json& doc, const std::string& where) {
  const auto format = doc.is_object() ? doc.find("format") : doc.end();
  if (doc.is_object() && format != doc.end() && format->is_string() && *format == kLayoutFormat)
    return;
  const std::string found = !doc.is_object()      ? "the document is not a JSON object"
                            : format == doc.end() ? "the document has no key 'format'"
                                                  : "found " + format->dump();
  throw io::InputError(fmt::format("{}: not a layout file (key 'format' must be \"{}\"; {})", where,
                                   kLayoutFormat, found));
}

}  // namespace

Json evaluation_json(const Evaluation& ev, bool per_snapshot) {
  Json out{{"value", ev.value},
           {"relative_to_current", stats_json(ev.current)},
           {"relative_to_capacity", stats_json(ev.capacity)}};
  Json weights = Json::array();
  for (Eigen::Index i = 0; i < ev.estimator.weights_m2.size(); ++i)
    weights.push_back(ev.estimator.weights_m2(i));
  out["estimator"] = {{"offset_m3", ev.estimator.offset_m3}, {"weights_m2", std::move(weights)}};
  if (per_snapshot) {
    Json rows = Json::array();
    for (const SnapshotError& s : ev.snapshots) {
      rows.push_back({{"estimate_m3", s.estimate_m3},
                      {"reference_m3", s.reference_m3},
                      {"relative_to_current", s.relative_to_current},
                      {"relative_to_capacity", s.relative_to_capacity}});
    }
    out["snapshots"] = std::move(rows);
  }
  return out;
}

Headline headline_of(const LayoutReport& r) {
  Headline h;
  const double train = r.train ? r.train->value : NAN;
  if (!r.held_out.empty()) {
    h.interval = r.held_out.back().interval;
    h.basis = "cross-validated";
  } else if (r.test) {
    h.interval = {r.test->value, r.test->value, r.test->value};
    h.basis = "held-out runs";
  } else {
    h.interval = {train, train, train};
    h.basis = "in-sample";
    h.in_sample = true;
  }
  h.overfit_ratio = h.in_sample || !(train > 0.0) ? NAN : h.interval.value / train;
  return h;
}

const LayoutReport* find_layout_report(const std::vector<LayoutReport>& reports,
                                       const std::string& name) {
  for (const LayoutReport& r : reports)
    if (r.layout.name == name) return &r;
  return nullptr;
}

namespace {
Json layout_record(const LayoutReport& r, bool per_snapshot, double install_rad) {
  const Layout& l = r.layout;
  Json sensors = Json::array();
  for (std::size_t i = 0; i < l.sensors.size(); ++i) {
    const SensorPosition& s = l.sensors[i];
    const SensorPosition a{s.r_m, s.theta_rad + install_rad};
    auto clean = [](double v) { return std::abs(v) < 1e-12 ? 0.0 : v; };
    const double theta = s.r_m == 0.0 ? 0.0 : std::remainder(a.theta_rad, 2 * std::numbers::pi);
    sensors.push_back(
        {{"name", sensor_name(i)},
         {"r_m", s.r_m},
         {"theta_deg", clean(s.r_m == 0.0 ? 0.0 : s.theta_rad * kDeg)},
         {"x_m", clean(s.x_m())},
         {"y_m", clean(s.y_m())},
         {"r_over_R", s.r_over_radius(l.silo_radius_m)},
         {"install",
          {{"theta_deg", clean(theta * kDeg)}, {"x_m", clean(a.x_m())}, {"y_m", clean(a.y_m())}}}});
  }
  Json out{{"name", l.name},
           {"sensor_count", l.size()},
           {"sensor_model", l.sensor_model},
           {"silo_radius_m", l.silo_radius_m},
           {"feasible", r.feasible},
           {"violation_m", r.violation_m},
           {"sensors", std::move(sensors)}};
  if (r.evaluations > 0) {
    out["evaluations"] = r.evaluations;
    out["wall_time_s"] = r.wall_time_s;
    out["termination"] = r.termination;
  }
  if (r.train) out["train"] = evaluation_json(*r.train, per_snapshot);
  if (r.test) out["test"] = evaluation_json(*r.test, per_snapshot);
  if (!r.held_out.empty()) {
    Json cv = Json::array();
    for (const auto& h : r.held_out) {
      Json members = Json::array();
      for (const auto& [name, v] : h.members) members.push_back({{"member", name}, {"value", v}});
      cv.push_back({{"scheme", h.scheme},
                    {"interval", interval_json(h.interval)},
                    {"relative_to_current", stats_json(h.pooled.current)},
                    {"relative_to_capacity", stats_json(h.pooled.capacity)},
                    {"members", std::move(members)}});
    }
    out["cross_validation"] = std::move(cv);
  }
  if (r.train) {
    const Headline h = headline_of(r);
    out["headline"] = {
        {"basis", h.basis},
        {"interval", interval_json(h.interval)},
        {"overfit_ratio", h.overfit_ratio},
        {"overfitted", std::isfinite(h.overfit_ratio) && h.overfit_ratio > kOverfitFactor}};
  }
  return out;
}
}  // namespace

Json layout_report_json(const LayoutReport& r, bool per_snapshot) {
  return layout_record(r, per_snapshot, 0.0);
}

Json run_settings_json(const RunSettings& s) {
  return {{"estimator", s.estimator},
          {"objective", s.objective},
          {"scale", s.scale},
          {"silo_height_m", s.silo_height_m},
          {"sensor", s.sensor},
          {"footprint_radius_m", s.footprint_radius_m},
          {"beam_half_angle_deg", s.beam_half_angle_deg},
          {"mount_height_m", s.mount_height_m},
          {"noise_sigma_m", s.noise_sigma_m},
          {"noise_bias_m", s.noise_bias_m},
          {"seed", s.seed},
          {"gate_angles_deg", s.gate_angles_deg},
          {"gate_angle_count", s.gate_angle_count},
          {"frame_stride", s.frame_stride},
          {"repose_angle_deg", s.repose_angle_deg},
          {"ridge_lambda", s.ridge_lambda},
          {"pod_modes", s.pod_modes},
          {"tin_wall", s.tin_wall},
          {"clearance", s.clearance},
          {"spacing", s.spacing},
          {"robust", s.robust},
          {"mount_tolerance", s.mount_tolerance}};
}

RunSettings run_settings_from_json(const io::JsonNode& n) {
  n.expect_object();
  RunSettings s;
  s.estimator = n.string_at("estimator");
  s.objective = n.string_at("objective");
  s.scale = n.string_at("scale");
  s.silo_height_m = n.number_at("silo_height_m", 0.0, kMaxLengthM);
  s.sensor = n.string_at("sensor");
  s.footprint_radius_m = n.number_at("footprint_radius_m", 0.0, kMaxLengthM);
  s.beam_half_angle_deg = n.number_at("beam_half_angle_deg", 0.0, 90.0);
  s.mount_height_m = n.number_at("mount_height_m", 0.0, kMaxLengthM);
  s.noise_sigma_m = n.number_at("noise_sigma_m", 0.0, kMaxLengthM);
  s.noise_bias_m = n.number_at("noise_bias_m", -kMaxLengthM, kMaxLengthM);
  // A seed is any 64-bit unsigned integer; 2^64 itself is the first double past them.
  s.seed = static_cast<std::uint64_t>(n.number_at("seed", 0.0, 18446744073709549568.0));
  const io::JsonNode angles = n.at("gate_angles_deg", "an array of numbers");
  for (std::size_t i = 0; i < angles.size(); ++i)
    s.gate_angles_deg.push_back(angles.at(i).number(-kMaxAngleDeg, kMaxAngleDeg));
  s.gate_angle_count = static_cast<int>(n.integer_at("gate_angle_count", 0, kMaxCount));
  s.frame_stride = static_cast<std::size_t>(n.integer_at("frame_stride", 1, kMaxCount));
  s.repose_angle_deg = n.number_at("repose_angle_deg", 0.0, 90.0);
  s.ridge_lambda = n.number_at("ridge_lambda", 0.0, 1e300);
  s.pod_modes = static_cast<int>(n.integer_at("pod_modes", 1, kMaxCount));
  s.tin_wall = n.string_at("tin_wall");
  s.clearance = n.string_at("clearance");
  s.spacing = n.string_at("spacing");
  s.robust = n.string_at("robust");
  s.mount_tolerance = n.string_at("mount_tolerance");
  return s;
}

Json layouts_json(const LayoutFileHeader& h, const std::vector<LayoutReport>& layouts,
                  bool per_snapshot) {
  Json list = Json::array();
  const double install = h.frame == "gate" ? h.install_gate_theta_deg / kDeg : 0.0;
  for (const LayoutReport& r : layouts) list.push_back(layout_record(r, per_snapshot, install));
  Json forbidden = Json::array();
  for (const ForbiddenZone& z : h.constraints.forbidden)
    forbidden.push_back({{"x_m", z.x_m}, {"y_m", z.y_m}, {"radius_m", z.radius_m}});
  Json axes = Json::object();
  for (const auto& [axis, values] : h.axes) axes[axis] = values;
  Json doc{{"format", kLayoutFormat},
           {"version", kLayoutFormatVersion},
           {"tool_version", h.tool_version},
           {"frame", h.frame},
           {"install_gate_theta_deg", h.install_gate_theta_deg},
           {"estimator", h.estimator},
           {"objective", h.objective},
           {"scale", h.scale},
           {"capacity_height_m", h.capacity_height_m},
           {"train_snapshots", h.train_snapshots},
           {"test_snapshots", h.test_snapshots},
           {"training_members", h.training_members},
           {"test_members", h.test_members},
           {"axes", axes},
           {"silo_diameter_m", h.silo_diameter_m},
           {"global_algorithm", h.global_algorithm},
           {"local_algorithm", h.local_algorithm},
           {"constraints",
            {{"wall_clearance_m", h.constraints.wall_clearance_m},
             {"min_spacing_m", h.constraints.min_spacing_m},
             {"forbidden", std::move(forbidden)}}},
           {"validation",
            {{"schemes", h.validation_schemes},
             {"folds", h.validation_folds},
             {"bootstrap_draws", h.bootstrap_draws},
             {"interval", "90 % percentile bootstrap over members"},
             {"chosen_sensors", h.chosen_sensors}}}};
  if (h.settings) doc["settings"] = run_settings_json(*h.settings);
  doc["layouts"] = std::move(list);
  return doc;
}

std::string layouts_to_json(const LayoutFileHeader& h, const std::vector<LayoutReport>& layouts,
                            bool per_snapshot) {
  return io::json_text(layouts_json(h, layouts, per_snapshot));
}

std::vector<Layout> parse_layouts_json(const std::string& text, const std::string& where) {
  return parse_layout_document(text, where).layouts;
}

LayoutDocument parse_layout_document(const std::string& text, const std::string& where) {
  const nlohmann::json doc = io::parse_json(text, where);
  check_format(doc, where);
  const io::JsonNode root(doc, where);
  if (const double version = root.number_at("version"); version > kLayoutFormatVersion) {
    throw io::InputError(
        fmt::format("{}: layout file version {} is newer than this silosense reads "
                    "({})",
                    where, version, kLayoutFormatVersion));
  }
  LayoutDocument d;
  d.version = static_cast<int>(root.number_at("version"));
  LayoutFileHeader& h = d.header;
  h.frame = "absolute";
  if (d.version >= 2) {
    h.tool_version = root.string_at("tool_version");
    h.frame = root.string_at("frame");
    if (h.frame != "gate" && h.frame != "absolute")
      root.at("frame").fail(fmt::format("is \"{}\"; expected \"gate\" or \"absolute\"", h.frame));
    h.install_gate_theta_deg =
        root.number_at("install_gate_theta_deg", -kMaxAngleDeg, kMaxAngleDeg);
    h.estimator = root.string_at("estimator");
    h.objective = root.string_at("objective");
    h.scale = root.string_at("scale");
    h.capacity_height_m = root.number_at("capacity_height_m", 0.0, kMaxLengthM);
    auto names = [&](const char* key) {
      std::vector<std::string> out;
      const io::JsonNode a = root.at(key, "an array of strings");
      for (std::size_t i = 0; i < a.size(); ++i) out.push_back(a.at(i).string());
      return out;
    };
    h.training_members = names("training_members");
    h.test_members = names("test_members");
    const io::JsonNode axes = root.at("axes", "an object");
    axes.expect_object();
    for (const auto& [axis, values] : axes.json().items()) {
      const io::JsonNode a = axes.at(axis, "an array of strings");
      std::vector<std::string> vs;
      for (std::size_t i = 0; i < a.size(); ++i) vs.push_back(a.at(i).string());
      h.axes.emplace_back(axis, std::move(vs));
    }
    h.silo_diameter_m = root.number_at("silo_diameter_m", 0.0, 2 * kMaxLengthM);
    const io::JsonNode c = root.at("constraints", "an object");
    h.constraints.wall_clearance_m = c.number_at("wall_clearance_m", 0.0, kMaxLengthM);
    h.constraints.min_spacing_m = c.number_at("min_spacing_m", 0.0, 2 * kMaxLengthM);
    const io::JsonNode zones = c.at("forbidden", "an array");
    for (std::size_t i = 0; i < zones.size(); ++i) {
      const io::JsonNode z = zones.at(i);
      h.constraints.forbidden.push_back({z.number_at("x_m", -kMaxLengthM, kMaxLengthM),
                                         z.number_at("y_m", -kMaxLengthM, kMaxLengthM),
                                         z.number_at("radius_m", 0.0, 2 * kMaxLengthM)});
    }
    const io::JsonNode v = root.at("validation", "an object");
    const io::JsonNode schemes = v.at("schemes", "an array of strings");
    for (std::size_t i = 0; i < schemes.size(); ++i)
      h.validation_schemes.push_back(schemes.at(i).string());
    h.validation_folds = static_cast<std::size_t>(v.integer_at("folds", 0, kMaxCount));
    h.bootstrap_draws = static_cast<int>(v.integer_at("bootstrap_draws", 0, kMaxCount));
    h.chosen_sensors = static_cast<int>(v.integer_at("chosen_sensors", 0, kMaxCount));
    if (const auto st = root.find("settings")) h.settings = run_settings_from_json(*st);
  }
  const io::JsonNode list = root.at("layouts", "a non-empty array");
  if (list.size() == 0) list.fail("is empty; expected at least one layout");
  std::vector<Layout>& out = d.layouts;
  io::Problems problems;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const io::JsonNode item = list.at(i);
    item.expect_object();
    const std::string at = fmt::format("{}: layouts[{}]", where, i);
    Layout l;
    l.silo_radius_m = item.number_at("silo_radius_m", 0.0, kMaxLengthM);
    if (const auto n = item.find("name")) l.name = n->string();
    if (const auto m = item.find("sensor_model")) l.sensor_model = m->string();
    const io::JsonNode sensors = item.at("sensors", "an array");
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      const io::JsonNode p = sensors.at(s);
      // Polar keys win; x_m, y_m alone are accepted for hand-written layouts.
      if (p.contains("r_m")) {
        l.sensors.push_back({p.number_at("r_m", 0.0, kMaxLengthM),
                             p.number_at("theta_deg", -kMaxAngleDeg, kMaxAngleDeg) / kDeg});
      } else {
        l.sensors.push_back(SensorPosition::from_xy(p.number_at("x_m", -kMaxLengthM, kMaxLengthM),
                                                    p.number_at("y_m", -kMaxLengthM, kMaxLengthM)));
      }
    }
    problems.append(l.check(at));
    LayoutReport rep;
    rep.layout = l;
    if (const auto f = item.find("feasible")) rep.feasible = f->boolean();
    if (const auto f = item.find("violation_m")) rep.violation_m = f->number();
    if (const auto f = item.find("evaluations"))
      rep.evaluations = static_cast<int>(f->integer(0, kMaxCount));
    if (const auto f = item.find("wall_time_s")) rep.wall_time_s = f->number();
    if (const auto f = item.find("termination")) rep.termination = f->string();
    if (const auto f = item.find("train")) rep.train = evaluation_from(*f);
    if (const auto f = item.find("test")) rep.test = evaluation_from(*f);
    if (const auto cv = item.find("cross_validation")) {
      for (std::size_t c = 0; c < cv->size(); ++c) {
        const io::JsonNode e = cv->at(c);
        LayoutReport::HeldOut ho;
        ho.scheme = e.string_at("scheme");
        ho.interval = interval_from(e.at("interval", "an object"));
        ho.pooled = {stats_from(e.at("relative_to_current", "an object")),
                     stats_from(e.at("relative_to_capacity", "an object"))};
        const io::JsonNode ms = e.at("members", "an array");
        for (std::size_t m = 0; m < ms.size(); ++m)
          ho.members.emplace_back(ms.at(m).string_at("member"), ms.at(m).number_at("value"));
        rep.held_out.push_back(std::move(ho));
      }
    }
    d.reports.push_back(std::move(rep));
    out.push_back(std::move(l));
    std::optional<Headline> headline;
    if (const auto hl = item.find("headline")) {
      Headline x;
      x.basis = hl->string_at("basis");
      x.in_sample = x.basis == "in-sample";
      x.interval = interval_from(hl->at("interval", "an object"));
      const io::JsonNode ratio = hl->at("overfit_ratio", "a number or null");
      x.overfit_ratio = ratio.json().is_null() ? NAN : ratio.number();
      headline = x;
    }
    d.headlines.push_back(headline);
  }
  problems.throw_if_any();
  return d;
}

LayoutDocument read_layout_document(const std::string& path) {
  return parse_layout_document(io::read_json_text(path, "the layout file"), path);
}

std::vector<Layout> read_layout_file(const std::string& path) {
  return parse_layouts_json(io::read_json_text(path, "the layout file"), path);
}

}  // namespace silosense::optimize
