#pragma once
// What layouts.json says about its layouts beyond their positions: the errors `silosense
// optimize` measured on its training and test runs. optimize::read_layout_file returns the
// layouts only, so the report reads these blocks itself (nlohmann::json, through io::parse_json).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace silosense::report {

struct FileErrorStats {
  double value = 0.0;  // the optimizer's aggregate (see LayoutFileStats::objective)
  std::size_t count = 0;
  double mean_abs = 0.0;
  double max_abs = 0.0;
  double p95 = 0.0;
  double bias = 0.0;
};

struct LayoutFileEntry {
  std::string name;
  std::optional<FileErrorStats> train;
  std::optional<FileErrorStats> test;
};

struct LayoutFileStats {
  std::string estimator;
  std::string objective;
  std::string scale;
  std::size_t train_snapshots = 0;
  std::size_t test_snapshots = 0;
  std::vector<LayoutFileEntry> layouts;  // in the file's order, as read_layout_file returns them
};

// Throws io::InputError naming the file and the line for malformed JSON, and the JSON pointer
// when layouts is not an array of objects.
LayoutFileStats read_layout_file_stats(const std::string& path);
LayoutFileStats parse_layout_file_stats(const std::string& text, const std::string& where);

}  // namespace silosense::report
