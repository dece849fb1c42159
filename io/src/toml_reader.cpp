#include "silosense/io/toml_reader.h"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace silosense::io {

bool Range::contains(double v) const {
  if (allow_infinity && v == std::numeric_limits<double>::infinity()) return true;
  if (!std::isfinite(v)) return false;
  const bool lo = min_open ? v > min : v >= min;
  const bool hi = max_open ? v < max : v <= max;
  return lo && hi;
}

std::string Range::text() const {
  const bool has_min = min > -1e307, has_max = max < 1e307;
  if (has_min && has_max)
    return fmt::format("in {}{:g}, {:g}{}", min_open ? "(" : "[", min, max, max_open ? ")" : "]");
  if (has_min)
    return fmt::format("{} {:g}{}", min_open ? ">" : ">=", min, allow_infinity ? " or inf" : "");
  if (has_max) return fmt::format("{} {:g}", max_open ? "<" : "<=", max);
  return "any finite number";
}

namespace {

// A single pass over the text that bounds the depth of the tree toml++ would build: the header's
// keys, the dotted key of each statement, and the arrays and inline tables around each value.
// Strings and comments are skipped; syntax errors are left to toml++ (the scan only has to stay
// in step with valid TOML, and to end on any text).
class NestingScan {
 public:
  NestingScan(std::string_view text, const std::string& name) : t_(text), name_(name) {}

  void run() {
    while (i_ < t_.size()) {
      if (state_ == State::kLineStart) {
        line_start();
      } else if (state_ == State::kKey) {
        key();
      } else {
        value();
      }
    }
  }

 private:
  enum class State { kLineStart, kKey, kValue };

  char at(std::size_t k) const { return k < t_.size() ? t_[k] : '\0'; }
  void advance() {
    if (t_[i_] == '\n') ++line_;
    ++i_;
  }
  void skip_comment() {
    while (i_ < t_.size() && t_[i_] != '\n') ++i_;
  }
  // A string starting at i_ (quote " or '), triple-quoted or not; i_ ends after it.
  void skip_string() {
    const char q = t_[i_];
    const bool triple = at(i_ + 1) == q && at(i_ + 2) == q;
    i_ += triple ? 3 : 1;
    while (i_ < t_.size()) {
      const char c = t_[i_];
      if (c == '\\' && q == '"') {
        advance();
        if (i_ < t_.size()) advance();
        continue;
      }
      if (c == q && (!triple || (at(i_ + 1) == q && at(i_ + 2) == q))) {
        i_ += triple ? 3 : 1;
        // A triple-quoted string may end in up to two more quotes ("""a"""" is a"").
        while (triple && at(i_) == q) ++i_;
        return;
      }
      if (c == '\n' && !triple) return;  // unterminated: toml++ reports it
      advance();
    }
  }
  int open_depth() const {
    int d = header_;
    for (const int k : keys_) d += k + 1;
    return d;
  }
  void check(int depth) {
    if (depth <= kMaxTomlDepth) return;
    throw InputError(fmt::format(
        "{}:{}: tables, dotted keys and arrays nest more than {} levels deep here; silosense's "
        "files nest a few levels: flatten the nesting (is this the right file?)",
        name_, line_, kMaxTomlDepth));
  }

  void line_start() {
    const char c = t_[i_];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      advance();
    } else if (c == '#') {
      skip_comment();
    } else if (c == '[') {
      header();
    } else {
      state_ = State::kKey;
      key_ = 1;
    }
  }

  // [a.b.c] or [[a.b.c]]: the tables every following statement sits in.
  void header() {
    const bool array = at(i_ + 1) == '[';
    i_ += array ? 2 : 1;
    int parts = 1;
    while (i_ < t_.size() && t_[i_] != ']' && t_[i_] != '\n') {
      if (t_[i_] == '"' || t_[i_] == '\'') {
        skip_string();
        continue;
      }
      if (t_[i_] == '.') check(++parts + (array ? 1 : 0));
      ++i_;
    }
    header_ = parts + (array ? 1 : 0);
    check(header_);
    while (i_ < t_.size() && t_[i_] != '\n' && t_[i_] != '#') ++i_;
  }

  // The key of a statement, at the top level or inside an inline table, up to its '='.
  void key() {
    const char c = t_[i_];
    if (c == '"' || c == '\'') {
      skip_string();
    } else if (c == '.') {
      ++key_;
      check(open_depth() + key_);
      ++i_;
    } else if (c == '=') {
      state_ = State::kValue;
      pending_ = key_;
      check(open_depth() + key_);
      ++i_;
    } else if (c == '}' && !stack_.empty() && stack_.back() == '{') {
      close();
    } else if (c == '\n') {
      // A key with no value (a syntax error) or a newline in an inline table.
      if (stack_.empty()) state_ = State::kLineStart;
      advance();
    } else if (c == '#') {
      skip_comment();
    } else {
      ++i_;
    }
  }

