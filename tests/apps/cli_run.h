#pragma once
// Runs the built silosense binary in a shell and captures its exit code, stdout and stderr.
#include <fmt/core.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>
#include <string>

namespace silosense::test {

inline constexpr const char* kSilosense = SILOSENSE_BINARY_DIR "/bin/silosense";

// A folder per test, so that ctest -j runs them side by side.
inline std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "silosense_cli_tests" /
             fmt::format("{}.{}", info->test_suite_name(), info->name());
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

inline std::string read_text(const std::string& path) {
  std::ifstream is(path, std::ios::binary);
  std::stringstream ss;
  ss << is.rdbuf();
  return ss.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream os(path, std::ios::binary | std::ios::trunc);
  os << text;
}

// Single-quoted for the shell.
inline std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

// `command_line` is appended to the program, already quoted where needed.
inline RunResult run_command(const std::string& program, const std::string& command_line) {
  const auto out = temp_path("stdout.txt"), err = temp_path("stderr.txt");
  const std::string cmd =
      fmt::format("{} {} >{} 2>{}", quoted(program), command_line, quoted(out), quoted(err));
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

inline RunResult run_silosense(const std::string& command_line) {
  return run_command(kSilosense, command_line);
}

// One frame as LIGGGHTS' "dump custom ... id type type x y z ix iy iz vx vy vz fx fy fz omegax
// omegay omegaz radius mass" writes it (%g values): n grains of radius 0.02 m in rings of 12
// around the axis (axis_x, axis_y), layers 0.04 m apart from 0.02 m above floor_z.
inline std::string liggghts_frame(long timestep, int n, double axis_x, double axis_y,
                                  double floor_z) {
  std::string out = fmt::format(
      "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS ff ff ff\n{:g} {:g}\n{:g} "
      "{:g}\n{:g} {:g}\nITEM: ATOMS id type type x y z ix iy iz vx vy vz fx fy fz omegax omegay "
      "omegaz radius mass \n",
      timestep, n, axis_x - 0.5, axis_x + 0.5, axis_y - 0.5, axis_y + 0.5, floor_z, floor_z + 1.5);
  const double r = 0.02, mass = 2500.0 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  for (int i = 0; i < n; ++i) {
    const int layer = i / 12;
    const double a = 2.0 * std::numbers::pi * (i % 12) / 12.0 + 0.1 * layer;
    const double rr = 0.3 + 0.1 * (layer % 2);
    fmt::format_to(std::back_inserter(out),
                   "{} 1 1 {:g} {:g} {:g} 0 0 0 0 0 {:g} 0 0 -0.5 {:g} 0 0 {:g} {:g} \n", i + 1,
                   axis_x + rr * std::cos(a), axis_y + rr * std::sin(a), floor_z + r + 0.04 * layer,
                   -0.1 * layer, 0.1 * (i % 3), r, mass);
  }
  return out;
}

}  // namespace silosense::test
