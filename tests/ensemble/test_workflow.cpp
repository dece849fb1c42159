// The Snakemake workflow `ensemble plan` writes, run for real on the tiny two-member ensemble:
// `snakemake -j 2` gives the same run and surface files as `ensemble run`; a rerun does
// nothing; a deleted surface file reruns that member's volume step only (made through the Slurm
// profile, with an sbatch that runs the job script on this machine), then the whole-ensemble
// rules; a member made to fail
// does not stop the other, and `--config partial=true` optimizes and reports on the one that
// finished. Skipped, saying so, where snakemake is not installed.
#include <sys/stat.h>

#include <cstdlib>

#include "cli_run.h"
#include "silosense/io/ensemble_file.h"
#include "tiny_ensemble.h"

namespace silosense::test {
namespace {
namespace fs = std::filesystem;

bool have_snakemake() { return std::system("snakemake --version >/dev/null 2>&1") == 0; }

RunResult snakemake(const std::string& dir, const std::string& extra) {
  return run_command("snakemake",
                     fmt::format("-s {}/Snakefile -j 2 --keep-going {}", quoted(dir), extra));
}

std::string plan(const std::string& ens, const std::string& dir) {
  fs::remove_all(dir);
  const auto r = run_silosense(fmt::format(
      "ensemble plan {} -o {} --sensors 1 --optimize-threads 1", quoted(ens), quoted(dir)));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("snakemake -j 2 --keep-going"), std::string::npos) << r.out;
  return dir;
}

fs::file_time_type mtime(const std::string& path) { return fs::last_write_time(path); }

// A stand-in for Slurm's sbatch: records its arguments and runs the job script in the
// background, as a cluster node would, printing a job id (--parsable).
void write_fake_sbatch(const std::string& bin) {
  fs::create_directories(bin);
  const std::string path = bin + "/sbatch";
  write_text(path,
             "#!/bin/sh\n"
             "echo \"$@\" >> \"$(dirname \"$0\")/sbatch.args\"\n"
             "for a in \"$@\"; do case $a in --output=*) out=${a#--output=};; esac; "
             "script=$a; done\n"
             "id=$$\n"
             "out=$(echo \"$out\" | sed \"s/%j/$id/\")\n"
             "nohup sh \"$script\" > \"$out\" 2>&1 &\n"
             "echo $id\n");
  chmod(path.c_str(), 0755);
}

TEST(EnsembleWorkflow, SameFilesAsEnsembleRunRerunsOnlyWhatIsMissing) {
  if (!have_snakemake()) GTEST_SKIP() << "snakemake is not installed (apt-get install snakemake)";
  const std::string ens = write_ensemble();
  const std::string run_dir = temp_path("ensemble_run");
  fs::remove_all(run_dir);
  auto r =
      run_silosense(fmt::format("ensemble run {} -o {} --jobs 2", quoted(ens), quoted(run_dir)));
  ASSERT_EQ(r.code, 0) << r.err;

  const std::string wf = plan(ens, temp_path("workflow"));
  r = snakemake(wf, "");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* f : {"layouts.json", "layouts.errors.json", "evaluate.json", "report/index.html",
                        "workflow/members.txt"})
    EXPECT_TRUE(fs::exists(wf + "/" + f)) << f;
  // Every member done in ensemble.json (collect), every dataset equal to the runner's, and the
  // run files byte for byte (the surface files name their run file's path, which differs).
  expect_same_members(wf, run_dir);
  const io::Ensemble e = io::read_ensemble_file(wf);
  for (const auto& m : e.members)
    EXPECT_EQ(read_text(wf + "/" + m.run), read_text(run_dir + "/" + m.run)) << m.name;
  EXPECT_NE(read_text(wf + "/members/m01-seed-3/log.txt")
                .find("$ silosense simulate members/m01-seed-3/scenario.toml -o "
                      "members/m01-seed-3/run.h5 --threads 1 --checkpoint-every 30"),
            std::string::npos);