  void close() {
    stack_.pop_back();
    keys_.pop_back();
    ++i_;
    state_ = State::kValue;
  }

  void value() {
    const char c = t_[i_];
    if (c == '"' || c == '\'') {
      skip_string();
    } else if (c == '[' || c == '{') {
      stack_.push_back(c);
      keys_.push_back(pending_);
      pending_ = 0;
      check(open_depth());
      ++i_;
      if (c == '{') {
        state_ = State::kKey;
        key_ = 1;
      }
    } else if ((c == ']' || c == '}') && !stack_.empty()) {
      close();
    } else if (c == ',' && !stack_.empty() && stack_.back() == '{') {
      state_ = State::kKey;
      key_ = 1;
      ++i_;
    } else if (c == '#') {
      skip_comment();
    } else if (c == '\n') {
      if (stack_.empty()) state_ = State::kLineStart;
      advance();
    } else {
      ++i_;
    }
  }

  std::string_view t_;
  const std::string& name_;
  std::size_t i_ = 0;
  std::size_t line_ = 1;
  State state_ = State::kLineStart;
  int header_ = 0;           // levels of the current [header]
  int key_ = 0;              // parts of the key being read
  int pending_ = 0;          // parts of the key whose value comes next
  std::vector<char> stack_;  // open '[' and '{' of the current value
  std::vector<int> keys_;    // parts of the key each open container is the value of
};

}  // namespace

void check_toml_nesting(std::string_view text, const std::string& name) {
  NestingScan(text, name).run();
}

TomlDocument parse_toml_text(std::string text, const std::string& name) {
  if (text.size() > kMaxTomlBytes)
    throw InputError(fmt::format(
        "{}: {} bytes, more than the {} MiB silosense reads from a TOML file; its files are a few "
        "kB (a particle list a few MiB): is it the right file?",
        name, text.size(), kMaxTomlBytes >> 20));
  check_toml_nesting(text, name);
  TomlDocument doc{name, std::move(text), {}};
  try {
    doc.root = toml::parse(doc.text, name);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}; fix the syntax at that line",
                                 name, b.line, b.column, e.description()));
  }
  return doc;
}

TomlDocument parse_toml_file(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxTomlBytes)
    throw InputError(fmt::format(
        "{}: {} bytes, more than the {} MiB silosense reads from a TOML file; its files are a few "
        "kB (a particle list a few MiB): is it the right file?",
        path, size, kMaxTomlBytes >> 20));
  std::ifstream is(path);
  if (!is) throw InputError(fmt::format("{}: cannot open the scenario file; check the path", path));
  std::stringstream ss;
  ss << is.rdbuf();
  return parse_toml_text(ss.str(), path);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::optional<std::string> closest_word(std::string_view word,
                                        const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_d = 0;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (!best || d < best_d) {
      best = c;
      best_d = d;
    }
  }
  // Beyond about a third of the word it is a different word, not a typo.
  if (best && best_d <= std::max<std::size_t>(2, word.size() / 3)) return best;
  return std::nullopt;
}

namespace {
std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}
std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}
std::optional<double> as_number(const toml::node& n) {
  if (auto v = n.value_exact<double>()) return *v;
  if (auto v = n.value_exact<std::int64_t>()) return static_cast<double>(*v);
  return std::nullopt;
}
}  // namespace

TableReader::TableReader(const toml::table& table, std::string path, std::string prefix,
                         Problems& problems)
    : table_(&table), path_(std::move(path)), prefix_(std::move(prefix)), problems_(&problems) {}

std::string TableReader::dotted(std::string_view key) const {
  if (prefix_.empty()) return std::string(key);
  return key.empty() ? prefix_ : prefix_ + "." + std::string(key);
}

std::string TableReader::where(std::string_view key) const {
  const toml::node* n = key.empty() ? nullptr : table_->get(key);
  const auto& src = n ? n->source() : table_->source();
  if (src.begin.line == 0) return path_;
  return fmt::format("{}:{}", path_, src.begin.line);
}

void TableReader::problem(std::string_view key, const std::string& message) {
  problems_->add(fmt::format("{}: '{}': {}", where(key), dotted(key), message));
}

const toml::node* TableReader::get(std::string_view key) {
  known_.emplace_back(key);
  return table_->get(key);
}

