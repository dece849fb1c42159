// silosense inspect: what a snapshot file holds, for people (a table) and programs (--json).
// A damaged frame is listed with its problem rather than hiding the rest; the exit code is 2.
#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>

#include "command.h"
#include "silosense/io/errors.h"
#include "silosense/io/snapshot_file.h"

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
  } catch (const io::RuntimeFailure& e) {
    s.history_error = e.what();
  }
  return s;
}

// Minimal JSON writer: objects, arrays, strings (escaped, invalid UTF-8 replaced), numbers
// (non-finite as null), indented two spaces.
class JsonWriter {
 public:
  JsonWriter& begin_object() { return open('{'); }
  JsonWriter& end_object() { return close('}'); }
  JsonWriter& begin_array() { return open('['); }
  JsonWriter& end_array() { return close(']'); }
  JsonWriter& key(std::string_view k) {
    separate();
    quote(k);
    out_ += ": ";
    after_key_ = true;
    return *this;
  }
  JsonWriter& string(std::string_view v) {
    separate();
    quote(v);
    return *this;
  }
  JsonWriter& number(double v) {
    separate();
    out_ += std::isfinite(v) ? fmt::format("{}", v) : "null";
    return *this;
  }
  JsonWriter& integer(std::int64_t v) {
    separate();
    out_ += fmt::format("{}", v);
    return *this;
  }
  JsonWriter& null() {
    separate();
    out_ += "null";
    return *this;
  }
  // A short numeric array on one line, e.g. a corner [x, y, z].
  JsonWriter& vec3(const io::Vec3& v) {
    separate();
    out_ += '[';
    for (std::size_t k = 0; k < 3; ++k) {
      if (k > 0) out_ += ", ";
      out_ += std::isfinite(v[k]) ? fmt::format("{}", v[k]) : "null";
    }
    out_ += ']';
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  JsonWriter& open(char c) {
    separate();
    out_ += c;
    first_.push_back(true);
    return *this;
  }
  JsonWriter& close(char c) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) newline();
    out_ += c;
    return *this;
  }
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (first_.empty()) return;
    if (!first_.back()) out_ += ',';
    first_.back() = false;
    newline();
  }
  void newline() {
    out_ += '\n';
    out_.append(2 * first_.size(), ' ');
  }
  void quote(std::string_view s) {
    out_ += '"';
    std::size_t i = 0;
    while (i < s.size()) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c < 0x80) {
        switch (c) {
          case '"': out_ += "\\\""; break;
          case '\\': out_ += "\\\\"; break;
          case '\n': out_ += "\\n"; break;
          case '\r': out_ += "\\r"; break;
          case '\t': out_ += "\\t"; break;
          default:
            if (c < 0x20)
              out_ += fmt::format("\\u{:04x}", c);
            else
              out_ += static_cast<char>(c);
        }
        ++i;
        continue;
      }
      const std::size_t len = utf8_length(s, i);
      if (len == 0) {
        out_ += "\\ufffd";  // not UTF-8: JSON must be
        ++i;
      } else {
        out_.append(s.substr(i, len));
        i += len;
      }
    }
    out_ += '"';
  }
  // Length of the well-formed UTF-8 sequence at s[i] (lead byte >= 0x80), or 0.
  static std::size_t utf8_length(std::string_view s, std::size_t i) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3
                            : c >= 0xf0 && c <= 0xf4                             ? 4
                                                                                 : 0;
    if (len == 0 || i + len > s.size()) return 0;
    for (std::size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return 0;
    const auto c1 = static_cast<unsigned char>(s[i + 1]);
    // Overlong forms, surrogates and code points past U+10FFFF.
    if ((c == 0xe0 && c1 < 0xa0) || (c == 0xed && c1 > 0x9f) || (c == 0xf0 && c1 < 0x90) ||
        (c == 0xf4 && c1 > 0x8f))
      return 0;
    return len;
  }

  std::string out_;
  std::vector<bool> first_;  // per open container: nothing written in it yet
  bool after_key_ = false;
};

