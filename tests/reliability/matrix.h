#pragma once
// The reliability matrix: each case runs the built silosense on prepared inputs, in a folder of
// its own, and asserts
//  - the exit code (0 done, 1 the run failed, 2 the input is wrong) and no crash, no hang;
//  - the message: each expected fragment (what, where, the fix) appears on stderr;
//  - no clobbered file: the files named `unchanged` keep their bytes;
//  - no half file: nothing named *.tmp or *.part is left, nor any file named `absent`.
// Cases are grouped by class in their names (crash_, loss_, silent_, ckpt_, hang_, strict_, ...)
// and live in cases_*.cpp, one file per area; each file registers its own list.
#include <functional>
#include <string>
#include <vector>

#include "../apps/cli_run.h"

namespace silosense::test {

struct Case {
  std::string name;                     // [A-Za-z0-9_]: becomes the ctest name
  std::vector<std::string> fixtures{};  // shared inputs (fixture names) copied into the folder
  std::function<void(const std::string& dir)> setup{};  // writes or damages files there
  std::string args{};  // silosense's arguments, run in the case's folder
  int exit_code = 2;
  std::vector<std::string> message{};    // fragments that must all appear on stderr
  std::vector<std::string> unchanged{};  // files (relative) whose bytes must not change
  std::vector<std::string> absent{};     // files (relative) that must not exist afterwards
  int timeout_s = 120;
  // Extra assertions on the outcome (e.g. the output's content), run after the checks above.
  std::function<void(const std::string& dir, const RunResult&)> check{};
};

// The shared inputs, each built once per build tree under a lock (parallel cases wait for it):
//   tiny.toml            a 500-grain silo scenario (centre gate, frames every 0.25 s)
//   tiny.h5, tiny.xmf    its run file (silosense simulate)
//   tiny.surfaces.h5     its surface file (silosense volume)
//   layouts.json         layouts of 1 and 2 sensors over it (silosense optimize), with
//   layouts.errors.json  its error models
//   silo.toml            a plant silo file matching the tiny silo
//   readings.csv         synthetic readings of the 2-sensor layout (silosense readings)
//   dump.lammps          a two-frame LIGGGHTS dump of 48 grains
// Returns the absolute path of the built file; fails the test when the build fails.
std::string fixture(const std::string& name);

// Copies the named fixtures into `dir`.
void copy_fixtures(const std::vector<std::string>& names, const std::string& dir);

// gtest prints a case by its name.
inline void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// Runs one case: the checks listed at the top.
void run_case(const Case& c);

// Small helpers for setups.
std::string file_text(const std::string& path);
void put_text(const std::string& path, const std::string& text);
// Replaces the first occurrence of `from` in the file; fails the test when it is absent.
void edit_file(const std::string& path, const std::string& from, const std::string& to);
// Flips one byte at `offset` (from the end when negative).
void flip_byte(const std::string& path, long offset);

}  // namespace silosense::test

// Registers a list of cases as a parameterized suite: SILOSENSE_MATRIX(Area, area_cases()).
#define SILOSENSE_MATRIX(Area, list)                                        \
  class Area : public ::testing::TestWithParam<::silosense::test::Case> {}; \
  TEST_P(Area, Case) { ::silosense::test::run_case(GetParam()); }           \
  INSTANTIATE_TEST_SUITE_P(                                                 \
      Reliability, Area, ::testing::ValuesIn(list),                         \
      [](const ::testing::TestParamInfo<::silosense::test::Case>& i) { return i.param.name; })
