#pragma once
// Wording shared by figures, tables and the summary, so a measure is named the same everywhere.
#include <string>
#include <vector>

#include "silosense/optimize/layout.h"

namespace silosense::report {

struct ReportData;

// "mean height x pi R^2 (the thesis' method)", ...
std::string estimator_label(const std::string& estimator);
// The objective's aggregate as a reader says it: "maximum |error|", "95th percentile of |error|".
std::string aggregate_label(const std::string& aggregate);
// Short axis form: "max |e|".
std::string aggregate_short(const std::string& aggregate);
// "r = 0.533 m (r/R = 0.67), theta = 0 deg; r = ..." for the installer.
std::string positions_text(const optimize::Layout& layout);
// "a, b and c"
std::string join_and(const std::vector<std::string>& items);
// "12.3 %" with sensible digits for a fraction.
std::string pct(double fraction);

// The plain-language conclusion: a headline sentence and the bullet points after it.
struct SummaryText {
  std::string headline;
  std::vector<std::string> points;
  std::string recommended_layout;
  int recommended_sensors = 0;
  double recommended_error = 0.0;
  double one_sixth_d_error = 0.0;
};
SummaryText summary_text(const ReportData& d);

}  // namespace silosense::report
