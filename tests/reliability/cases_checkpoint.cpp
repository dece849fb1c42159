// Checkpoints and simulate's outputs: a damaged, truncated, stale or foreign checkpoint is refused
// (exit 2) naming what differs before the run file is touched; the run file is RUN.h5.part until
// the run ends, so a failed run keeps the previous RUN.h5; an output naming an input, or one that
// another silosense is writing, is refused.
//
// The checkpoint fixture (ck/) is a run of tiny.toml with seed 4 killed after a few checkpoints.
// Its temporary run file is kept as run.h5.keep (the checkpoint's cli.run_file edited to match
// and its header resealed), since the harness flags any *.part left in a case's folder.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "matrix.h"

namespace silosense::test {
namespace {

namespace fs = std::filesystem;

const fs::path& ck_dir() {
  static const fs::path dir = fs::path(SILOSENSE_BINARY_DIR) / "tmp" / "reliability_ckpt";
  return dir;
}

std::string fnv1a64(const char* data, std::size_t n) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

// Rewrites the 512-byte header of a checkpoint whose content was edited (docs/formats.md).
void reseal(const std::string& path, int version = 3) {
  std::string b = read_text(path);
  ASSERT_GT(b.size(), 512u);
  std::string h = fmt::format("silosense-checkpoint\nversion {}\nbytes {}\nchecksum fnv1a64 {}\n",
                              version, b.size(), fnv1a64(b.data() + 512, b.size() - 512));
  h += fmt::format("header fnv1a64 {}\n", fnv1a64(h.data(), h.size()));
  h.resize(512, '\0');
  b.replace(0, 512, h);
  write_text(path, b);
}

// Replaces every occurrence of `from` by `to` (same length) in a file's bytes.
void replace_bytes(const std::string& path, const std::string& from, const std::string& to) {
  ASSERT_EQ(from.size(), to.size());
  std::string b = read_text(path);
  std::size_t n = 0;
  for (auto p = b.find(from); p != std::string::npos; p = b.find(from, p + 1), ++n)
    b.replace(p, to.size(), to);
  ASSERT_GT(n, 0u) << from << " not in " << path;
  write_text(path, b);
}

void build_ck() {
  const fs::path d = ck_dir();
  fs::remove_all(d);
  fs::create_directories(d);
  std::string toml = read_text(fixture("tiny.toml"));
  const auto seed = toml.find("seed = 3");
  ASSERT_NE(seed, std::string::npos);
  toml.replace(seed, 8, "seed = 4");
  const auto stop = toml.find("stop_mass_fraction = 0.6");
  ASSERT_NE(stop, std::string::npos);
  toml.replace(stop, 24, "stop_mass_fraction = 0.3");
  write_text((d / "ck.toml").string(), toml);
  const std::string run = (d / "run.h5").string(), ckpt = run + ".ckpt";
  const pid_t pid = fork();
  if (pid == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    const std::string scenario = (d / "ck.toml").string();
    execl(kSilosense, kSilosense, "simulate", scenario.c_str(), "-o", run.c_str(), "-q",
          "--threads", "1", "--checkpoint-every", "0.05", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Killed in the discharge (its first frame written), after two more checkpoints, so that a
  // resume has little left to run.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  const std::string xmf = (d / "run.h5.xmf").string();
  while (!fs::exists(xmf) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  for (int k = 0; k < 2; ++k) {
    std::error_code e;
    const auto t = fs::last_write_time(ckpt, e);
    while (fs::last_write_time(ckpt, e) == t && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the checkpoint fixture run ended too soon";
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_TRUE(fs::exists(ckpt));
  fs::rename(run + ".part", d / "run.h5.keep");
  std::error_code ec;
  fs::remove(d / "run.h5.xmf", ec);
  fs::remove(d / "run.h5.lock", ec);
  replace_bytes(ckpt, "run.h5.part", "run.h5.keep");
  reseal(ckpt);
}

// Copies ck.toml, run.h5.ckpt and run.h5.keep into `dir`, built once per binary under a lock.
void copy_ck(const std::string& dir) {
  fs::create_directories(ck_dir());
  const std::string lock = (fs::path(ck_dir()).parent_path() / "reliability_ckpt.lock").string();
  const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR, 0644);
  ASSERT_GE(fd, 0);
  ::flock(fd, LOCK_EX);
  const fs::path stamp = ck_dir() / "done";
  std::error_code ec;
  if (!fs::exists(stamp, ec) || fs::last_write_time(stamp) < fs::last_write_time(kSilosense)) {
    build_ck();
    if (!::testing::Test::HasFatalFailure()) write_text(stamp.string(), "built\n");
  }
  ::flock(fd, LOCK_UN);
  ::close(fd);
  if (::testing::Test::HasFatalFailure()) return;
  for (const char* f : {"ck.toml", "run.h5.ckpt", "run.h5.keep"})
    fs::copy_file(ck_dir() / f, fs::path(dir) / f, fs::copy_options::overwrite_existing);
}

// Holds out.h5.lock as a running writer would, for the rest of the case's process.
void hold_lock(const std::string& path) {
  const int fd = ::open(path.c_str(), O_CREAT | O_RDWR, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const std::string note = "pid 4242: silosense simulate first.toml -o out.h5\n";
  ASSERT_EQ(::write(fd, note.data(), note.size()), static_cast<ssize_t>(note.size()));
  // The descriptor stays open: the lock lasts until this test process ends.
}

std::string generic_scenario() {
  return read_text(std::string(SILOSENSE_SOURCE_DIR) + "/tests/scenario/data/drop_test.toml");
}

const std::vector<std::string> kDamaged = {"run.h5.ckpt",
                                           "the file is damaged; resume from an earlier "
                                           "checkpoint or run afresh"};
const char* kResume = "simulate --resume run.h5.ckpt -q";

Case resume_case(std::string name, std::function<void(const std::string&)> damage,
                 std::vector<std::string> message, std::string args = kResume) {
  return {.name = std::move(name),
          .setup =
              [damage](const std::string& d) {
                copy_ck(d);
                if (!::testing::Test::HasFatalFailure() && damage) damage(d);
              },
          .args = std::move(args),
          .exit_code = 2,
          .message = std::move(message),
          .unchanged = {"run.h5.keep", "run.h5.ckpt"},
          .absent = {"run.h5"}};
}

void add_corrupt_cases(std::vector<Case>& v) {
  // Byte flips in the header (magic, version, size, checksum, padding), the HDF5 superblock,
  // its metadata, the entries' data and the file's end.
  for (long at : {0L, 10L, 22L, 35L, 50L, 70L, 200L, 511L, 512L, 520L, 600L, 1000L, 2048L, 4096L,
                  -1L, -100L, -1000L, -5000L}) {
    const std::string where = at < 0 ? fmt::format("end_minus_{}", -at) : fmt::format("{}", at);
    auto m = kDamaged;
    v.push_back(resume_case(
        "ckpt_flipped_byte_" + where,
        [at](const std::string& d) { flip_byte(d + "/run.h5.ckpt", at); }, m));
  }
  v.push_back(resume_case(
      "ckpt_flipped_byte_middle",
      [](const std::string& d) {
        const auto n = static_cast<long>(file_text(d + "/run.h5.ckpt").size());
        flip_byte(d + "/run.h5.ckpt", n / 2);
      },
      kDamaged));
  const auto truncate_to = [](long keep) {
    return [keep](const std::string& d) {
      std::string b = file_text(d + "/run.h5.ckpt");
      const long n = static_cast<long>(b.size());
      b.resize(static_cast<std::size_t>(keep < 0 ? n + keep : keep));
      put_text(d + "/run.h5.ckpt", b);
    };
  };
  v.push_back(resume_case("ckpt_truncated_empty", truncate_to(0),
                          {"run.h5.ckpt", "is empty", "the file is damaged"}));
  v.push_back(resume_case("ckpt_truncated_100", truncate_to(100),
                          {"run.h5.ckpt", "truncated", "the file is damaged"}));
  v.push_back(resume_case("ckpt_truncated_header_only", truncate_to(512),
                          {"run.h5.ckpt", "truncated?", "the file is damaged"}));
  v.push_back(resume_case("ckpt_truncated_1000", truncate_to(1000),
                          {"run.h5.ckpt", "truncated?", "the file is damaged"}));
  v.push_back(resume_case("ckpt_truncated_last_byte", truncate_to(-1),
                          {"run.h5.ckpt", "truncated?", "the file is damaged"}));
  v.push_back(resume_case("ckpt_truncated_half",
                          [](const std::string& d) {
                            std::string b = file_text(d + "/run.h5.ckpt");
                            b.resize(b.size() / 2);
                            put_text(d + "/run.h5.ckpt", b);
                          },
                          {"run.h5.ckpt", "truncated?", "the file is damaged"}));
  v.push_back(resume_case("ckpt_extended",
                          [](const std::string& d) {
                            put_text(d + "/run.h5.ckpt", file_text(d + "/run.h5.ckpt") + "junk");
                          },
                          {"run.h5.ckpt", "where its header says", "the file is damaged"}));
  v.push_back(resume_case(
      "ckpt_zeroed_header",
      [](const std::string& d) {
        std::string b = file_text(d + "/run.h5.ckpt");
        std::fill(b.begin(), b.begin() + 512, '\0');
        put_text(d + "/run.h5.ckpt", b);
      },
      kDamaged));
}

void add_foreign_and_stale_cases(std::vector<Case>& v) {
  v.push_back(resume_case(
      "ckpt_foreign_text_file",
      [](const std::string& d) { put_text(d + "/run.h5.ckpt", "notes, not a checkpoint\n"); },
      {"run.h5.ckpt", "not a silosense checkpoint", "--checkpoint-every"}));
  v.push_back(resume_case(
      "ckpt_foreign_run_file",
      [](const std::string& d) {
        fs::copy_file(fixture("tiny.h5"), d + "/run.h5.ckpt", fs::copy_options::overwrite_existing);
      },
      {"run.h5.ckpt", "not a silosense checkpoint: an HDF5 file", "silosense-snapshot"}));
  v.push_back(resume_case(
      "ckpt_foreign_scenario_file",
      [](const std::string& d) { put_text(d + "/run.h5.ckpt", file_text(d + "/ck.toml")); },
      {"run.h5.ckpt", "not a silosense checkpoint"}));
  v.push_back(resume_case(
      "ckpt_newer_format_version", [](const std::string& d) { reseal(d + "/run.h5.ckpt", 99); },
      {"run.h5.ckpt", "format version 99", "reads format version 3", "without --resume"}));
  v.push_back(resume_case("ckpt_stale_other_silosense_version",
                          [](const std::string& d) {
                            const std::string me =
                                "silosense " + std::string(SILOSENSE_VERSION_TEXT);
                            std::string other = me;
                            other.back() = other.back() == '9' ? '8' : '9';
                            replace_bytes(d + "/run.h5.ckpt", me, other);
                            reseal(d + "/run.h5.ckpt");
                          },
                          {"run.h5.ckpt", "stale checkpoint: written by silosense",
                           "--allow-other-version", "without --resume"}));
  v.push_back(resume_case("ckpt_stale_run_file_of_another_scenario",
                          [](const std::string& d) {
                            fs::copy_file(fixture("tiny.h5"), d + "/run.h5.keep",
                                          fs::copy_options::overwrite_existing);
                          },
                          {"run.h5.ckpt", "stale checkpoint", "run.h5.keep", "the scenario differs",
                           "hash", "without --resume"}));
  v.back().unchanged = {"run.h5.ckpt", "run.h5.keep"};
  v.push_back(resume_case("ckpt_missing_run_file",
                          [](const std::string& d) { fs::remove(d + "/run.h5.keep"); },
                          {"run.h5.ckpt", "run.h5.keep", "is missing", "run the scenario afresh"}));
  v.back().unchanged = {"run.h5.ckpt"};
  v.push_back(resume_case("ckpt_missing_run_file_after_finish",
                          [](const std::string& d) {
                            fs::remove(d + "/run.h5.keep");
                            fs::copy_file(fixture("tiny.h5"), d + "/run.h5");
                          },
                          {"run.h5.ckpt", "is missing", "may have finished into"}));
  v.back().unchanged = {"run.h5.ckpt", "run.h5"};
  v.back().absent = {};
  v.push_back(
      resume_case("ckpt_run_file_not_hdf5",
                  [](const std::string& d) { put_text(d + "/run.h5.keep", "not a run file\n"); },
                  {"run.h5.keep"}));
  v.push_back(resume_case("ckpt_resume_other_output", nullptr,
                          {"-o other.h5", "run.h5.ckpt", "drop -o", "without --resume"},
                          "simulate --resume run.h5.ckpt -o other.h5 -q"));
  v.back().absent = {"run.h5", "other.h5"};
  v.push_back(resume_case("ckpt_resume_with_scenario", nullptr, {"drop the scenario"},
                          "simulate ck.toml --resume run.h5.ckpt -q"));
  v.push_back(resume_case("ckpt_resume_missing_checkpoint", nullptr, {"nowhere.ckpt"},
                          "simulate --resume nowhere.ckpt -q"));
  v.push_back(resume_case(
      "ckpt_resume_directory", [](const std::string& d) { fs::create_directories(d + "/adir"); },
      {"adir"}, "simulate --resume adir -q"));
  v.push_back(resume_case(
      "ckpt_relative_path_other_cwd_damaged",
      [](const std::string& d) {
        fs::create_directories(d + "/sub");
        for (const char* f : {"run.h5.ckpt", "run.h5.keep"})
          fs::rename(d + "/" + f, d + "/sub/" + f);
        flip_byte(d + "/sub/run.h5.ckpt", -10);
      },
      {"sub/run.h5.ckpt", "the file is damaged"}, "simulate --resume sub/run.h5.ckpt -q"));
  v.back().unchanged = {"sub/run.h5.ckpt", "sub/run.h5.keep"};
  v.back().absent = {"sub/run.h5", "run.h5"};
  v.push_back(resume_case("ckpt_concurrent_resume_refused",
                          [](const std::string& d) { hold_lock(d + "/run.h5.lock"); },
                          {"-o", "run.h5", "another silosense is writing it", "pid 4242",
                           "write the output elsewhere"}));
}

// A resume that works: from another folder, with a relative path; the run ends in RUN.h5.
Case ok_resume(std::string name, std::string args, std::string sub,
               std::function<void(const std::string&)> more = nullptr) {
  return {.name = std::move(name),
          .setup =
              [sub, more](const std::string& d) {
                copy_ck(d);
                if (::testing::Test::HasFatalFailure()) return;
                if (!sub.empty()) {
                  fs::create_directories(d + "/" + sub);
                  for (const char* f : {"run.h5.ckpt", "run.h5.keep"})
                    fs::rename(d + "/" + f, d + "/" + sub + "/" + f);
                }
                if (more) more(d + "/" + sub);
              },
          .args = std::move(args),
          .exit_code = 0,
          .absent = {sub + "/run.h5.keep", sub + "/run.h5.ckpt", sub + "/run.h5.lock",
                     sub + "/run.h5.xmf.tmp"},
          .check =
              [sub](const std::string& d, const RunResult&) {
                const std::string dir = d + "/" + sub;
                EXPECT_TRUE(fs::exists(dir + "/run.h5"));
                const std::string xmf = file_text(dir + "/run.xmf");
                EXPECT_NE(xmf.find("run.h5:/frames/"), std::string::npos) << xmf.substr(0, 600);
                EXPECT_EQ(xmf.find(".keep"), std::string::npos);
              }};
}

void add_resume_ok_cases(std::vector<Case>& v) {
  v.push_back(
      ok_resume("ok_resume_relative_from_parent", "simulate --resume sub/run.h5.ckpt -q", "sub"));
  v.push_back(ok_resume("ok_resume_in_place", "simulate --resume run.h5.ckpt -q -o run.h5", "."));
  v.push_back(ok_resume("ok_resume_folder_moved", "simulate --resume moved/deeper/run.h5.ckpt -q",
                        "moved/deeper"));
  v.push_back(ok_resume("ok_resume_over_leftovers_of_a_kill", "simulate --resume run.h5.ckpt -q",
                        ".", [](const std::string& d) {
                          put_text(d + "/run.h5.lock", "pid 1: killed\n");
                          put_text(d + "/run.h5.ckpt.tmp", "half");
                        }));
  v.back().absent.push_back("./run.h5.ckpt.tmp");
  Case other = ok_resume(
      "ok_resume_other_version_allowed", "simulate --resume run.h5.ckpt -q --allow-other-version",
      ".", [](const std::string& d) {
        const std::string me = "silosense " + std::string(SILOSENSE_VERSION_TEXT);
        std::string o = me;
        o.back() = o.back() == '9' ? '8' : '9';
        replace_bytes(d + "/run.h5.ckpt", me, o);
        reseal(d + "/run.h5.ckpt");
      });
  v.push_back(other);
}

void add_output_cases(std::vector<Case>& v) {
  v.push_back({.name = "loss_simulate_output_is_scenario",
               .fixtures = {"tiny.toml"},
               .args = "simulate tiny.toml -o tiny.toml -q",
               .message = {"-o tiny.toml", "is also an input", "write the output elsewhere"},
               .unchanged = {"tiny.toml"}});
  v.push_back({.name = "loss_simulate_output_is_scenario_dotted",
               .fixtures = {"tiny.toml"},
               .args = "simulate tiny.toml -o ./sub/../tiny.toml -q",
               .message = {"is also an input"},
               .unchanged = {"tiny.toml"}});
  v.push_back({.name = "loss_simulate_output_is_scenario_through_link",
               .fixtures = {"tiny.toml"},
               .setup = [](const std::string& d) { fs::create_symlink("tiny.toml", d + "/l.h5"); },
               .args = "simulate tiny.toml -o l.h5 -q",
               .message = {"-o l.h5", "is also an input"},
               .unchanged = {"tiny.toml"}});
  v.push_back({.name = "loss_simulate_output_is_checkpoint",
               .fixtures = {"tiny.toml"},
               .setup = [](const std::string& d) { put_text(d + "/run.ckpt", "keep me"); },
               .args = "simulate tiny.toml -o run.ckpt --checkpoint run.ckpt "
                       "--checkpoint-every 1 -q",
               .message = {"-o run.ckpt", "is also an input"},
               .unchanged = {"tiny.toml", "run.ckpt"}});
  v.push_back(
      {.name = "loss_simulate_checkpoint_is_scenario",
       .fixtures = {"tiny.toml"},
       .args = "simulate tiny.toml -o out.h5 --checkpoint tiny.toml --checkpoint-every 1 -q",
       .message = {"--checkpoint tiny.toml", "is also an input"},
       .unchanged = {"tiny.toml"},
       .absent = {"out.h5"}});
  v.push_back({.name = "loss_simulate_checkpoint_is_part_file",
               .fixtures = {"tiny.toml"},
               .args = "simulate tiny.toml -o out.h5 --checkpoint out.h5.part --checkpoint-every 1 "
                       "-q",
               .message = {"--checkpoint out.h5.part", "is also an input"},
               .unchanged = {"tiny.toml"},
               .absent = {"out.h5"}});
  v.push_back(
      {.name = "loss_generic_output_is_scenario",
       .setup = [](const std::string& d) { put_text(d + "/drop.toml", generic_scenario()); },
       .args = "simulate drop.toml -o drop.toml -q",
       .message = {"-o drop.toml", "is also an input"},
       .unchanged = {"drop.toml"}});
  v.push_back({.name = "loss_resume_output_is_checkpoint",
               .setup = [](const std::string& d) { copy_ck(d); },
               .args = "simulate --resume run.h5.ckpt -o run.h5.ckpt -q",
               .message = {"-o run.h5.ckpt", "drop -o"},
               .unchanged = {"run.h5.ckpt", "run.h5.keep"}});
  // A run that fails at run time (the overlap guard, tripped at once) keeps the previous result.
  v.push_back({.name = "loss_failed_run_keeps_previous_result",
               .fixtures = {"tiny.toml", "tiny.h5"},
               .setup =
                   [](const std::string& d) {
                     fs::copy_file(d + "/tiny.h5", d + "/out.h5");
                     edit_file(d + "/tiny.toml", "[run]\n", "[run]\nmax_overlap_ratio = 0.001\n");
                   },
               .args = "simulate tiny.toml -o out.h5 -q",
               .exit_code = 1,
               .message = {"out.h5 is unchanged", "out.failed.h5"},
               .unchanged = {"out.h5", "tiny.toml"},
               .absent = {"out.h5.lock", "out.h5.xmf"},
               .check =
                   [](const std::string& d, const RunResult&) {
                     EXPECT_TRUE(fs::exists(d + "/out.failed.h5"));
                     // It failed in the fill, before its first frame: a sidecar with no frames.
                     EXPECT_NE(file_text(d + "/out.failed.xmf").find("<Xdmf"), std::string::npos);
                     EXPECT_EQ(file_text(d + "/out.failed.xmf").find(".part"), std::string::npos);
                   }});
  v.push_back({.name = "loss_bad_scenario_keeps_previous_result",
               .fixtures = {"tiny.toml", "tiny.h5"},
               .setup =
                   [](const std::string& d) {
                     fs::copy_file(d + "/tiny.h5", d + "/out.h5");
                     edit_file(d + "/tiny.toml", "particles = 500", "particles = -5");
                   },
               .args = "simulate tiny.toml -o out.h5 -q",
               .message = {"tiny.toml", "particles"},
               .unchanged = {"out.h5"},
               .absent = {"out.failed.h5", "out.h5.lock"}});
  v.push_back({.name = "loss_missing_output_folder",
               .fixtures = {"tiny.toml"},
               .args = "simulate tiny.toml -o nofolder/out.h5 -q",
               .message = {"nofolder/out.h5", "check that the folder exists"},
               .unchanged = {"tiny.toml"}});
  v.push_back({.name = "loss_concurrent_silo_writer_refused",
               .fixtures = {"tiny.toml", "tiny.h5"},
               .setup =
                   [](const std::string& d) {
                     fs::copy_file(d + "/tiny.h5", d + "/out.h5");
                     hold_lock(d + "/out.h5.lock");
                   },
               .args = "simulate tiny.toml -o out.h5 -q --checkpoint-every 1",
               .message = {"-o out.h5", "another silosense is writing it", "pid 4242",
                           "silosense simulate first.toml"},
               .unchanged = {"out.h5", "out.h5.lock"},
               .absent = {"out.h5.ckpt", "out.xmf"}});
  v.push_back({.name = "loss_concurrent_generic_writer_refused",
               .setup =
                   [](const std::string& d) {
                     put_text(d + "/drop.toml", generic_scenario());
                     put_text(d + "/out.h5", "the first writer's result");
                     hold_lock(d + "/out.h5.lock");
                   },
               .args = "simulate drop.toml -o out.h5 -q",
               .message = {"-o out.h5", "another silosense is writing it", "pid 4242"},
               .unchanged = {"out.h5"}});
  v.push_back({.name = "ok_generic_replaces_previous_result",
               .setup =
                   [](const std::string& d) {
                     put_text(d + "/drop.toml", generic_scenario());
                     put_text(d + "/out.h5", "an older result");
                     put_text(d + "/out.h5.lock", "pid 1: killed long ago\n");
                   },
               .args = "simulate drop.toml -o out.h5 -q",
               .exit_code = 0,
               .absent = {"out.h5.lock", "out.h5.xmf"},
               .check =
                   [](const std::string& d, const RunResult&) {
                     EXPECT_NE(file_text(d + "/out.h5"), "an older result");
                     EXPECT_NE(file_text(d + "/out.xmf").find("out.h5:/frames"), std::string::npos);
                   }});
  v.push_back(
      {.name = "ok_generic_without_extension",
       .setup = [](const std::string& d) { put_text(d + "/drop.toml", generic_scenario()); },
       .args = "simulate drop.toml -o out -q",
       .exit_code = 0,
       .absent = {"out.lock", "out.h5.xmf"},
       .check =
           [](const std::string& d, const RunResult&) {
             EXPECT_TRUE(fs::exists(d + "/out"));
             EXPECT_NE(file_text(d + "/out.xmf").find("out:/frames"), std::string::npos);
           }});
}

std::vector<Case> checkpoint_cases() {
  std::vector<Case> v;
  add_corrupt_cases(v);
  add_foreign_and_stale_cases(v);
  add_resume_ok_cases(v);
  add_output_cases(v);
  return v;
}

}  // namespace

SILOSENSE_MATRIX(Checkpoints, checkpoint_cases());

}  // namespace silosense::test
