#pragma once
// layouts.json: what `silosense optimize` writes and `silosense evaluate --layout` reads back.
// Format "silosense-layouts", version 1 (docs/optimize.md): a header with the run's settings and
// one record per layout with its sensors (r, theta, x, y, r/R) and its errors on the training
// and test sets.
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
  std::string objective;   // aggregate name
  std::string scale;       // "current" or "capacity"
  std::size_t train_snapshots = 0;
  std::size_t test_snapshots = 0;
  std::string global_algorithm;
  std::string local_algorithm;
};

// The whole document. Per-snapshot errors are included when `per_snapshot` is set.
std::string layouts_to_json(const LayoutFileHeader& header, const std::vector<LayoutReport>& layouts,
                            bool per_snapshot = false);
// One layout record (an element of "layouts").
std::string layout_report_to_json(const LayoutReport& report, bool per_snapshot);
// The statistics block of one evaluation, as a JSON object (shared with evaluate --json).
std::string evaluation_to_json(const Evaluation& ev, bool per_snapshot);

// Reads every layout of a layouts.json. Throws io::InputError naming the file, the layout index
// and the key for a wrong format, a missing key or a sensor outside the wall.
std::vector<Layout> read_layout_file(const std::string& path);
std::vector<Layout> parse_layouts_json(const std::string& text, const std::string& where);

}  // namespace silosense::optimize
