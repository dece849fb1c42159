#include "silosense/report/gnuplot.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "silosense/io/errors.h"

extern char** environ;

namespace silosense::report {
namespace fs = std::filesystem;
namespace {

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw io::RuntimeFailure(fmt::format("report: cannot write {}", path.string()));
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

std::string find_gnuplot() {
  if (const char* env = std::getenv("SILOSENSE_GNUPLOT"); env && *env) {
    if (::access(env, X_OK) == 0) return env;
    throw io::RuntimeFailure(fmt::format(
        "report: SILOSENSE_GNUPLOT={} is not an executable; unset it to use gnuplot from PATH",
        env));
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  throw io::RuntimeFailure(
      "report: gnuplot was not found on PATH; the report draws its figures with it. Install the "
      "Debian package gnuplot-nox (apt-get install gnuplot-nox) or set SILOSENSE_GNUPLOT");
}

std::string gp_style() {
  return "set encoding utf8\n"
         "set border lw 1.2 lc rgb '#333333'\n"
         "set grid lw 0.6 lc rgb '#d9d9d9'\n"
         "set tics nomirror out\n"
         "set key opaque box lc rgb '#bbbbbb' samplen 2.5\n"
         "set linetype 1 lc rgb '#0072B2' lw 2 pt 7 ps 1.1\n"
         "set linetype 2 lc rgb '#D55E00' lw 2 pt 5 ps 1.1\n"
         "set linetype 3 lc rgb '#009E73' lw 2 pt 9 ps 1.3\n"
         "set linetype 4 lc rgb '#CC79A7' lw 2 pt 13 ps 1.3\n"
         "set linetype 5 lc rgb '#E69F00' lw 2 pt 11 ps 1.3\n"
         "set linetype 6 lc rgb '#56B4E9' lw 2 pt 15 ps 1.2\n"
         "set linetype 7 lc rgb '#000000' lw 2 pt 3 ps 1.2\n"
         "set linetype 8 lc rgb '#F0E442' lw 2 pt 1 ps 1.2\n"
         "set linetype cycle 8\n";
}

std::string render_figure(const std::string& gnuplot, const std::string& plots_dir,
                          const Figure& figure) {
  // Absolute: the child changes into the folder before it opens the log.
  const fs::path dir = fs::absolute(plots_dir);
  fs::create_directories(dir);
  for (const auto& [name, content] : figure.data) write_text(dir / name, content);
  const fs::path png = dir / (figure.id + ".png");
  const fs::path script = dir / (figure.id + ".gp");
  const fs::path log = dir / (figure.id + ".log");
  std::error_code ec;
  fs::remove(png, ec);
  // Data files are named relative to plots/: gnuplot runs there, so the kept scripts rerun as is.
  write_text(script, fmt::format("set terminal pngcairo enhanced size {},{} font 'DejaVu Sans,11'\n"
                                 "set output {}\n{}{}\nunset output\n",
                                 figure.width_px, figure.height_px, gp_quote(figure.id + ".png"),
                                 gp_style(), figure.script));

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::string arg0 = gnuplot;
  std::string arg1 = script.filename().string();
  char* argv[] = {arg0.data(), arg1.data(), nullptr};
  pid_t pid = 0;
  const int spawn_rc = posix_spawn(&pid, gnuplot.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_rc != 0) {
    throw io::RuntimeFailure(
        fmt::format("report: cannot run {} in {} ({}); is the folder writable, and is "
                    "gnuplot (Debian package gnuplot-nox) installed?",
                    gnuplot, dir.string(), std::strerror(spawn_rc)));
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string messages = read_text(log);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw io::RuntimeFailure(fmt::format("report: gnuplot failed on {} (exit status {}):\n{}",
                                         script.string(),
                                         WIFEXITED(status) ? WEXITSTATUS(status) : -1, messages));
  }
  if (!fs::exists(png) || fs::file_size(png) == 0) {
    throw io::RuntimeFailure(fmt::format("report: gnuplot ran {} but wrote no {}:\n{}",
                                         script.string(), png.string(), messages));
  }
  return png.string();
}

}  // namespace silosense::report