bool TableReader::has(std::string_view key) const { return table_->contains(key); }

void TableReader::wrong_type(std::string_view key, std::string_view expected) {
  problem(key, fmt::format("expected {}, found {}", expected, type_name(*table_->get(key))));
}

std::optional<double> TableReader::optional_number(std::string_view key, Range range,
                                                   std::string_view unit) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  auto v = as_number(*n);
  if (!v) {
    wrong_type(key, "a number");
    return std::nullopt;
  }
  if (!range.contains(*v)) {
    problem(key, fmt::format("value {:g}{}{} is out of range; allowed: {}", *v,
                             unit.empty() ? "" : " ", unit, range.text()));
    return std::nullopt;
  }
  return v;
}

double TableReader::number(std::string_view key, double fallback, Range range,
                           std::string_view unit) {
  return optional_number(key, range, unit).value_or(fallback);
}

double TableReader::required_number(std::string_view key, Range range, std::string_view unit,
                                    double fallback) {
  if (!has(key)) {
    get(key);
    problems_->add(fmt::format("{}: missing key '{}' (a number {}{}{}); add it to [{}]", where(),
                               dotted(key), range.text(), unit.empty() ? "" : ", ", unit,
                               prefix_.empty() ? "the top level" : prefix_));
    return fallback;
  }
  return optional_number(key, range, unit).value_or(fallback);
}

std::optional<std::int64_t> TableReader::optional_integer(std::string_view key, std::int64_t min,
                                                          std::int64_t max) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  auto v = n->value_exact<std::int64_t>();
  if (!v) {
    wrong_type(key, "an integer");
    return std::nullopt;
  }
  if (*v < min || *v > max) {
    problem(key,
            fmt::format("value {} is out of range; allowed: integers in [{}, {}]", *v, min, max));
    return std::nullopt;
  }
  return v;
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                                  std::int64_t max) {
  return optional_integer(key, min, max).value_or(fallback);
}

bool TableReader::boolean(std::string_view key, bool fallback) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  if (auto v = n->value_exact<bool>()) return *v;
  wrong_type(key, "true or false");
  return fallback;
}

std::string TableReader::string(std::string_view key, std::string fallback) {
  const toml::node* n = get(key);
  if (!n) return fallback;
  if (auto v = n->value_exact<std::string>()) return *v;
  wrong_type(key, "a string");
  return fallback;
}

std::optional<std::string> TableReader::optional_choice(std::string_view key,
                                                        const std::vector<std::string>& allowed) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  auto v = n->value_exact<std::string>();
  if (!v) {
    wrong_type(key, "a string, one of: " + join(allowed));
    return std::nullopt;
  }
  if (std::find(allowed.begin(), allowed.end(), *v) != allowed.end()) return *v;
  const auto near = closest_word(*v, allowed);
  problem(key,
          fmt::format("unknown value \"{}\"{}; allowed: {}", *v,
                      near ? fmt::format(" (did you mean \"{}\"?)", *near) : "", join(allowed)));
  return std::nullopt;
}

std::string TableReader::choice(std::string_view key, std::string fallback,
                                const std::vector<std::string>& allowed) {
  return optional_choice(key, allowed).value_or(std::move(fallback));
}

std::optional<std::variant<double, std::string>> TableReader::number_or_word(
    std::string_view key, Range range, const std::vector<std::string>& words) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (auto s = n->value_exact<std::string>()) {
    if (std::find(words.begin(), words.end(), *s) != words.end())
      return std::variant<double, std::string>(*s);
    problem(key, fmt::format("\"{}\" is not allowed; give a number {} or one of: {}", *s,
                             range.text(), join(words)));
    return std::nullopt;
  }
  auto v = as_number(*n);
  if (!v) {
    wrong_type(key, "a number or one of: " + join(words));
    return std::nullopt;
  }
  if (!range.contains(*v)) {
    problem(key, fmt::format("value {:g} is out of range; allowed: {}", *v, range.text()));
    return std::nullopt;
  }
  return std::variant<double, std::string>(*v);
}

std::optional<std::vector<double>> TableReader::numbers(std::string_view key, Range range) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  if (!arr) {
    wrong_type(key, "an array of numbers");
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = as_number((*arr)[i]);
    if (!v) {
      problem(key, fmt::format("element {} is {}, expected a number", i, type_name((*arr)[i])));
      return std::nullopt;
    }
    if (!range.contains(*v)) {
      problem(key,
              fmt::format("element {} = {:g} is out of range; allowed: {}", i, *v, range.text()));
      return std::nullopt;
    }
    out.push_back(*v);
  }
  return out;
}

