// Kill and resume: a silo run killed with SIGKILL and resumed from its checkpoint
// ends with the same frames and history, bit for bit, as an uninterrupted run; frame numbering
// and the XDMF series continue. Plus the resume errors a user can make, and checkpoints this build
// must refuse: one with an entry missing, one of an older format version, one gone stale.
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "cli_run.h"
#include "silosense/io/checkpoint_file.h"
#include "silosense/io/snapshot_file.h"

namespace silosense::test {
namespace {

// The small centre preset shrunk to 500 grains in a 0.3 m silo (as tests/dem/test_silo_run).
std::string tiny_scenario() {
  std::string t =
      read_text(std::string(SILOSENSE_SOURCE_DIR) + "/data/scenarios/small_center.toml");
  for (auto [from, to] : {std::pair{"diameter = 0.6", "diameter = 0.3"},
                          {"height = 0.5", "height = 0.3"},
                          {"particles = 4000", "particles = 500"},
                          {"height = 0.40", "height = 0.20"},
                          {"size_x = 0.20", "size_x = 0.14"},
                          {"size_y = 0.20", "size_y = 0.14"},
                          {"max_time_s = 3.0", "max_time_s = 1.0"},
                          {"max_time_s = 12.0", "max_time_s = 6.0"}}) {
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) t.replace(pos, std::string(from).size(), to);
  }
  return t;
}

// Starts `silosense simulate` in a child process; returns its pid.
pid_t start_simulate(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(kSilosense), const_cast<char*>("simulate")};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(kSilosense, argv.data());
    _exit(127);
  }
  return pid;
}

// Phase and frames of the checkpoint now on disk, or -1 while there is none.
std::pair<long, long> checkpoint_progress(const std::string& path) {
  if (!std::filesystem::exists(path)) return {-1, -1};
  try {
    const auto c = io::read_checkpoint(path);
    return {c.integer("silo.phase"), c.integer("silo.run_file.frames")};
  } catch (const std::exception&) {
    return {-1, -1};  // renamed away between the two calls
  }
}

void expect_same_run(const std::string& a_path, const std::string& b_path) {
  io::SnapshotReader a(a_path), b(b_path);
  ASSERT_EQ(a.frame_count(), b.frame_count());
  for (std::size_t k = 0; k < a.frame_count(); ++k) {
    const auto fa = a.frame(k), fb = b.frame(k);
    EXPECT_EQ(a.frames()[k].name, b.frames()[k].name);
    EXPECT_EQ(fa.time_s, fb.time_s) << "frame " << k;
    EXPECT_EQ(fa.step, fb.step) << "frame " << k;
    EXPECT_EQ(fa.discharged_mass_kg, fb.discharged_mass_kg) << "frame " << k;
    EXPECT_EQ(fa.id, fb.id) << "frame " << k;
    EXPECT_EQ(fa.position, fb.position) << "frame " << k;
    EXPECT_EQ(fa.velocity, fb.velocity) << "frame " << k;
    EXPECT_EQ(fa.angular_velocity, fb.angular_velocity) << "frame " << k;
  }
  const auto ha = a.history(), hb = b.history();
  ASSERT_EQ(ha.size(), hb.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < ha.size(); ++i)
    differing += ha[i].time_s != hb[i].time_s || ha[i].step != hb[i].step ||
                 ha[i].mass_inside_kg != hb[i].mass_inside_kg ||
                 ha[i].kinetic_energy_j != hb[i].kinetic_energy_j ||
                 ha[i].contacts != hb[i].contacts;
  EXPECT_EQ(differing, 0u);
}

