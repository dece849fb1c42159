// Seeded mutation fuzzing of the readers (docs/fuzzing.md). For each target: the regression
// inputs (tests/fuzz/crashes/TARGET-*, and the deep-nesting ones generated here) first, then
// `--cases` mutations of the seed corpus. A reader may accept an input or throw io::InputError or
// io::RuntimeFailure; any other exception, a crash, a sanitizer report or a hang is a failure,
// reported with the seed and the case and saved so that it reproduces:
//
//   fuzz_readers --target toml --seed 1 --case 4711 --save case.toml   (one case, in-process)
//   fuzz_readers --target toml --input case.toml                       (a saved input)
//
// The cases run in a child process that the driver restarts after a crash (--keep-going goes
// on to collect every crash); --no-fork runs them in this process (under a debugger).
#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <typeinfo>
#include <vector>

#include "mutator.h"
#include "silosense/io/errors.h"
#include "targets.h"

namespace fs = std::filesystem;
using namespace silosense::fuzz;

// A library that asks malloc for an absurd size (libhdf5 does, reading a size field of a damaged
// file) gets NULL, as it would without the sanitizer, and must cope; our own code asking for one
// gets std::bad_alloc, which is a failure. Leaks are reported at exit.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
extern "C" const char* __ubsan_default_options() { return "print_stacktrace=1"; }