std::optional<std::vector<std::string>> TableReader::strings(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  if (!arr) {
    wrong_type(key, "an array of strings");
    return std::nullopt;
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = (*arr)[i].value_exact<std::string>();
    if (!v) {
      problem(key, fmt::format("element {} is {}, expected a string", i, type_name((*arr)[i])));
      return std::nullopt;
    }
    out.push_back(*v);
  }
  return out;
}

std::optional<std::vector<std::int64_t>> TableReader::integers(std::string_view key,
                                                               std::int64_t min, std::int64_t max) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  if (!arr) {
    wrong_type(key, "an array of integers");
    return std::nullopt;
  }
  std::vector<std::int64_t> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    auto v = (*arr)[i].value_exact<std::int64_t>();
    if (!v) {
      problem(key, fmt::format("element {} is {}, expected an integer", i, type_name((*arr)[i])));
      return std::nullopt;
    }
    if (*v < min || *v > max) {
      problem(key, fmt::format("element {} = {} is out of range; allowed: integers in [{}, {}]", i,
                               *v, min, max));
      return std::nullopt;
    }
    out.push_back(*v);
  }
  return out;
}

std::optional<Vec3> TableReader::vec3(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  Vec3 out{};
  if (!arr || arr->size() != 3) {
    problem(key, "expected an array of 3 numbers [x, y, z] in metres (or m/s, rad/s)");
    return std::nullopt;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    auto v = as_number((*arr)[i]);
    if (!v || !std::isfinite(*v)) {
      problem(key, fmt::format("element {} is not a finite number", i));
      return std::nullopt;
    }
    out[i] = *v;
  }
  return out;
}

std::optional<std::vector<Vec3>> TableReader::vec3_list(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  const auto* arr = n->as_array();
  if (!arr) {
    wrong_type(key, "an array of [x, y, z] points");
    return std::nullopt;
  }
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* p = (*arr)[i].as_array();
    Vec3 v{};
    bool ok = p && p->size() == 3;
    for (std::size_t k = 0; ok && k < 3; ++k) {
      auto c = as_number((*p)[k]);
      ok = c && std::isfinite(*c);
      if (ok) v[k] = *c;
    }
    if (!ok) {
      problem(key, fmt::format("point {} is not an array of 3 finite numbers [x, y, z]", i));
      return std::nullopt;
    }
    out.push_back(v);
  }
  return out;
}

std::optional<TableReader> TableReader::table(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  if (const auto* t = n->as_table()) return TableReader(*t, path_, dotted(key), *problems_);
  wrong_type(key, fmt::format("a table [{}]", dotted(key)));
  return std::nullopt;
}

std::vector<TableReader> TableReader::array_of_tables(std::string_view key) {
  std::vector<TableReader> out;
  const toml::node* n = get(key);
  if (!n) return out;
  const auto* arr = n->as_array();
  if (!arr) {
    wrong_type(key, fmt::format("an array of tables [[{}]]", dotted(key)));
    return out;
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    if (const auto* t = (*arr)[i].as_table())
      out.emplace_back(*t, path_, fmt::format("{}[{}]", dotted(key), i), *problems_);
    else
      problem(key, fmt::format("element {} is {}, expected a table", i, type_name((*arr)[i])));
  }
  return out;
}

std::vector<std::pair<std::string, TableReader>> TableReader::named_tables(std::string_view key) {
  std::vector<std::pair<std::string, TableReader>> out;
  auto outer = table(key);
  if (!outer) return out;
  for (const auto& [name, node] : *outer->table_) {
    const std::string s(name.str());
    outer->known_.push_back(s);
    if (const auto* t = node.as_table())
      out.emplace_back(s, TableReader(*t, path_, outer->dotted(s), *problems_));
    else
      outer->problem(
          s, fmt::format("expected a table [{}], found {}", outer->dotted(s), type_name(node)));
  }
  return out;
}

void TableReader::finish() {
  for (const auto& [k, node] : *table_) {
    const std::string key(k.str());
    if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
    const auto near = closest_word(key, known_);
    std::vector<std::string> valid = known_;
    std::sort(valid.begin(), valid.end());
    valid.erase(std::unique(valid.begin(), valid.end()), valid.end());
    problems_->add(fmt::format("{}: unknown key '{}'{}; valid keys in [{}]: {}", where(key),
                               dotted(key), near ? fmt::format(" (did you mean '{}'?)", *near) : "",
                               prefix_.empty() ? "top level" : prefix_, join(valid)));
  }
}

}  // namespace silosense::io
