#include "layouts_file_stats.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "silosense/io/errors.h"
#include "silosense/io/json_reader.h"

namespace silosense::report {
namespace {

// The optimizer writes NaN as null; a block it did not write reads as zero.
double number_or_zero(const nlohmann::json& obj, const char* key) {
  const auto it = obj.find(key);
  return it != obj.end() && it->is_number() ? it->get<double>() : 0.0;
}

std::optional<FileErrorStats> stats_of(const nlohmann::json& layout, const char* key) {
  const auto block = layout.find(key);
  if (block == layout.end() || !block->is_object()) return std::nullopt;
  const auto cur = block->find("relative_to_current");
  if (cur == block->end() || !cur->is_object()) return std::nullopt;
  FileErrorStats s;
  s.value =
      block->contains("value") ? number_or_zero(*block, "value") : number_or_zero(*cur, "max_abs");
  s.count = static_cast<std::size_t>(number_or_zero(*cur, "count"));
  s.mean_abs = number_or_zero(*cur, "mean_abs");
  s.max_abs = number_or_zero(*cur, "max_abs");
  s.p95 = number_or_zero(*cur, "p95");
  s.bias = number_or_zero(*cur, "bias");
  return s;
}

std::string string_or_empty(const nlohmann::json& obj, const char* key) {
  const auto it = obj.find(key);
  return it != obj.end() && it->is_string() ? it->get<std::string>() : std::string();
}

}  // namespace

LayoutFileStats parse_layout_file_stats(const std::string& text, const std::string& where) {
  const nlohmann::json doc = io::parse_json(text, where);
  const io::JsonNode root(doc, where);
  root.expect_object();
  LayoutFileStats out;
  out.estimator = string_or_empty(doc, "estimator");
  out.objective = string_or_empty(doc, "objective");
  out.scale = string_or_empty(doc, "scale");
  out.train_snapshots = static_cast<std::size_t>(number_or_zero(doc, "train_snapshots"));
  out.test_snapshots = static_cast<std::size_t>(number_or_zero(doc, "test_snapshots"));
  const io::JsonNode layouts = root.at("layouts", "an array of layouts");
  for (std::size_t i = 0; i < layouts.size(); ++i) {
    const io::JsonNode l = layouts.at(i);
    l.expect_object();
    LayoutFileEntry e;
    e.name = string_or_empty(l.json(), "name");
    e.train = stats_of(l.json(), "train");
    e.test = stats_of(l.json(), "test");
    out.layouts.push_back(std::move(e));
  }
  return out;
}

LayoutFileStats read_layout_file_stats(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(fmt::format("{}: cannot open the layouts file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_layout_file_stats(ss.str(), path);
}

}  // namespace silosense::report
