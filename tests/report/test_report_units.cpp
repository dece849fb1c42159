// Unit tests of the report's parts: the Beverloo law, the measured rate, tables, base64, the
// layouts.json statistics reader, and the errors people see.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <numbers>

#include "document.h"
#include "layouts_file_stats.h"
#include "silosense/report/beverloo.h"
#include "silosense/report/report.h"
#include "table.h"

namespace silosense::report {
namespace {

using ::testing::HasSubstr;

// Reference: W = 0.58 * 800 * sqrt(9.81) * (0.1 - 1.5 * 0.01)^2.5 = 3.0612 kg/s, evaluated by hand
// (0.085^2.5 = 2.10642e-3, sqrt(9.81) = 3.13209); tolerance 1e-4 relative.
TEST(Beverloo, CircularGateMatchesTheHandValue) {
  io::Gate g;
  g.shape = "circle";
  g.radius_m = 0.05;
  const BeverlooEstimate e = beverloo_estimate({g}, 800.0, 0.01);
  EXPECT_DOUBLE_EQ(e.hydraulic_diameter_m, 0.1);
  EXPECT_NEAR(e.rate_kg_s, 3.0612, 3.0612e-4);
  EXPECT_FALSE(e.arching);
}

TEST(Beverloo, RectangleUsesTheHydraulicDiameter) {
  io::Gate g;
  g.size_x_m = 0.30;
  g.size_y_m = 0.10;
  EXPECT_NEAR(hydraulic_diameter_m(g), 0.15, 1e-12);  // 4 * 0.03 / 0.8
}

TEST(Beverloo, GateBelowKdArches) {
  io::Gate g;
  g.shape = "circle";
  g.radius_m = 0.01;
  const BeverlooEstimate e = beverloo_estimate({g}, 800.0, 0.02);
  EXPECT_EQ(e.rate_kg_s, 0.0);
  EXPECT_TRUE(e.arching);
}

TEST(Beverloo, MeasuredRateRecoversALinearDischarge) {
  std::vector<io::HistorySample> h;
  for (int i = 0; i <= 100; ++i) {
    io::HistorySample s;
    s.time_s = 0.1 * i;
    s.mass_inside_kg = s.time_s < 1.0 ? 500.0 : std::max(0.0, 500.0 - 40.0 * (s.time_s - 1.0));
    h.push_back(s);
  }
  const auto r = measured_rate(h, 1.0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NEAR(r->rate_kg_s, 40.0, 1e-9);
  EXPECT_NEAR(mass_at(h, 1.05), 498.0, 1e-9);
}

TEST(Table, CsvQuotesAndJsonNulls) {
  Table t{"t", "T", "caption", {{"name", "", ""}, {"v", "m", "g"}}, {}};
  t.add_row({Cell::str("a,\"b\""), Cell::num(std::nan(""), 2)});
  t.add_row({Cell::str("c"), Cell::num(1.23456, 2)});
  EXPECT_EQ(t.to_csv(),
            "name,g: v [m]\n\"a,\"\"b\"\"\",\n"
            "c,1.23456\n");
  // The first row, parsed back: the quoted text and the NaN as null.
  EXPECT_EQ(nlohmann::json::parse(t.to_json())["rows"][0],
            nlohmann::json::parse(R"(["a,\"b\"", null])"));
  EXPECT_THAT(t.to_html(), HasSubstr("colspan=\"1\" class=\"group\">g</th>"));
  EXPECT_THAT(t.to_markdown(), HasSubstr("| c | 1.23 |"));
}

TEST(Document, Base64KnownVectors) {
  EXPECT_EQ(base64_encode("Man"), "TWFu");
  EXPECT_EQ(base64_encode("Ma"), "TWE=");
  EXPECT_EQ(base64_encode("M"), "TQ==");
  EXPECT_EQ(base64_encode(""), "");
}

TEST(LayoutFileStats, ReadsTrainAndTestBlocks) {
  const std::string doc =
      R"({"format": "silosense-layouts", "version": 1, "estimator": "mean", "objective": "max",
    "train_snapshots": 12, "test_snapshots": 4,
    "layouts": [{"name": "optimized-k1", "sensors": [],
      "train": {"value": 0.02, "relative_to_current": {"count": 12, "mean_abs": 0.01, "max_abs": 0.02, "p95": 0.019, "bias": -0.001}},
      "test": {"value": 0.05, "relative_to_current": {"count": 4, "mean_abs": 0.03, "max_abs": 0.05, "p95": 0.05, "bias": 0.02}}},
      {"name": "x", "sensors": [{"r_m": 1e-1, "theta_deg": -2.5E1}]}]})";
  const LayoutFileStats s = parse_layout_file_stats(doc, "mem");
  ASSERT_EQ(s.layouts.size(), 2u);
  EXPECT_EQ(s.train_snapshots, 12u);
  ASSERT_TRUE(s.layouts[0].test.has_value());
  EXPECT_DOUBLE_EQ(s.layouts[0].test->value, 0.05);
  EXPECT_DOUBLE_EQ(s.layouts[0].train->bias, -0.001);
  EXPECT_FALSE(s.layouts[1].train.has_value());
  EXPECT_THROW(parse_layout_file_stats("{\"layouts\": [", "bad.json"), io::InputError);
}

TEST(LayoutFileStats, ErrorsNameTheFileAndTheKey) {
  auto error = [](const std::string& text) {
    try {
      parse_layout_file_stats(text, "l.json");
    } catch (const io::InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_THAT(error("{\"layouts\": [\n  {\"name\": }]}"),
              HasSubstr("l.json: not valid JSON: parse error at line 2"));
  EXPECT_THAT(error("{\"estimator\": \"mean\"}"),
              HasSubstr("l.json: /layouts: key is missing; expected an array"));
  EXPECT_THAT(error("{\"layouts\": 3}"),
              HasSubstr("l.json: /layouts: is a number; expected an array"));
  EXPECT_THAT(error("{\"layouts\": [[]]}"),
              HasSubstr("l.json: /layouts/0: is an array; expected an object"));
  EXPECT_THAT(error(std::string(300, '[') + std::string(300, ']')),
              HasSubstr("l.json: not valid JSON: arrays and objects nest deeper than 256"));
}

TEST(ReportOptions, NamesEveryProblem) {
  ReportOptions o;
  o.inputs = {"/nonexistent/run.h5"};
  o.random_draws = -1;
  o.settings.estimator = "magic";
  const io::Problems p = o.check();
  ASSERT_EQ(p.size(), 4u) << ::testing::PrintToString(p.lines());
  EXPECT_THAT(p.lines()[0], HasSubstr("/nonexistent/run.h5 does not exist"));
  EXPECT_THAT(p.lines()[1], HasSubstr("-o"));
  EXPECT_THAT(p.lines()[2], HasSubstr("--random-draws -1"));
  EXPECT_THAT(p.lines()[3], HasSubstr("--estimator"));
  EXPECT_THROW(write_report(o), io::InputError);
}

}  // namespace
}  // namespace silosense::report