TEST(SimulateResume, KilledRunResumesToTheSameFinalFrameBitForBit) {
  const auto scenario = temp_path("tiny.toml");
  write_text(scenario, tiny_scenario());
  const auto whole = temp_path("whole.h5"), killed = temp_path("killed.h5");
  const auto ckpt = killed + ".ckpt";
  std::filesystem::remove(ckpt);

  const auto ref = run_silosense(
      fmt::format("simulate {} -o {} -q --threads 1", quoted(scenario), quoted(whole)));
  ASSERT_EQ(ref.code, 0) << ref.err;

  // Killed once the discharge has written a couple of frames past a checkpoint.
  const pid_t pid = start_simulate(
      {scenario, "-o", killed, "-q", "--threads", "1", "--checkpoint-every", "0.05"});
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  bool exited = false;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto [phase, frames] = checkpoint_progress(ckpt);
    if (phase == 2 && frames >= 3) break;  // SiloPhase::kDischarge
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(exited) << "the run ended before it could be killed";
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  {
    io::SnapshotReader partial(killed);
    EXPECT_LT(partial.frame_count(), io::SnapshotReader(whole).frame_count());
  }

  // Resumed with two threads: the result does not depend on the thread count either.
  const auto res = run_silosense(fmt::format("simulate --resume {} --threads 2 -q", quoted(ckpt)));
  ASSERT_EQ(res.code, 0) << res.err;
  EXPECT_NE(res.out.find(killed), std::string::npos) << res.out;
  EXPECT_FALSE(std::filesystem::exists(ckpt)) << "a finished run removes its checkpoint";
  expect_same_run(whole, killed);
  // The sidecar lists every frame once, in order.
  const auto xmf = read_text(io::xdmf_path_for(killed));
  const io::SnapshotReader done(killed);
  std::size_t grids = 0;
  for (auto p = xmf.find("<Grid Name=\"frame_"); p != std::string::npos;
       p = xmf.find("<Grid Name=\"frame_", p + 1))
    ++grids;
  EXPECT_EQ(grids, done.frame_count());
}

TEST(SimulateResume, BadResumesAreInputErrors) {
  const auto scenario = temp_path("tiny.toml");
  write_text(scenario, tiny_scenario());
  const auto not_ckpt = temp_path("notes.txt");
  write_text(not_ckpt, "not a checkpoint");

  auto r = run_silosense("simulate --resume " + quoted(not_ckpt));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("notes.txt"), std::string::npos) << r.err;

  r = run_silosense(fmt::format("simulate {} --resume {}", quoted(scenario), quoted(not_ckpt)));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("drop the scenario"), std::string::npos) << r.err;

  r = run_silosense(fmt::format("simulate {} -o {} --checkpoint {}", quoted(scenario),
                                quoted(temp_path("x.h5")), quoted(temp_path("x.ckpt"))));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--checkpoint-every"), std::string::npos) << r.err;

  const auto generic = std::string(SILOSENSE_SOURCE_DIR) + "/tests/scenario/data/drop_test.toml";
  r = run_silosense(fmt::format("simulate {} -o {} --checkpoint-every 5", quoted(generic),
                                quoted(temp_path("g.h5"))));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("silo scenarios"), std::string::npos) << r.err;

  // A checkpoint whose run file was replaced by a shorter one.
  const auto run = temp_path("run.h5"), ckpt = temp_path("run.ckpt");
  const pid_t pid = start_simulate({scenario, "-o", run, "-q", "--threads", "1",
                                    "--checkpoint-every", "0.05", "--checkpoint", ckpt});
  while (checkpoint_progress(ckpt).second < 2) {
    int status = 0;
    ASSERT_NE(waitpid(pid, &status, WNOHANG), pid) << "the run ended before the checkpoint";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  r = run_silosense(fmt::format("simulate {} -o {} -q", quoted(generic), quoted(run)));
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_silosense(fmt::format("simulate --resume {} -q", quoted(ckpt)));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("not the run file this checkpoint belongs to"), std::string::npos) << r.err;
}

// Runs `scenario` with checkpoints into `run` and kills it once the checkpoint holds `frames`
// frames; false when the run ended first.
bool killed_after_checkpoint(const std::string& scenario, const std::string& run,
                             const std::string& ckpt, long frames) {
  std::filesystem::remove(ckpt);
  const pid_t pid = start_simulate({scenario, "-o", run, "-q", "--threads", "1",
                                    "--checkpoint-every", "0.05", "--checkpoint", ckpt});
  while (checkpoint_progress(ckpt).second < frames) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  return true;
}

