// silosense calibrate end to end: bad input exits 2 naming the key and the fix; a calibration of
// a tiny silo against a discharge rate, interrupted and resumed, replays its log.
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "tiny_silo.h"

namespace silosense::test {
namespace {

std::string calibration(int evaluations, const std::string& parameter = "particle_friction") {
  return fmt::format(R"(scenario = "tiny_silo.toml"
algorithm = "bobyqa"
max_evaluations = {}
[[parameter]]
name = "{}"
min = 0.2
max = 0.8
start = 0.5
[[parameter]]
name = "damping_ratio"
min = 0.1
max = 0.6
start = 0.3
[target]
kind = "discharge_rate"
discharge_rate_kg_s = 2.0
)",
                     evaluations, parameter);
}

std::size_t count_lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

TEST(CalibrateCli, BadInputNamesTheKeyAndExits2) {
  write_text(temp_path("tiny_silo.toml"), kTinySilo);
  write_text(temp_path("bad.toml"), calibration(2, "friction"));
  auto r = run_silosense(
      fmt::format("calibrate {} -o {}", quoted(temp_path("bad.toml")), quoted(temp_path("out"))));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("parameter[0].name"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("particle_friction"), std::string::npos) << r.err;

  write_text(temp_path("no_scenario.toml"),
             "max_evaluations = 2\n[target]\nkind = \"discharge_rate\"\n");
  r = run_silosense(fmt::format("calibrate {} -o {}", quoted(temp_path("no_scenario.toml")),
                                quoted(temp_path("out"))));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("\"scenario\" is missing"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[[parameter]]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("discharge_rate_kg_s"), std::string::npos) << r.err;

  write_text(
      temp_path("bad_fit.toml"),
      "scenario = \"tiny_silo.toml\"\n[[parameter]]\nname = \"particle_friction\"\nmin = 0.2\n"
      "max = 0.8\n[target]\nkind = \"angle_of_repose\"\nangle_deg = 25.0\nfit = \"cone\"\n");
  r = run_silosense(fmt::format("calibrate {} -o {}", quoted(temp_path("bad_fit.toml")),
                                quoted(temp_path("out"))));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("fit"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("heap"), std::string::npos) << r.err;
}

TEST(CalibrateCli, TinySiloDischargeRateResumes) {
  write_text(temp_path("tiny_silo.toml"), kTinySilo);
  write_text(temp_path("cal.toml"), calibration(2));
  const std::string out = temp_path("out");
  std::filesystem::remove_all(out);
  auto r = run_silosense(
      fmt::format("calibrate {} -o {} --threads 1 -q", quoted(temp_path("cal.toml")), quoted(out)));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string first = read_text(out + "/evaluations.csv");
  EXPECT_EQ(count_lines(first), 3u) << first;  // header + 2 evaluations

  // Without --resume an existing log is not overwritten.
  r = run_silosense(fmt::format("calibrate {} -o {}", quoted(temp_path("cal.toml")), quoted(out)));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;

  // Continued to 3 evaluations: 2 replayed (not rerun), 1 new; the logged
  // rows are kept as they were.
  write_text(temp_path("cal.toml"), calibration(3));
  r = run_silosense(fmt::format("calibrate {} -o {} --threads 1 --resume",
                                quoted(temp_path("cal.toml")), quoted(out)));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 evaluations, 2 replayed"), std::string::npos) << r.out;
  const std::string second = read_text(out + "/evaluations.csv");
  EXPECT_EQ(count_lines(second), 4u) << second;
  EXPECT_EQ(second.substr(0, first.size()), first);
  const std::string json = read_text(out + "/calibration.json");
  // "fitted" holds the parameters in the spec's order, particle_friction first.
  const auto summary = nlohmann::ordered_json::parse(json);
  ASSERT_TRUE(summary.contains("fitted")) << json;
  ASSERT_FALSE(summary["fitted"].empty()) << json;
  EXPECT_EQ(summary["fitted"].begin().key(), "particle_friction") << json;
}

}  // namespace
}  // namespace silosense::test