  // A rerun has nothing to do.
  r = snakemake(wf, "");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("Nothing to be done"), std::string::npos) << r.err;

  // Without m02's surface file, only its volume step runs, then the whole-ensemble rules; this
  // time through the Slurm profile, unchanged.
  const std::string m01 = wf + "/members/m01-seed-3", m02 = wf + "/members/m02-seed-4";
  const auto run1 = mtime(m01 + "/run.h5"), run2 = mtime(m02 + "/run.h5"),
             surf1 = mtime(m01 + "/surface.h5");
  fs::remove(m02 + "/surface.h5");
  const std::string bin = temp_path("fake_slurm");
  fs::remove_all(bin);
  write_fake_sbatch(bin);
  r = run_command("env",
                  fmt::format("PATH={}:\"$PATH\" snakemake -s {}/Snakefile --profile {}/slurm "
                              "members/m02-seed-4/surface.h5",
                              quoted(bin), quoted(wf), quoted(wf)));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.err.find("rule simulate"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rule volume"), std::string::npos) << r.err;
  r = snakemake(wf, "");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("rule simulate"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("rule volume"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("rule optimize"), std::string::npos) << r.err;
  EXPECT_EQ(mtime(m01 + "/run.h5"), run1);
  EXPECT_EQ(mtime(m02 + "/run.h5"), run2);
  EXPECT_EQ(mtime(m01 + "/surface.h5"), surf1);
  expect_same_members(wf, run_dir);
  const std::string args = read_text(bin + "/sbatch.args");
  EXPECT_NE(args.find("--job-name=silosense-volume --cpus-per-task=1 --mem=102 --time=30"),
            std::string::npos)
      << args;
  EXPECT_TRUE(fs::exists(wf + "/logs/optimize.log"));
  bool slurm_log = false;
  for (const auto& f : fs::directory_iterator(wf + "/logs/slurm"))
    slurm_log |= f.path().filename().string().rfind("volume-member=m02-seed-4-", 0) == 0;
  EXPECT_TRUE(slurm_log) << "no Slurm log of m02's volume job in logs/slurm/";
}

TEST(EnsembleWorkflow, FailedMemberDoesNotStopTheOther) {
  if (!have_snakemake()) GTEST_SKIP() << "snakemake is not installed (apt-get install snakemake)";
  const std::string ens = write_ensemble();
  const std::string wf = plan(ens, temp_path("failing"));
  // m02's scenario gains a key the reader refuses: its simulate exits with code 2.
  const std::string bad = wf + "/members/m02-seed-4/scenario.toml";
  write_text(bad, read_text(bad) + "\n[typo]\nkey = 1\n");
  auto r = snakemake(wf, "");
  EXPECT_NE(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(wf + "/members/m01-seed-3/surface.h5"));
  EXPECT_FALSE(fs::exists(wf + "/members/m02-seed-4/run.h5"));
  EXPECT_FALSE(fs::exists(wf + "/layouts.json"));
  EXPECT_NE(r.err.find("members/m02-seed-4/log.txt"), std::string::npos) << r.err;

  // On the members that finished: collect names the missing one, optimize and report go on.
  r = snakemake(wf, "--config partial=true");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(wf + "/report/index.html"));
  EXPECT_EQ(read_text(wf + "/workflow/members.txt"), "m01-seed-3 done\nm02-seed-4 failed\n");
  const std::string collect_log = read_text(wf + "/logs/collect.log");
  EXPECT_NE(collect_log.find("warning: missing member m02-seed-4: error:"), std::string::npos)
      << collect_log;
  EXPECT_NE(collect_log.find("1/2 members finished"), std::string::npos) << collect_log;
  const io::Ensemble e = io::read_ensemble_file(wf);
  EXPECT_EQ(e.members[0].status, io::MemberStatus::kDone);
  EXPECT_EQ(e.members[1].status, io::MemberStatus::kFailed);
  EXPECT_NE(e.members[1].error.find("(log: members/m02-seed-4/log.txt)"), std::string::npos)
      << e.members[1].error;
}

}  // namespace
}  // namespace silosense::test