void expect_refused(const RunResult& r, const std::vector<std::string>& parts) {
  EXPECT_EQ(r.code, 2) << r.err;
  for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << p << "\n" << r.err;
}

TEST(SimulateResume, StaleOrForeignCheckpointsAreInputErrors) {
  const auto scenario = temp_path("tiny.toml");
  write_text(scenario, tiny_scenario());
  const auto run = temp_path("run.h5"), ckpt = temp_path("run.ckpt");
  ASSERT_TRUE(killed_after_checkpoint(scenario, run, ckpt, 2)) << "the run ended before the kill";
  const io::Checkpoint good = io::read_checkpoint(ckpt);

  // One entry removed, of the driver and of the engine: named, with the file and the fix. The
  // refusals come before the run file is cut back, so it stays as the checkpoint left it.
  for (const std::string key : {"silo.discharge.next_frame_time_s", "engine.clock.step"}) {
    io::Checkpoint missing = good;
    ASSERT_EQ(missing.reals.erase(key) + missing.ints.erase(key), 1u) << key;
    const auto path = temp_path("missing.ckpt");
    io::write_checkpoint(path, missing);
    expect_refused(run_silosense(fmt::format("simulate --resume {} -q", quoted(path))),
                   {"missing.ckpt", "\"" + key + "\"", "is missing", "without --resume"});
  }

  // An older format version, as an older silosense left it: refused on the version, naming the
  // file's and this build's, before any entry is read.
  const auto old = temp_path("old.ckpt");
  std::filesystem::copy_file(ckpt, old, std::filesystem::copy_options::overwrite_existing);
  {
    const hid_t file = H5Fopen(old.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const hid_t attr = H5Aopen(file, "version", H5P_DEFAULT);
    ASSERT_GE(attr, 0);
    const std::int64_t older = io::kCheckpointVersion - 1;
    EXPECT_GE(H5Awrite(attr, H5T_NATIVE_INT64, &older), 0);
    H5Aclose(attr);
    H5Fclose(file);
  }
  expect_refused(
      run_silosense(fmt::format("simulate --resume {} -q", quoted(old))),
      {"old.ckpt", fmt::format("format version {}", io::kCheckpointVersion - 1),
       fmt::format("reads format version {}", io::kCheckpointVersion), "without --resume"});

  // Stale: its run file now holds another scenario's run. The message names the checkpoint and
  // says the scenario differs.
  const auto other = temp_path("other.h5");
  const auto generic = std::string(SILOSENSE_SOURCE_DIR) + "/tests/scenario/data/drop_test.toml";
  auto r = run_silosense(fmt::format("simulate {} -o {} -q", quoted(generic), quoted(other)));
  ASSERT_EQ(r.code, 0) << r.err;
  expect_refused(
      run_silosense(fmt::format("simulate --resume {} -o {} -q", quoted(ckpt), quoted(other))),
      {"run.ckpt", "other.h5", "stale checkpoint", "the scenario differs", "without --resume"});

  // Another scenario's text in the checkpoint (a foreign checkpoint over this run file).
  io::Checkpoint foreign = good;
  foreign.texts["run.scenario_text"] += "\n# edited\n";
  const auto foreign_path = temp_path("foreign.ckpt");
  io::write_checkpoint(foreign_path, foreign);
  expect_refused(run_silosense(fmt::format("simulate --resume {} -q", quoted(foreign_path))),
                 {"foreign.ckpt", "the scenario differs", "without --resume"});

  // None of the refusals touched the checkpoint or its run file: it still resumes.
  r = run_silosense(fmt::format("simulate --resume {} -q", quoted(ckpt)));
  EXPECT_EQ(r.code, 0) << r.err;
}

}  // namespace
}  // namespace silosense::test
