// A real run of a tiny two-member ensemble through the built binary: --jobs 2 gives the same
// run and surface files, bit for bit, as --jobs 1; a rerun skips both members; a run stopped
// with SIGTERM after a member's checkpoint resumes that member and ends with the same files.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <thread>

#include "cli_run.h"
#include "silosense/io/checkpoint_file.h"
#include "silosense/io/ensemble_file.h"
#include "tiny_ensemble.h"

namespace silosense::test {
namespace {
namespace fs = std::filesystem;

TEST(EnsembleRun, JobsDoNotChangeResultsRerunSkipsAndStopResumes) {
  const std::string ens = write_ensemble();
  const std::string two = temp_path("jobs2"), one = temp_path("jobs1"), cut = temp_path("cut");
  for (const auto& d : {two, one, cut}) fs::remove_all(d);

  auto r = run_silosense(fmt::format("ensemble run {} -o {} --jobs 2", quoted(ens), quoted(two)));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2/2 done (0 skipped"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("ensemble: start m01-seed-3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ensemble: done m02-seed-4"), std::string::npos) << r.err;
  r = run_silosense(fmt::format("ensemble run {} -o {} --jobs 1", quoted(ens), quoted(one)));
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_members(two, one);

  // A rerun finds both members done.
  r = run_silosense(fmt::format("ensemble run {} -o {}", quoted(ens), quoted(two)));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2/2 done (2 skipped as done before, 0 resumed)"), std::string::npos)
      << r.out;
  EXPECT_EQ(r.err.find("ensemble: start"), std::string::npos) << r.err;
  // `inspect DIR` lists the members with their status.
  r = run_silosense(fmt::format("inspect {}", quoted(two)));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 members, 2 done, 0 failed"), std::string::npos) << r.out;

  // SIGTERM to the parent once the first member has a checkpoint in its discharge.
  const pid_t parent = fork();
  if (parent == 0) {
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(kSilosense, kSilosense, "ensemble", "run", ens.c_str(), "-o", cut.c_str(), "--jobs", "1",
          "--checkpoint-every", "0.5", static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::string ckpt = cut + "/members/m01-seed-3/run.h5.ckpt";
  bool caught = false;
  for (int i = 0; i < 6000 && !caught; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (!fs::exists(ckpt)) continue;
    try {
      caught = io::read_checkpoint(ckpt).integer("silo.phase") >= 1;
    } catch (const std::exception&) {
      // renamed into place between the two calls
    }
  }
  ASSERT_TRUE(caught) << "no checkpoint of m01 appeared";
  kill(parent, SIGTERM);
  int status = 0;
  waitpid(parent, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const io::Ensemble stopped = io::read_ensemble_file(cut);
  EXPECT_EQ(stopped.members[0].status, io::MemberStatus::kPending);
  EXPECT_TRUE(fs::exists(ckpt));

  r = run_silosense(fmt::format("ensemble run {} -o {} --jobs 1", quoted(ens), quoted(cut)));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2/2 done (0 skipped as done before, 1 resumed)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("start m01-seed-3 (resumed from its checkpoint)"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(ckpt));
  expect_same_members(cut, one);
}

TEST(EnsembleRun, FailedMemberIsRecordedAndOthersRun) {
  // The second member cannot write its run file (a non-empty folder stands in its place).
  const std::string ens = write_ensemble();
  const std::string dir = temp_path("failing");
  fs::remove_all(dir);
  auto r = run_silosense(fmt::format("ensemble expand {} -o {}", quoted(ens), quoted(dir)));
  ASSERT_EQ(r.code, 0) << r.err;
  fs::create_directories(dir + "/members/m02-seed-4/run.h5/blocked");
  r = run_silosense(fmt::format("ensemble run {} -o {} --jobs 2", quoted(ens), quoted(dir)));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("FAILED m02-seed-4: simulate exited with code"), std::string::npos) << r.err;
  const io::Ensemble e = io::read_ensemble_file(dir);
  EXPECT_EQ(e.members[0].status, io::MemberStatus::kDone);
  EXPECT_EQ(e.members[1].status, io::MemberStatus::kFailed);
  EXPECT_NE(e.members[1].error.find("log: members/m02-seed-4/log.txt"), std::string::npos)
      << e.members[1].error;
}

}  // namespace
}  // namespace silosense::test
