#include "silosense/io/ensemble_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"
#include "silosense/io/toml_reader.h"

namespace silosense::io {
namespace fs = std::filesystem;

namespace {

constexpr const char* kStatusNames[] = {"pending", "running", "done", "failed"};

// Every member of `node` must be one of `known`; the first other one is named by its pointer.
void reject_unknown(const JsonNode& node, const std::vector<std::string>& known) {
  for (const auto& [key, value] : node.json().items()) {
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const auto near = closest_word(key, known);
    node.at(key).fail(fmt::format("unknown key{}; an ensemble file has: {}",
                                  near ? fmt::format(" (did you mean \"{}\"?)", *near) : "",
                                  fmt::join(known, ", ")));
  }
}

MemberStatus parse_status(const JsonNode& node) {
  const std::string s = node.string();
  for (int i = 0; i < 4; ++i)
    if (s == kStatusNames[i]) return static_cast<MemberStatus>(i);
  node.fail(fmt::format("unknown status \"{}\"; one of: pending, running, done, failed", s));
}

EnsembleMember parse_member(const JsonNode& m, const std::vector<std::string>& axes) {
  m.expect_object();
  reject_unknown(m, {"name", "parameters", "status", "scenario", "run", "surface", "log",
                     "wall_time_s", "error"});
  EnsembleMember out;
  out.name = m.string_at("name");
  const JsonNode params = m.at("parameters", "an object of axis: value");
  params.expect_object();
  for (const auto& axis : axes) out.parameters.emplace_back(axis, params.string_at(axis));
  for (const auto& [key, value] : params.json().items())
    if (std::find(axes.begin(), axes.end(), key) == axes.end())
      params.at(key).fail("is not one of the ensemble's axes (/axes); remove it or add the axis");
  out.status = parse_status(m.at("status", "a string"));
  out.scenario = m.string_at("scenario");
  out.run = m.string_at("run");
  out.surface = m.string_at("surface");
  out.log = m.string_at("log");
  // Seconds a member ran; within a century, so that a damaged value is named, not summed.
  out.wall_time_s = m.number_at("wall_time_s", 0.0, 3.2e9);
  out.error = m.string_at("error");
  return out;
}

nlohmann::ordered_json member_json(const EnsembleMember& m) {
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const auto& [axis, value] : m.parameters) params[axis] = value;
  return {{"name", m.name},
          {"parameters", params},
          {"status", member_status_name(m.status)},
          {"scenario", m.scenario},
          {"run", m.run},
          {"surface", m.surface},
          {"log", m.log},
          {"wall_time_s", m.wall_time_s},
          {"error", m.error}};
}

}  // namespace

std::string member_status_name(MemberStatus s) { return kStatusNames[static_cast<int>(s)]; }

std::optional<std::string> EnsembleMember::parameter(const std::string& axis) const {
  for (const auto& [axis_name, value] : parameters)
    if (axis_name == axis) return value;
  return std::nullopt;
}

std::string Ensemble::path_of(const std::string& relative) const {
  if (directory.empty()) return relative;
  return (fs::path(directory) / relative).string();
}

void write_ensemble_file(const std::string& directory, const Ensemble& e) {
  nlohmann::ordered_json members = nlohmann::ordered_json::array();
  for (const auto& m : e.members) members.push_back(member_json(m));
  const nlohmann::ordered_json doc{{"format", kEnsembleFormat},
                                   {"version", kEnsembleVersion},
                                   {"name", e.name},
                                   {"base_scenario", e.base_scenario},
                                   {"source", e.source},
                                   {"tool_version", e.tool_version},
                                   {"axes", e.axes},
                                   {"members", members}};
  const fs::path target = fs::path(directory) / kEnsembleFileName;
  // A temporary name of this process in the same folder, renamed over the file: a reader (or a
  // crash) sees the old file or the new one, never half of one.
  const fs::path tmp = fs::path(directory) / fmt::format(".{}.{}.tmp", kEnsembleFileName, getpid());
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    os << json_text(doc);
    os.flush();
    if (!os)
      throw RuntimeFailure(
          fmt::format("{}: cannot write the ensemble file (disk full or no "
                      "permission?)",
                      tmp.string()));
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RuntimeFailure(
        fmt::format("{}: cannot replace the ensemble file: {}", target.string(), ec.message()));
  }
}

Ensemble read_ensemble_file(const std::string& path) {
  const fs::path file =
      fs::is_directory(path) ? fs::path(path) / kEnsembleFileName : fs::path(path);
  const std::string where = file.string();
  const nlohmann::json doc = read_json_file(where, "the ensemble file (ensemble.json)");
  const JsonNode root(doc, where);
  root.expect_object();
  reject_unknown(root, {"format", "version", "name", "base_scenario", "source", "tool_version",
                        "axes", "members"});
  if (root.string_at("format") != kEnsembleFormat)
    root.at("format").fail(
        fmt::format("is \"{}\"; expected \"{}\" (is this an ensemble.json of silosense?)",
                    root.string_at("format"), kEnsembleFormat));
  const JsonNode version = root.at("version", "an integer");
  if (version.number() != kEnsembleVersion)
    version.fail(
        fmt::format("version {} is not {}, the one this build reads; expand the "
                    "ensemble again with this build",
                    version.number(), kEnsembleVersion));
  Ensemble e;
  e.name = root.string_at("name");
  e.base_scenario = root.string_at("base_scenario");
  e.source = root.string_at("source");
  e.tool_version = root.string_at("tool_version");
  const JsonNode axes = root.at("axes", "an array of axis names");
  for (std::size_t i = 0; i < axes.size(); ++i) e.axes.push_back(axes.at(i).string());
  const JsonNode members = root.at("members", "an array of members");
  std::set<std::string> names;
  for (std::size_t i = 0; i < members.size(); ++i) {
    e.members.push_back(parse_member(members.at(i), e.axes));
    if (!names.insert(e.members.back().name).second)
      members.at(i).at("name").fail(
          fmt::format("member name \"{}\" appears twice", e.members.back().name));
  }
  e.directory = fs::absolute(file).parent_path().lexically_normal().string();
  return e;
}

bool is_ensemble_path(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec))
    return fs::is_regular_file(fs::path(path) / kEnsembleFileName, ec);
  return fs::path(path).filename() == kEnsembleFileName && fs::is_regular_file(path, ec);
}

}  // namespace silosense::io
