#pragma once
// layouts.json: what `silosense optimize` writes and `silosense evaluate --layout` reads back.
// Format "silosense-layouts", version 1 (docs/optimize.md): a header with the run's settings and
// one record per layout with its sensors (r, theta, x, y, r/R) and its errors on the training
// and test sets.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "silosense/optimize/objective.h"

namespace silosense::optimize {

inline constexpr const char* kLayoutFormat = "silosense-layouts";
inline constexpr int kLayoutFormatVersion = 1;

struct LayoutReport {
  Layout layout;
  bool feasible = true;
  double violation_m = 0.0;
  std::optional<Evaluation> train;
  std::optional<Evaluation> test;
  // Search bookkeeping (absent for heuristics).
  int evaluations = 0;
  double wall_time_s = 0.0;
  std::string termination;
};

struct LayoutFileHeader {
  std::string tool_version;
  std::string estimator;
  std::string objective;  // aggregate name
  std::string scale;      // "current" or "capacity"
  std::size_t train_snapshots = 0;
  std::size_t test_snapshots = 0;
  std::string global_algorithm;
  std::string local_algorithm;
};

// The whole document, keys in the order docs/optimize.md lists them. Per-snapshot errors are
// included when `per_snapshot` is set. Numbers are written at full precision; NaN as null.
nlohmann::ordered_json layouts_json(const LayoutFileHeader& header,
                                    const std::vector<LayoutReport>& layouts,
                                    bool per_snapshot = false);
// Its text (io::json_text: two-space indent, final newline).
std::string layouts_to_json(const LayoutFileHeader& header,
                            const std::vector<LayoutReport>& layouts, bool per_snapshot = false);
// One layout record (an element of "layouts").
nlohmann::ordered_json layout_report_json(const LayoutReport& report, bool per_snapshot);
// The statistics block of one evaluation (an element's "train" or "test").
nlohmann::ordered_json evaluation_json(const Evaluation& ev, bool per_snapshot);

// Reads every layout of a layouts.json. Throws io::InputError naming the file and the line for
// malformed JSON, the JSON pointer (/layouts/0/sensors/1/theta_deg) and the expected type for a
// missing or mistyped key, and the layout index for a sensor outside the wall.
std::vector<Layout> read_layout_file(const std::string& path);
std::vector<Layout> parse_layouts_json(const std::string& text, const std::string& where);

}  // namespace silosense::optimize
