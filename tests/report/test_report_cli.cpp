// `silosense report` on the command line (exit codes, the printed path) and the browser check:
// headless Chromium loads the page, fails on console messages or images that do not decode, and
// leaves the page and its screenshot in the build folder (tests/report_browser/).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "command.h"
#include "report_fixture.h"
#include "run_guarded.h"

namespace silosense::report {
namespace {

using ::testing::HasSubstr;

int run_cli(std::vector<std::string> args) {
  CLI::App app{"test"};
  app.require_subcommand(1);
  app::CommandAction action;
  app::add_report_command(app, action);
  std::vector<const char*> argv{"silosense"};
  for (const auto& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const CLI::ParseError&) {
    return app::kExitBadInput;
  }
  return app::run_guarded(action);
}

TEST_F(ReportFixture, CommandWritesTheReportAndPrintsWhere) {
  const std::string dir = (work_dir() / "cli").string();
  testing::internal::CaptureStdout();
  const int rc = run_cli({"report", center_run(), side_run(), "--layouts", layouts_json(), "-o",
                          dir, "--random-draws", "200", "-q"});
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, app::kExitOk);
  EXPECT_THAT(out, HasSubstr(std::filesystem::absolute(dir + "/index.html").string()));
  EXPECT_THAT(out, HasSubstr("1/6 D rule gives"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/tables/random_layouts.csv"));
}

TEST_F(ReportFixture, CommandTakesARelativeOutputFolder) {
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(work_dir());
  const int rc =
      run_cli({"report", "center.h5", "-o", "relative/out", "--random-draws", "20", "-q"});
  std::filesystem::current_path(cwd);
  EXPECT_EQ(rc, app::kExitOk);
  EXPECT_TRUE(std::filesystem::exists(work_dir() / "relative" / "out" / "plots" / "maps_s1.png"));
}

TEST_F(ReportFixture, CommandRejectsBadInputWithExit2) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(
      run_cli({"report", (work_dir() / "missing.h5").string(), "-o", (work_dir() / "x").string()}),
      app::kExitBadInput);
  EXPECT_THAT(testing::internal::GetCapturedStderr(), HasSubstr("missing.h5 does not exist"));
  EXPECT_EQ(run_cli({"report", center_run()}), app::kExitBadInput);  // no -o
}

TEST_F(ReportFixture, MissingGnuplotIsARuntimeFailureNamingThePackage) {
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", "/nonexistent", 1);
  ::unsetenv("SILOSENSE_GNUPLOT");
  ReportOptions o = options();
  o.out_dir = (work_dir() / "nognuplot").string();
  try {
    write_report(o);
    ADD_FAILURE() << "no exception";
  } catch (const io::RuntimeFailure& e) {
    EXPECT_THAT(e.what(), HasSubstr("gnuplot-nox"));
  }
  ::setenv("PATH", path.c_str(), 1);
}

TEST_F(ReportFixture, OpensInHeadlessChromiumWithoutErrors) {
  namespace fs = std::filesystem;
  fs::remove_all(keep_dir());
  fs::copy(out_dir(), keep_dir(), fs::copy_options::recursive);
  const fs::path shot = keep_dir() / "screenshot.png";
  const std::string cmd = std::string(SILOSENSE_PYTHON) + " " + SILOSENSE_SOURCE_DIR +
                          "/scripts/browser_test.py " + (keep_dir() / "index.html").string() +
                          " --screenshot " + shot.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << cmd;
  if (WEXITSTATUS(status) == 77)
    GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  EXPECT_EQ(WEXITSTATUS(status), 0) << cmd;
  EXPECT_TRUE(fs::exists(shot));
}

}  // namespace
}  // namespace silosense::report
