#pragma once
// Strict reading of TOML scenario files. Every getter records its key as valid for that table;
// finish() then reports each key that no getter asked for, with its file:line and the closest
// valid key. Problems are collected, never thrown one by one, so a user sees all of them at once.
#include <toml++/toml.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "silosense/io/errors.h"
#include "silosense/io/snapshot.h"

namespace silosense::io {

// An allowed interval for a number, printed in messages ("> 0", "in [0, 1)").
struct Range {
  double min = -1e308;
  double max = 1e308;
  bool min_open = false;
  bool max_open = false;
  bool allow_infinity = false;  // TOML `inf` accepted (a rigid wall's stiffness)
  static Range positive_or_infinite() { return {0.0, 1e308, true, false, true}; }
  static Range positive() { return {0.0, 1e308, true, false}; }
  static Range non_negative() { return {0.0, 1e308, false, false}; }
  static Range closed(double a, double b) { return {a, b, false, false}; }
  static Range open(double a, double b) { return {a, b, true, true}; }
  static Range half_open(double a, double b) { return {a, b, false, true}; }
  static Range any() { return {}; }
  bool contains(double v) const;
  std::string text() const;
};

struct TomlDocument {
  std::string path;
  std::string text;
  toml::table root;
};

// Limits on what a TOML file may be, checked before toml++ sees the text. toml++ builds and frees
// its tree recursively, so a header or dotted key some 60,000 levels deep overflows the stack
// (30,000 still parses); ours nest a few levels, so 256 leaves ample room. A scenario with an
// explicit particle list is a few MiB; past 16 MiB the tree alone would take gigabytes.
inline constexpr int kMaxTomlDepth = 256;
inline constexpr std::size_t kMaxTomlBytes = std::size_t{16} << 20;

// Throws InputError "NAME:LINE: ... nest N levels deep" when headers, dotted keys, inline tables
// and arrays together nest deeper than kMaxTomlDepth anywhere in `text` (an upper bound: a
// container and the key that names it each count as a level).
void check_toml_nesting(std::string_view text, const std::string& name);

// Parses a file; a syntax error becomes InputError "FILE:LINE:COL: <what> ". A file larger than
// kMaxTomlBytes or nested deeper than kMaxTomlDepth is refused before it is parsed.
TomlDocument parse_toml_file(const std::string& path);
// Parses text held in memory (embedded presets, tests); `name` stands for the file in messages.
TomlDocument parse_toml_text(std::string text, const std::string& name);

// Edit distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b);
// The closest of `candidates` to `word`, when it is close enough to be a likely typo.
std::optional<std::string> closest_word(std::string_view word,
                                        const std::vector<std::string>& candidates);

class TableReader {
 public:
  // `prefix` is the dotted path of this table ("run", "material.corn", "particle[3]").
  TableReader(const toml::table& table, std::string path, std::string prefix, Problems& problems);

  double number(std::string_view key, double fallback, Range range = Range::any(),
                std::string_view unit = "");
  std::optional<double> optional_number(std::string_view key, Range range = Range::any(),
                                        std::string_view unit = "");
  // A missing required key is a problem; returns the fallback so parsing can go on.
  double required_number(std::string_view key, Range range = Range::any(),
                         std::string_view unit = "", double fallback = 0.0);
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max);
  std::optional<std::int64_t> optional_integer(std::string_view key, std::int64_t min,
                                               std::int64_t max);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string fallback);
  // A word from a fixed list; anything else names the list (and the closest entry).
  std::string choice(std::string_view key, std::string fallback,
                     const std::vector<std::string>& allowed);
  std::optional<std::string> optional_choice(std::string_view key,
                                             const std::vector<std::string>& allowed);
  // A number, or one of the listed words (e.g. time_step_s = "auto").
  std::optional<std::variant<double, std::string>> number_or_word(
      std::string_view key, Range range, const std::vector<std::string>& words);
  std::optional<Vec3> vec3(std::string_view key);
  std::optional<std::vector<double>> numbers(std::string_view key, Range range = Range::any());
  std::optional<std::vector<Vec3>> vec3_list(std::string_view key);
  std::optional<std::vector<std::string>> strings(std::string_view key);
  std::optional<std::vector<std::int64_t>> integers(std::string_view key, std::int64_t min,
                                                    std::int64_t max);

  // Sub-tables: `[key]`, `[[key]]`, and `[key.NAME]` tables keyed by name.
  std::optional<TableReader> table(std::string_view key);
  std::vector<TableReader> array_of_tables(std::string_view key);
  std::vector<std::pair<std::string, TableReader>> named_tables(std::string_view key);

  bool has(std::string_view key) const;
  // Reports keys that no getter asked for. Call after every getter of this table.
  void finish();

  // "FILE:LINE" of the key (or of the table when the key is absent).
  std::string where(std::string_view key = {}) const;
  std::string dotted(std::string_view key) const;
  void problem(std::string_view key, const std::string& message);
  const std::string& path() const { return path_; }

 private:
  const toml::node* get(std::string_view key);
  void wrong_type(std::string_view key, std::string_view expected);

  const toml::table* table_;
  std::string path_;
  std::string prefix_;
  Problems* problems_;
  std::vector<std::string> known_;
};

}  // namespace silosense::io