void write_json(const FileSummary& s) {
  JsonWriter j;
  j.begin_object();
  j.key("file").string(s.path);
  j.key("xdmf").string(io::xdmf_path_for(s.path));
  j.key("format").string(io::kSnapshotFormat);
  j.key("version").integer(s.info.format_version);
  j.key("scenario_name").string(s.info.scenario_name);
  j.key("scenario").string(s.info.scenario_text);
  j.key("tool_version").string(s.info.tool_version);
  j.key("silo");
  if (s.info.silo) {
    const auto& silo = *s.info.silo;
    j.begin_object();
    j.key("radius_m").number(silo.radius_m);
    j.key("height_m").number(silo.height_m);
    j.key("floor_z_m").number(silo.floor_z_m);
    j.key("gates").begin_array();
    for (const auto& g : silo.gates) {
      j.begin_object();
      j.key("name").string(g.name);
      j.key("shape").string(g.shape);
      j.key("center_x_m").number(g.center_x_m);
      j.key("center_y_m").number(g.center_y_m);
      j.key("size_x_m").number(g.size_x_m);
      j.key("size_y_m").number(g.size_y_m);
      j.key("radius_m").number(g.radius_m);
      j.key("area_m2").number(g.area_m2());
      j.key("open_time_s").number(g.open_time_s);
      j.end_object();
    }
    j.end_array();
    j.end_object();
  } else {
    j.null();
  }
  j.key("materials").begin_array();
  for (const auto& m : s.info.materials) {
    j.begin_object();
    j.key("name").string(m.name);
    j.key("properties").begin_object();
    for (const auto& [k, v] : m.properties) j.key(k).number(v);
    j.end_object();
    j.end_object();
  }
  j.end_array();
  j.key("history_length").integer(static_cast<std::int64_t>(s.history_length));
  if (!s.history_error.empty()) j.key("history_error").string(s.history_error);
  j.key("frame_count").integer(static_cast<std::int64_t>(s.frames.size()));
  j.key("frames").begin_array();
  for (const auto& f : s.frames) {
    j.begin_object();
    j.key("name").string(f.meta.name);
    j.key("time_s").number(f.meta.time_s);
    j.key("step").integer(f.meta.step);
    j.key("particle_count").integer(static_cast<std::int64_t>(f.meta.particle_count));
    j.key("discharged_mass_kg").number(f.meta.discharged_mass_kg);
    j.key("bounding_box_m");
    if (f.bounds) {
      j.begin_object();
      j.key("min").vec3((*f.bounds)[0]);
      j.key("max").vec3((*f.bounds)[1]);
      j.end_object();
    } else {
      j.null();
    }
    if (!f.error.empty()) j.key("error").string(f.error);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  fmt::print("{}\n", j.str());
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
    fmt::print("silo          radius {:g} m (diameter {:g} m), height {:g} m, floor at z = {:g} "
               "m, {} gate{}\n",
               silo.radius_m, 2 * silo.radius_m, silo.height_m, silo.floor_z_m,
               silo.gates.size(), silo.gates.size() == 1 ? "" : "s");
    for (const auto& g : silo.gates) {
      const std::string size = g.shape == "circle"
                                   ? fmt::format("circle r = {:g} m", g.radius_m)
                                   : fmt::format("{:g} x {:g} m", g.size_x_m, g.size_y_m);
      fmt::print("  gate        {}: {} at ({:g}, {:g}) m, {:.4g} m2, opens at t = {:g} s\n",
                 g.name, size, g.center_x_m, g.center_y_m, g.area_m2(), g.open_time_s);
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
  fmt::print("  {:<8} {:>12} {:>10} {:>10} {:>14}  {}\n", "frame", "time_s", "step",
             "particles", "discharged_kg", "bounding box of the spheres [m]");
  for (const auto& f : s.frames) {
    std::string box = "(empty)";
    if (f.bounds) {
      const auto& [lo, hi] = *f.bounds;
      box = fmt::format("x {:.4g}..{:.4g}  y {:.4g}..{:.4g}  z {:.4g}..{:.4g}", lo[0], hi[0],
                        lo[1], hi[1], lo[2], hi[2]);
    }
    if (!f.error.empty()) box = "DAMAGED: " + f.error;
    fmt::print("  {:<8} {:>12.6g} {:>10} {:>10} {:>14.6g}  {}\n", f.meta.name, f.meta.time_s,
               f.meta.step, f.meta.particle_count, f.meta.discharged_mass_kg, box);
  }
}

int run_inspect(const std::string& path, bool json) {
  const FileSummary s = summarize(path);
  if (json)
    write_json(s);
  else
    write_text(s);
  io::Problems problems;
  for (const auto& f : s.frames)
    if (!f.error.empty()) problems.add(f.error);
  if (!s.history_error.empty()) problems.add(path + ": /history: " + s.history_error);
  problems.throw_if_any();
  return kExitOk;
}

}  // namespace

void add_inspect_command(CLI::App& app, CommandAction& action) {
  auto* cmd = app.add_subcommand(
      "inspect", "Show what a snapshot file holds: silo, materials, frames, history");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("file", *path, "Snapshot file (RUN.h5)")->required();
  cmd->add_flag("--json", *json, "One JSON object on stdout instead of the table");
  cmd->footer("Exit code 2 when the file or one of its frames is damaged (each is named on "
              "stderr; the frame is still listed).");
  cmd->callback([&action, path, json] {
    action = [path, json] { return run_inspect(*path, *json); };
  });
}

}  // namespace silosense::app