namespace {

struct Options {
  std::vector<std::string> targets;
  std::uint64_t seed = 1;
  std::size_t cases = 10000;
  std::optional<std::uint64_t> one_case;
  std::optional<std::string> input;
  std::optional<std::string> save;
  std::string crash_dir = "fuzz-crashes";
  bool keep_going = false;
  bool fork = true;
  bool regressions = true;
  double timeout_s = 60.0;
};

// Counters the child keeps in memory it shares with the driver, so they survive a crash.
struct Shared {
  std::int64_t current = -1;  // the item being run
  std::int64_t finished = 0;  // items completed
  std::int64_t accepted = 0, input_errors = 0, runtime_failures = 0, failures = 0;
  std::int64_t unnamed = 0;  // error messages that do not name the file
  std::int64_t beat = 0;     // bumped per item, for the hang watch
  // Distinct uncaught exceptions (by signature_of_exception), so each is reported once.
  static constexpr int kMaxKinds = 64;
  int kinds = 0;
  char kind[kMaxKinds][200] = {};
  char kind_saved[kMaxKinds][200] = {};
  std::int64_t kind_count[kMaxKinds] = {};
};

// An exception's kind: its message with numbers and quoted text blanked, so that one bug is one
// kind however many inputs show it.
std::string signature_of_exception(const std::string& what) {
  std::string out;
  bool quoted = false;
  for (const char c : what) {
    if (c == '\'') {
      quoted = !quoted;
      out += c;
    } else if (quoted) {
      if (out.back() != '~') out += '~';
    } else if (c >= '0' && c <= '9') {
      if (out.empty() || out.back() != '#') out += '#';
    } else {
      out += c;
    }
    if (out.size() >= 150) break;
  }
  return out;
}

// One unit of work: a regression input or a mutated case.
struct Item {
  std::string label;  // "case 42" or "regression toml-deep-arrays"
  std::string bytes;
  std::uint64_t variant = 0;
  std::string description;  // the mutations or where the regression came from
  std::optional<std::uint64_t> case_index;
};

struct Plan {
  const Target* target = nullptr;
  Context context;
  std::vector<std::string> corpus;
  std::vector<Item> regressions;
  std::uint64_t seed = 1;
  std::size_t cases = 0;
  std::size_t total() const { return regressions.size() + cases; }
};

Item case_item(const Plan& p, std::uint64_t index) {
  Rng rng(case_seed(p.seed, p.target->name, index));
  MutationOptions mo;
  mo.kind = p.target->kind;
  Mutant m = mutate(p.corpus, rng, mo);
  Item it;
  it.label = "case " + std::to_string(index);
  it.bytes = std::move(m.bytes);
  it.variant = rng.next();
  it.description = "seed entry " + std::to_string(m.base) + ":";
  for (const auto& s : m.steps) it.description += " " + s;
  it.case_index = index;
  return it;
}

Item item_at(const Plan& p, std::size_t i) {
  if (i < p.regressions.size()) return p.regressions[i];
  return case_item(p, i - p.regressions.size());
}

std::string saved_name(const Plan& p, const Item& it) {
  std::string stem =
      it.case_index ? "seed" + std::to_string(p.seed) + "-case" + std::to_string(*it.case_index)
                    : it.label.substr(it.label.find(' ') + 1);
  return p.target->name + "-" + stem + p.target->extension;
}

std::string repro(const Plan& p, const Item& it, const std::string& saved) {
  std::string s = "  reproduce: fuzz_readers --target " + p.target->name + " --input " + saved;
  if (it.case_index)
    s += "\n         or: fuzz_readers --target " + p.target->name + " --seed " +
         std::to_string(p.seed) + " --case " + std::to_string(*it.case_index) + " --save " +
         saved_name(p, it);
  return s;
}

std::string save_input(const Options& o, const Plan& p, const Item& it) {
  std::error_code ec;
  fs::create_directories(o.crash_dir, ec);
  const std::string path = (fs::path(o.crash_dir) / saved_name(p, it)).string();
  try {
    write_bytes(path, it.bytes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: %s\n", e.what());
  }
  return path;
}

// Runs one item, counting its outcome; returns an empty string, or what went wrong (an
// exception no reader may throw). An input error must name the file (docs/ARCHITECTURE.md):
// those that do not are counted. `message` gets the error's text.
std::string run_checked(const Plan& p, const Item& it, Shared& shared,
                        std::string* message = nullptr) {
  std::string name;
  try {
    (void)p.target->run(it.bytes, it.variant, p.context, &name);
    ++shared.accepted;
    return {};
  } catch (const silosense::io::InputError& e) {
    ++shared.input_errors;
    if (message) *message = e.what();
    if (std::string(e.what()).find(fs::path(name).filename().string()) == std::string::npos &&
        ++shared.unnamed <= 3)
      std::fprintf(stderr, "fuzz %s: note: %s: the input error does not name %s: %.300s\n",
                   p.target->name.c_str(), it.label.c_str(), name.c_str(), e.what());
    return {};
  } catch (const silosense::io::RuntimeFailure& e) {
    ++shared.runtime_failures;
    if (message) *message = e.what();
    return {};
  } catch (const std::exception& e) {
    std::string what = e.what();
    if (what.size() > 300) what = what.substr(0, 300) + "...";
    return std::string("uncaught ") + typeid(e).name() + ": " + what;
  } catch (...) {
    return "uncaught exception of unknown type";
  }
}

void report_failure(const Options& o, const Plan& p, const Item& it, const std::string& what) {
  const std::string saved = save_input(o, p, it);
  std::fprintf(stderr,
               "fuzz: FAIL %s: %s (seed %llu)\n  %s\n  input: %zu bytes, %s\n  saved: %s\n%s\n",
               p.target->name.c_str(), it.label.c_str(), static_cast<unsigned long long>(p.seed),
               what.c_str(), it.bytes.size(), it.description.c_str(), saved.c_str(),
               repro(p, it, saved).c_str());
}

// The child's loop over items [from, total).
int run_items(const Options& o, const Plan& p, std::size_t from, Shared& shared) {
  int status = 0;
  for (std::size_t i = from; i < p.total(); ++i) {
    shared.current = static_cast<std::int64_t>(i);
    ++shared.beat;
    const Item it = item_at(p, i);
    std::string what = run_checked(p, it, shared);
    if (!what.empty()) {
      ++shared.failures;
      status = 3;
      const std::string sig = signature_of_exception(what);
      int k = 0;
      while (k < shared.kinds && sig != shared.kind[k]) ++k;
      if (k == shared.kinds && k < Shared::kMaxKinds) {
        ++shared.kinds;
        std::snprintf(shared.kind[k], sizeof shared.kind[k], "%s", sig.c_str());
        std::snprintf(shared.kind_saved[k], sizeof shared.kind_saved[k], "%s (%s)",
                      saved_name(p, it).c_str(), it.label.c_str());
        report_failure(o, p, it, what);
      }
      if (k < Shared::kMaxKinds) ++shared.kind_count[k];
      if (!o.keep_going) break;
    }
    ++shared.finished;
  }
  shared.current = -1;
  return status;
}

// A sanitizer report's frames: "#3 0x... in FUNCTION FILE:LINE:COL".
struct Frame {
  std::string function, location;
};

std::vector<Frame> stack_of(const std::string& report) {
  std::vector<Frame> out;
  std::size_t pos = 0;
  while (pos < report.size() && out.size() < 64) {
    std::size_t end = report.find('\n', pos);
    if (end == std::string::npos) end = report.size();
    const std::string line = report.substr(pos, end - pos);
    pos = end + 1;
    const std::size_t hash = line.find_first_not_of(' ');
    if (hash == std::string::npos || line[hash] != '#') continue;
    // "in FUNCTION /src/file.cpp:12:3", "in FUNCTION (/bin/exe+0x12)" or, not symbolized,
    // "(/lib/libtomlplusplus.so.3+0x199b7)".
    const std::size_t in = line.find(" in ");
    std::size_t where = line.rfind(" /");
    if (where == std::string::npos || (in != std::string::npos && where < in))
      where = line.rfind(" (");
    if (where == std::string::npos) continue;
    std::string location = line.substr(where + 1);
    if (location.front() == '(') location = location.substr(1, location.find(')') - 1);
    std::string function = in != std::string::npos && where > in + 4
                               ? line.substr(in + 4, where - in - 4)
                               : fs::path(location).filename().string();
    // Without its parameters: "silosense::io::{anon}::GzLines::next".
    for (std::size_t a; (a = function.find("(anonymous namespace)")) != std::string::npos;)
      function.replace(a, 21, "{anon}");
    out.push_back({function.substr(0, function.find('(')), location});
  }
  return out;
}

// The words after `marker` in `text` (at most `words`), or "".
std::string words_after(const std::string& text, const std::string& marker, int words) {
  const std::size_t at = text.find(marker);
  if (at == std::string::npos) return {};
  std::size_t end = at + marker.size();
  for (int w = 0; w < words && end < text.size(); ++w) {
    end = text.find_first_of(" \n", end + 1);
    if (end == std::string::npos || text[end] == '\n') break;
  }
  return text.substr(at + marker.size(), std::min(end, text.size()) - at - marker.size());
}

// What identifies a crash: the sanitizer's kind, the top frame and the first frame in our code.
std::string signature_of(const std::string& report, const std::string& source_dir,
                         std::string* ours) {
  std::string kind = words_after(report, "SUMMARY: AddressSanitizer: ", 1);
  if (kind.empty()) kind = words_after(report, "runtime error: ", 3);
  if (kind.empty()) kind = words_after(report, "ERROR: LeakSanitizer: ", 2);
  if (kind.empty()) kind = "crash";
  const auto frames = stack_of(report);
  const std::string top = frames.empty() ? "?" : frames[0].function;
  // Ours: the first frame in a silosense namespace outside the driver (file:line when the build
  // has debug information).
  for (const auto& f : frames)
    if (f.function.find("silosense::") != std::string::npos &&
        f.function.find("silosense::fuzz::") == std::string::npos) {
      *ours = f.function + (f.location.rfind(source_dir, 0) == 0
                                ? " " + f.location.substr(source_dir.size() + 1)
                                : "");
      break;
    }
  return kind + " in " + top.substr(0, top.find('(')).substr(0, 80) +
         " | ours: " + ours->substr(0, ours->find(' '));
}

// Runs the saved input again in a fresh process whose sanitizer unwinds slowly through
// libraries built without frame pointers (libhdf5), for a stack that reaches our code.
std::string triage(const Plan& p, const std::string& saved) {
  const std::string env = std::getenv("ASAN_OPTIONS") ? std::getenv("ASAN_OPTIONS") : "";
  const std::string command = "ASAN_OPTIONS='" + env + (env.empty() ? "" : ":") +
                              "fast_unwind_on_malloc=0:fast_unwind_on_fatal=0' timeout 120 "
                              "/proc/" +
                              std::to_string(getpid()) + "/exe --target " + p.target->name +
                              " --input '" + saved + "' 2>&1";
  std::string out;
  if (FILE* f = popen(command.c_str(), "r")) {
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
    pclose(f);
  }
  return out;
}

struct Crash {
  std::size_t count = 0;
  std::string first_label, saved, ours;
};

// Runs the plan's items in child processes, restarting after each crash when keep_going.
int supervise(const Options& o, const Plan& p) {
  auto* shared = static_cast<Shared*>(
      mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  *shared = Shared{};
  std::map<std::string, Crash> crashes;
  std::size_t from = 0;
  int status = 0;
  while (from < p.total()) {
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) return 4;
    std::fflush(nullptr);
    const pid_t child = fork();
    if (child == 0) {
      close(pipe_fds[0]);
      dup2(pipe_fds[1], 2);
      close(pipe_fds[1]);
      std::exit(run_items(o, p, from, *shared));
    }
    close(pipe_fds[1]);
    std::string report;
    std::int64_t last_beat = -1;
    auto since = std::chrono::steady_clock::now();
    bool hung = false;
    for (;;) {
      pollfd pfd{pipe_fds[0], POLLIN, 0};
      if (poll(&pfd, 1, 200) > 0) {
        char buf[4096];
        const ssize_t n = read(pipe_fds[0], buf, sizeof buf);
        if (n <= 0) break;
        report.append(buf, static_cast<std::size_t>(n));
        if (report.size() > (1u << 20)) report.erase(0, report.size() - (1u << 19));
        continue;
      }
      if (shared->beat != last_beat) {
        last_beat = shared->beat;
        since = std::chrono::steady_clock::now();
      } else if (std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count() >
                 o.timeout_s) {
        hung = true;
        kill(child, SIGKILL);
        break;
      }
    }
    close(pipe_fds[0]);
    int ws = 0;
    waitpid(child, &ws, 0);
    const bool clean = WIFEXITED(ws) && (WEXITSTATUS(ws) == 0 || WEXITSTATUS(ws) == 3);
    if (clean) {
      std::fputs(report.c_str(), stderr);  // the child's own failure reports
      if (WEXITSTATUS(ws) == 3) status = 1;
      break;
    }
    status = 1;
    if (shared->current < 0) {  // after the last item: a leak report at exit
      std::fprintf(stderr, "fuzz: FAIL %s: the process failed at exit (status %d)\n%s\n",
                   p.target->name.c_str(), ws, report.c_str());
      break;
    }
    const auto at = static_cast<std::size_t>(shared->current);
    const Item it = item_at(p, at);
    std::string ours = "-";
    std::string sig = hung ? "hang (over " + std::to_string(static_cast<int>(o.timeout_s)) + " s)"
                           : signature_of(report, p.context.source_dir, &ours);
    std::string saved;
    if (!hung && ours == "-") {
      saved = save_input(o, p, it);
      const std::string again = triage(p, saved);
      std::string ours_again = ours;
      const std::string sig_again = signature_of(again, p.context.source_dir, &ours_again);
      if (ours_again != ours) {
        report = again;
        sig = sig_again;
        ours = ours_again;
      }
    }
    if (!hung && WIFSIGNALED(ws)) sig += " | signal " + std::to_string(WTERMSIG(ws));
    Crash& c = crashes[sig];
    if (c.count++ == 0) {
      c.first_label = it.label;
      c.ours = ours;
      c.saved = saved.empty() ? save_input(o, p, it) : saved;
      std::fprintf(stderr, "%s", report.c_str());
      std::fprintf(stderr,
                   "fuzz: CRASH %s: %s (seed %llu): %s\n  our frame: %s\n  input: %zu bytes, "
                   "%s\n  saved: %s\n%s\n",
                   p.target->name.c_str(), it.label.c_str(),
                   static_cast<unsigned long long>(p.seed), sig.c_str(), ours.c_str(),
                   it.bytes.size(), it.description.c_str(), c.saved.c_str(),
                   repro(p, it, c.saved).c_str());
    } else {
      std::fprintf(stderr, "fuzz: CRASH %s: %s again (%s)\n", p.target->name.c_str(),
                   it.label.c_str(), sig.c_str());
    }
    ++shared->failures;
    ++shared->finished;
    if (!o.keep_going) break;
    from = at + 1;
  }
  std::printf(
      "fuzz %s: %lld of %zu inputs run (%zu regression), %lld accepted, %lld input errors "
      "(%lld not naming the file), %lld run failures, %lld failures\n",
      p.target->name.c_str(), static_cast<long long>(shared->finished), p.total(),
      p.regressions.size(), static_cast<long long>(shared->accepted),
      static_cast<long long>(shared->input_errors), static_cast<long long>(shared->unnamed),
      static_cast<long long>(shared->runtime_failures), static_cast<long long>(shared->failures));
  for (int k = 0; k < shared->kinds; ++k)
    std::printf("  uncaught x%lld: %s\n    first: %s\n",
                static_cast<long long>(shared->kind_count[k]), shared->kind[k],
                shared->kind_saved[k]);
  for (const auto& [sig, c] : crashes)
    std::printf("  crash x%zu: %s\n    first: %s, saved %s\n    ours: %s\n", c.count, sig.c_str(),
                c.first_label.c_str(), c.saved.c_str(), c.ours.c_str());
  munmap(shared, sizeof(Shared));
  return status;
}

std::vector<Item> regressions_of(const Target& t, const std::string& source_dir) {
  std::vector<Item> out;
  std::vector<fs::path> files;
  const fs::path dir = fs::path(source_dir) / "tests" / "fuzz" / "crashes";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind(t.name + "-", 0) == 0) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files)
    out.push_back({"regression " + f.stem().string(), read_bytes(f.string()), 0,
                   "tests/fuzz/crashes/" + f.filename().string(), std::nullopt});
  if (t.generated_regressions)
    for (auto& r : t.generated_regressions()) {
      const std::string what = "generated: " + r.name;
      out.push_back({"regression " + r.name, std::move(r.bytes), 0, what, std::nullopt});
    }
  return out;
}

