#include "silosense/ensemble/runner.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>

#include "silosense/ensemble/member_commands.h"
#include "silosense/io/errors.h"

extern char** environ;

namespace silosense::ensemble {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

// SIGINT and SIGTERM set g_stop while the ensemble runs; the previous handlers come back after.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

// An exclusive lock on DIR/.ensemble.lock for the life of the run: two runs of one directory
// would run the same members twice and overwrite each other's files.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    const std::string path = (dir / ".ensemble.lock").string();
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw io::RuntimeFailure(fmt::format("{}: cannot create the lock file", path));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw io::InputError(fmt::format(
          "{}: another `silosense ensemble run` is running this directory; wait for it to end "
          "or stop it first",
          dir.string()));
    }
  }
  ~DirectoryLock() { close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// Starts `program args...` with stdin from /dev/null and stdout and stderr appended to `log`.
pid_t spawn(const std::string& program, const std::vector<std::string>& args,
            const std::string& log) {
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw io::RuntimeFailure(fmt::format("{}: cannot open the member's log", log));
  std::string shown = "$ silosense";
  for (const auto& a : args) shown += " " + a;
  shown += "\n";
  if (write(fd, shown.data(), shown.size()) < 0) {
    // The command line is a courtesy in the log; the run goes on without it.
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, fd, 1);
  posix_spawn_file_actions_adddup2(&fa, fd, 2);
  std::vector<char*> argv{const_cast<char*>(program.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fd);
  if (rc != 0)
    throw io::RuntimeFailure(fmt::format("cannot start {}: {}", program, std::strerror(rc)));
  return pid;
}

std::string duration_text(double s) {
  if (s < 90.0) return fmt::format("{:.0f} s", s);
  if (s < 5400.0) return fmt::format("{:.0f} min", s / 60.0);
  return fmt::format("{:.1f} h", s / 3600.0);
}

struct Running {
  std::size_t member = 0;
  pid_t pid = -1;
  bool volume_step = false;
  Clock::time_point start;
};

class Runner {
 public:
  Runner(io::Ensemble& e, const RunnerOptions& o) : e_(e), o_(o) {
    program_ = o.program.empty() ? fs::read_symlink("/proc/self/exe").string() : o.program;
    jobs_ = o.jobs > 0 ? o.jobs : available_cores();
    t0_ = Clock::now();
  }

  // An exception on the way (the ensemble file cannot be written) must not leave children behind.
  ~Runner() {
    for (const auto& r : running_) {
      kill(r.pid, SIGTERM);
      int status = 0;
      waitpid(r.pid, &status, 0);
    }
  }
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  RunnerSummary run() {
    summary_.members = static_cast<int>(e_.members.size());
    for (std::size_t i = 0; i < e_.members.size(); ++i) {
      auto& m = e_.members[i];
      if (m.status == io::MemberStatus::kDone && fs::exists(e_.path_of(m.run)) &&
          fs::exists(e_.path_of(m.surface))) {
        ++summary_.skipped;
        ++summary_.done;
        continue;
      }
      if (m.status != io::MemberStatus::kPending) set_status(m, io::MemberStatus::kPending);
      queue_.push_back(i);
    }
    say(fmt::format("ensemble {}: {} members, {} done before, {} to run, {} at once", e_.name,
                    summary_.members, summary_.skipped, queue_.size(),
                    std::min<std::size_t>(jobs_, queue_.size())));
    save();
    auto last_progress = Clock::now();
    while (!queue_.empty() || !running_.empty()) {
      if (g_stop) {
        stop_all();
        break;
      }
      while (static_cast<int>(running_.size()) < jobs_ && !queue_.empty()) {
        const std::size_t i = queue_.front();
        queue_.pop_front();
        start(i);
      }
      reap();
      if (std::chrono::duration<double>(Clock::now() - last_progress).count() >=
          o_.progress_every_s) {
        say("ensemble: " + progress_line());
        last_progress = Clock::now();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    summary_.wall_time_s = seconds_since(t0_);
    return summary_;
  }

 private:
  static double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }

  void say(const std::string& line) {
    if (o_.print)
      o_.print(line);
    else
      fmt::print(stderr, "{}\n", line);
  }

  void save() { io::write_ensemble_file(e_.directory, e_); }

  void set_status(io::EnsembleMember& m, io::MemberStatus s) {
    m.status = s;
    save();
  }

  std::string marker(const io::EnsembleMember& m) const {
    return (fs::path(e_.path_of(m.run)).parent_path() / "run.complete").string();
  }

  void start(std::size_t i) {
    auto& m = e_.members[i];
    const std::string run = e_.path_of(m.run), ckpt = checkpoint_of(run);
    Running r{i, -1, false, Clock::now()};
    m.error.clear();
    std::string how;
    try {
      if (fs::exists(marker(m)) && fs::exists(run)) {
        r.volume_step = true;
        how = " (simulated before: volume only)";
        r.pid = spawn_volume(m);
      } else {
        std::vector<std::string> args;
        if (fs::exists(ckpt)) {
          args = resume_args(ckpt, run, o_.checkpoint_every_s);
          how = " (resumed from its checkpoint)";
          ++summary_.resumed;
        } else {
          std::error_code ec;
          for (const auto& stale : {run, e_.path_of(m.surface), marker(m)}) fs::remove(stale, ec);
          args = simulate_args(e_.path_of(m.scenario), run, o_.checkpoint_every_s);
        }
        r.pid = spawn(program_, args, e_.path_of(m.log));
      }
    } catch (const io::RuntimeFailure& err) {
      fail(m, err.what());
      return;
    }
    running_.push_back(r);
    set_status(m, io::MemberStatus::kRunning);
    say(fmt::format("ensemble: start {}{}", m.name, how));
  }

  pid_t spawn_volume(const io::EnsembleMember& m) {
    return spawn(program_, volume_args(e_.path_of(m.run), e_.path_of(m.surface)),
                 e_.path_of(m.log));
  }

  void reap() {
    for (std::size_t k = 0; k < running_.size();) {
      Running& r = running_[k];
      int status = 0;
      const pid_t got = waitpid(r.pid, &status, WNOHANG);
      if (got == 0 || (got < 0 && errno == EINTR)) {
        ++k;
        continue;
      }
      auto& m = e_.members[r.member];
      const bool ok = got == r.pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (ok && !r.volume_step) {
        // Simulated: note it, so that a rerun does not simulate again, and measure the surface.
        std::ofstream(marker(m)) << "simulate finished\n";
        r.volume_step = true;
        try {
          r.pid = spawn_volume(m);
          ++k;
          continue;
        } catch (const io::RuntimeFailure& err) {
          fail(m, err.what());
          running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(k));
          continue;
        }
      }
      m.wall_time_s = seconds_since(r.start);
      if (ok) {
        m.status = io::MemberStatus::kDone;
        ++summary_.done;
        finished_wall_s_ += m.wall_time_s;
        ++finished_;
        save();
        say(fmt::format("ensemble: done {} in {} ({})", m.name, duration_text(m.wall_time_s),
                        progress_line(running_.size() - 1)));
      } else {
        const char* step = r.volume_step ? "volume" : "simulate";
        std::string why;
        if (got == r.pid && WIFEXITED(status))
          why = fmt::format("{} exited with code {}", step, WEXITSTATUS(status));
        else if (got == r.pid && WIFSIGNALED(status))
          why = fmt::format("{} was killed by signal {}", step, WTERMSIG(status));
        else
          why = fmt::format("{} could not be waited for", step);
        const std::string err = last_error_in_log(e_.path_of(m.log));
        fail(m, fmt::format("{}{}{}", why, err.empty() ? "" : ": ", err));
      }
      running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }

  void fail(io::EnsembleMember& m, const std::string& why) {
    m.error = fmt::format("{} (log: {})", why, m.log);
    m.status = io::MemberStatus::kFailed;
    ++summary_.failed;
    save();
    say(fmt::format("ensemble: FAILED {}: {}", m.name, m.error));
  }

  // SIGTERM to every child; their members go back to pending, with their checkpoints.
  void stop_all() {
    for (const auto& r : running_) kill(r.pid, SIGTERM);
    for (const auto& r : running_) {
      int status = 0;
      while (waitpid(r.pid, &status, 0) < 0 && errno == EINTR) {
      }
      e_.members[r.member].status = io::MemberStatus::kPending;
    }
    running_.clear();
    summary_.interrupted = true;
    save();
    say("ensemble: interrupted; the members that were running stopped at their last checkpoint. "
        "Run the same command again to resume.");
  }

  std::string progress_line(std::size_t running = SIZE_MAX) const {
    if (running == SIZE_MAX) running = running_.size();
    const std::size_t left = queue_.size() + running;
    std::string eta = "ETA unknown until a member finishes";
    if (left == 0) {
      eta = "all finished";
    } else if (finished_ > 0) {
      // Finished members' mean wall time, spread over the parallel slots; a running member
      // counts what it has left of that mean.
      const double mean = finished_wall_s_ / finished_;
      double work = static_cast<double>(queue_.size()) * mean;
      for (const auto& r : running_) work += std::max(0.0, mean - seconds_since(r.start));
      eta = "ETA " + duration_text(work / std::min<double>(jobs_, static_cast<double>(left)));
    }
    return fmt::format("{}/{} done, {} running, {} failed, {}", summary_.done, summary_.members,
                       running, summary_.failed, eta);
  }

  io::Ensemble& e_;
  const RunnerOptions& o_;
  std::string program_;
  int jobs_ = 1;
  Clock::time_point t0_;
  std::deque<std::size_t> queue_;
  std::vector<Running> running_;
  RunnerSummary summary_;
  double finished_wall_s_ = 0.0;
  int finished_ = 0;
};

}  // namespace

RunnerSummary run_members(io::Ensemble& ensemble, const RunnerOptions& options) {
  if (ensemble.directory.empty())
    throw io::InputError("run_members: the ensemble has no directory (read or expand it first)");
  DirectoryLock lock(ensemble.directory);
  StopSignals signals;
  return Runner(ensemble, options).run();
}

}  // namespace silosense::ensemble
