#include "layouts_file_stats.h"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <variant>

#include "silosense/io/errors.h"

namespace silosense::report {
namespace {

// Just enough JSON for the optimizer's own output: objects, arrays, strings, numbers, literals.
struct Json;
using JsonObject = std::map<std::string, Json>;
using JsonArray = std::vector<Json>;
struct Json {
  std::variant<std::nullptr_t, bool, double, std::string, std::shared_ptr<JsonArray>,
               std::shared_ptr<JsonObject>> v;
  const Json* get(const std::string& key) const {
    const auto* o = std::get_if<std::shared_ptr<JsonObject>>(&v);
    if (!o) return nullptr;
    const auto it = (*o)->find(key);
    return it == (*o)->end() ? nullptr : &it->second;
  }
  double number(double fallback = 0.0) const {
    const auto* d = std::get_if<double>(&v);
    return d ? *d : fallback;
  }
  std::string string() const {
    const auto* s = std::get_if<std::string>(&v);
    return s ? *s : std::string();
  }
  const JsonArray* array() const {
    const auto* a = std::get_if<std::shared_ptr<JsonArray>>(&v);
    return a ? a->get() : nullptr;
  }
};

class Parser {
 public:
  Parser(const std::string& text, const std::string& where) : s_(text), where_(where) {}
  Json parse_document() {
    Json j = value();
    skip();
    if (i_ != s_.size()) fail("trailing characters after the document");
    return j;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw io::InputError(fmt::format("{}: invalid JSON at character {}: {}", where_, i_, what));
  }
  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_;
  }
  bool eat(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  Json value() {
    skip();
    if (i_ >= s_.size()) fail("unexpected end");
    const char c = s_[i_];
    if (c == '{') return object();
    if (c == '[') return array();
    if (c == '"') return Json{string()};
    for (const auto& [word, val] : {std::pair<const char*, Json>{"true", Json{true}},
                                    {"false", Json{false}}, {"null", Json{nullptr}}}) {
      if (s_.compare(i_, std::char_traits<char>::length(word), word) == 0) {
        i_ += std::char_traits<char>::length(word);
        return val;
      }
    }
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    const double d = std::strtod(begin, &end);
    if (end == begin) fail(fmt::format("unexpected '{}'", c));
    i_ += static_cast<std::size_t>(end - begin);
    return Json{d};
  }
  std::string string() {
    if (!eat('"')) fail("expected a string");
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\' && i_ < s_.size()) {
        const char e = s_[i_++];
        if (e == 'n') c = '\n';
        else if (e == 't') c = '\t';
        else if (e == 'u') {  // names here are ASCII; keep a placeholder for anything else
          i_ += 4;
          c = '?';
        } else c = e;
      }
      out += c;
    }
    if (!eat('"')) fail("unterminated string");
    return out;
  }
  Json array() {
    eat('[');
    auto a = std::make_shared<JsonArray>();
    if (eat(']')) return Json{a};
    do a->push_back(value());
    while (eat(','));
    if (!eat(']')) fail("expected ',' or ']'");
    return Json{a};
  }
  Json object() {
    eat('{');
    auto o = std::make_shared<JsonObject>();
    if (eat('}')) return Json{o};
    do {
      skip();
      std::string key = string();
      if (!eat(':')) fail("expected ':'");
      (*o)[key] = value();
    } while (eat(','));
    if (!eat('}')) fail("expected ',' or '}'");
    return Json{o};
  }

  const std::string& s_;
  std::string where_;
  std::size_t i_ = 0;
};

std::optional<FileErrorStats> stats_of(const Json* block) {
  if (!block || !block->get("relative_to_current")) return std::nullopt;
  const Json& cur = *block->get("relative_to_current");
  auto num = [&](const char* key) { return cur.get(key) ? cur.get(key)->number() : 0.0; };
  FileErrorStats s;
  s.value = block->get("value") ? block->get("value")->number() : num("max_abs");
  s.count = static_cast<std::size_t>(num("count"));
  s.mean_abs = num("mean_abs");
  s.max_abs = num("max_abs");
  s.p95 = num("p95");
  s.bias = num("bias");
  return s;
}

}  // namespace

LayoutFileStats parse_layout_file_stats(const std::string& text, const std::string& where) {
  const Json doc = Parser(text, where).parse_document();
  LayoutFileStats out;
  auto str = [&](const char* key) { return doc.get(key) ? doc.get(key)->string() : std::string(); };
  out.estimator = str("estimator");
  out.objective = str("objective");
  out.scale = str("scale");
  out.train_snapshots = static_cast<std::size_t>(doc.get("train_snapshots") ? doc.get("train_snapshots")->number() : 0);
  out.test_snapshots = static_cast<std::size_t>(doc.get("test_snapshots") ? doc.get("test_snapshots")->number() : 0);
  const JsonArray* layouts = doc.get("layouts") ? doc.get("layouts")->array() : nullptr;
  if (!layouts) throw io::InputError(fmt::format("{}: no \"layouts\" array", where));
  for (const Json& l : *layouts) {
    LayoutFileEntry e;
    e.name = l.get("name") ? l.get("name")->string() : std::string();
    e.train = stats_of(l.get("train"));
    e.test = stats_of(l.get("test"));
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