void usage() {
  std::puts(
      "usage: fuzz_readers [--target NAME]... [--cases N] [--seed S] [--keep-going]\n"
      "                    [--case N [--save FILE]] [--input FILE] [--crash-dir DIR]\n"
      "                    [--no-fork] [--no-regressions] [--timeout-s T] [--list]\n"
      "  --cases N     mutations per target (default 10000, or $SILOSENSE_FUZZ_CASES)\n"
      "  --seed S      the run's seed (default 1, or $SILOSENSE_FUZZ_SEED)\n"
      "  --case N      run case N alone, in this process (with --save: write its input)\n"
      "  --input FILE  run a saved input alone, in this process\n"
      "  --keep-going  after a crash, go on with the next case and list every distinct crash\n"
      "  --crash-dir   where failing inputs are saved (default ./fuzz-crashes)");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const char* e = std::getenv("SILOSENSE_FUZZ_CASES")) o.cases = std::stoull(e);
  if (const char* e = std::getenv("SILOSENSE_FUZZ_SEED")) o.seed = std::stoull(e);
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "fuzz_readers: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--target")
      o.targets.push_back(value());
    else if (a == "--cases")
      o.cases = std::stoull(value());
    else if (a == "--seed")
      o.seed = std::stoull(value());
    else if (a == "--case")
      o.one_case = std::stoull(value());
    else if (a == "--input")
      o.input = value();
    else if (a == "--save")
      o.save = value();
    else if (a == "--crash-dir")
      o.crash_dir = value();
    else if (a == "--timeout-s")
      o.timeout_s = std::stod(value());
    else if (a == "--keep-going")
      o.keep_going = true;
    else if (a == "--no-fork")
      o.fork = false;
    else if (a == "--no-regressions")
      o.regressions = false;
    else if (a == "--list") {
      for (const auto& t : all_targets()) std::puts(t.name.c_str());
      return 0;
    } else {
      usage();
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  if (o.targets.empty())
    for (const auto& t : all_targets()) o.targets.push_back(t.name);
  int status = 0;
  for (const auto& name : o.targets) {
    Plan p;
    p.target = find_target(name);
    if (!p.target) {
      std::fprintf(stderr, "fuzz_readers: no target '%s' (--list names them)\n", name.c_str());
      return 2;
    }
    p.seed = o.seed;
    p.cases = o.cases;
    p.context.source_dir = SILOSENSE_SOURCE_DIR;
    p.context.scratch =
        (fs::temp_directory_path() / ("silosense_fuzz_" + name + "_" + std::to_string(getpid())))
            .string();
    fs::create_directories(p.context.scratch);
    p.corpus = p.target->corpus(p.context);
    std::uint64_t digest = fnv1a("");
    for (const auto& c : p.corpus) digest = fnv1a(c, digest);
    Shared solo;
    if (o.one_case || o.input) {  // one input, in this process: a crash shows its own report
      Item it = o.input ? Item{"input " + *o.input, read_bytes(*o.input), 0, *o.input, std::nullopt}
                        : case_item(p, *o.one_case);
      std::printf("fuzz %s: %s, %zu bytes: %s\n", name.c_str(), it.label.c_str(), it.bytes.size(),
                  it.description.c_str());
      if (o.save) write_bytes(*o.save, it.bytes);
      std::fflush(stdout);
      const std::string what = run_checked(p, it, solo);
      std::printf("fuzz %s: %s\n", name.c_str(),
                  !what.empty()       ? what.c_str()
                  : solo.accepted     ? "accepted"
                  : solo.input_errors ? "input error (a good outcome)"
                                      : "run failure (a good outcome)");
      status = what.empty() ? status : 1;
    } else {
      if (o.regressions) p.regressions = regressions_of(*p.target, p.context.source_dir);
      // The seeds must read: a seed the reader refuses tests nothing but its first error.
      for (std::size_t k = 0; k < p.corpus.size(); ++k) {
        Shared s;
        const Item seed{"seed " + std::to_string(k), p.corpus[k], 0, "seed", std::nullopt};
        std::string message;
        const std::string what = run_checked(p, seed, s, &message);
        if (!what.empty() || !s.accepted)
          std::fprintf(stderr, "fuzz %s: warning: seed entry %zu is refused: %s%s\n", name.c_str(),
                       k, what.c_str(), message.c_str());
      }
      std::printf(
          "fuzz %s: seed %llu, %zu cases, %zu seed entries (digest %016llx), %zu "
          "regression inputs\n",
          name.c_str(), static_cast<unsigned long long>(o.seed), o.cases, p.corpus.size(),
          static_cast<unsigned long long>(digest), p.regressions.size());
      std::fflush(stdout);
      const auto t0 = std::chrono::steady_clock::now();
      int s = 0;
      if (o.fork) {
        s = supervise(o, p);
      } else {
        Shared shared;
        s = run_items(o, p, 0, shared) == 0 ? 0 : 1;
      }
      const double dt =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("fuzz %s: %.2f s (%.3f ms per input)\n", name.c_str(), dt,
                  1e3 * dt / static_cast<double>(std::max<std::size_t>(p.total(), 1)));
      if (s != 0) status = 1;
    }
    std::error_code ec;
    fs::remove_all(p.context.scratch, ec);
  }
  return status;
}
