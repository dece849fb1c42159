// The reliability matrix's runner and its shared inputs (see matrix.h).
#include "matrix.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <map>

#include "tiny_silo.h"

namespace silosense::test {
namespace {

namespace fs = std::filesystem;

// The tiny silo (tests/support/tiny_silo.h) with a frame every 0.25 s of its discharge.
std::string tiny_scenario() {
  std::string t = kTinySilo;
  const std::string after = "[discharge]\nmax_time_s = 3.0\n";
  t.insert(t.find(after) + after.size(), "snapshot_every_s = 0.25\n");
  return t;
}

constexpr const char* kSilo = R"([silo]
diameter_m = 0.3
height_m = 0.3
mount_height_m = 0.35
[material]
name = "corn"
bulk_density_kg_m3 = 700
)";

const fs::path& fixture_dir() {
  static const fs::path dir = fs::path(SILOSENSE_BINARY_DIR) / "tmp" / "reliability_fixtures";
  return dir;
}

// Runs silosense in the fixture folder; fails the test with its stderr when it fails.
void build_with(const std::string& args) {
  const RunResult r = run_silosense(args);
  ASSERT_EQ(r.code, 0) << "building a fixture: silosense " << args << "\n" << r.err;
}

std::string in_dir(const std::string& name) { return quoted((fixture_dir() / name).string()); }

struct Builder {
  std::vector<std::string> needs;
  std::function<void()> build;
};

const std::map<std::string, Builder>& builders() {
  static const std::map<std::string, Builder> b = {
      {"tiny.toml",
       {{}, [] { write_text((fixture_dir() / "tiny.toml").string(), tiny_scenario()); }}},
      {"silo.toml", {{}, [] { write_text((fixture_dir() / "silo.toml").string(), kSilo); }}},
      {"tiny.h5",
       {{"tiny.toml"},
        [] {
          build_with(fmt::format("simulate {} -o {} -q", in_dir("tiny.toml"), in_dir("tiny.h5")));
        }}},
      {"tiny.xmf", {{"tiny.h5"}, [] {}}},
      {"tiny.surfaces.h5",
       {{"tiny.h5"},
        [] {
          build_with(fmt::format("volume {} -o {}", in_dir("tiny.h5"), in_dir("tiny.surfaces.h5")));
        }}},
      {"layouts.json",
       {{"tiny.surfaces.h5"},
        [] {
          build_with(fmt::format("optimize {} --validate none --sensors 1-2 -o {}",
                                 in_dir("tiny.surfaces.h5"), in_dir("layouts.json")));
        }}},
      {"layouts.errors.json", {{"layouts.json"}, [] {}}},
      {"readings.csv",
       {{"layouts.json", "silo.toml"},
        [] {
          build_with(fmt::format("readings --layout {} --surfaces {} --silo {} -o {}",
                                 in_dir("layouts.json"), in_dir("tiny.surfaces.h5"),
                                 in_dir("silo.toml"), in_dir("readings.csv")));
        }}},
      {"dump.lammps",
       {{},
        [] {
          write_text(
              (fixture_dir() / "dump.lammps").string(),
              liggghts_frame(0, 48, 0.0, 0.0, 0.0) + liggghts_frame(1000, 48, 0.0, 0.0, 0.0));
        }}},
  };
  return b;
}

// Built when its stamp is missing or older than the binary (a rebuilt silosense rebuilds them).
bool fresh(const std::string& name) {
  const fs::path stamp = fixture_dir() / (name + ".done");
  std::error_code ec;
  if (!fs::exists(stamp, ec)) return false;
  return fs::last_write_time(stamp) >= fs::last_write_time(kSilosense);
}

void ensure(const std::string& name) {
  const auto it = builders().find(name);
  ASSERT_NE(it, builders().end()) << "no fixture named " << name;
  if (fresh(name)) return;
  for (const auto& need : it->second.needs) {
    ensure(need);
    if (::testing::Test::HasFatalFailure()) return;
  }
  it->second.build();
  if (::testing::Test::HasFatalFailure()) return;
  write_text((fixture_dir() / (name + ".done")).string(), "built\n");
}

// Leftovers a writer must never leave: its temporary files.
void expect_no_half_files(const std::string& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    const bool temp = n.ends_with(".tmp") || n.ends_with(".part");
    EXPECT_FALSE(temp) << "a temporary file is left behind: " << e.path();
  }
}

}  // namespace

std::string fixture(const std::string& name) {
  fs::create_directories(fixture_dir());
  const std::string lock = (fixture_dir() / ".lock").string();
  const int fd = ::open(lock.c_str(), O_CREAT | O_RDWR, 0644);
  EXPECT_GE(fd, 0) << "cannot open " << lock;
  if (fd >= 0) ::flock(fd, LOCK_EX);
  ensure(name);
  if (fd >= 0) {
    ::flock(fd, LOCK_UN);
    ::close(fd);
  }
  return (fixture_dir() / name).string();
}

void copy_fixtures(const std::vector<std::string>& names, const std::string& dir) {
  for (const auto& n : names) {
    const std::string from = fixture(n);
    if (::testing::Test::HasFatalFailure()) return;
    fs::copy_file(from, fs::path(dir) / n, fs::copy_options::overwrite_existing);
  }
}

std::string file_text(const std::string& path) { return read_text(path); }
void put_text(const std::string& path, const std::string& text) { write_text(path, text); }

void edit_file(const std::string& path, const std::string& from, const std::string& to) {
  std::string t = read_text(path);
  const auto pos = t.find(from);
  ASSERT_NE(pos, std::string::npos) << "\"" << from << "\" not found in " << path;
  t.replace(pos, from.size(), to);
  write_text(path, t);
}

void flip_byte(const std::string& path, long offset) {
  std::string t = read_text(path);
  ASSERT_FALSE(t.empty()) << path;
  const long n = static_cast<long>(t.size());
  const long at = offset < 0 ? n + offset : offset;
  ASSERT_TRUE(at >= 0 && at < n) << "offset " << offset << " outside " << path;
  t[static_cast<std::size_t>(at)] = static_cast<char>(t[static_cast<std::size_t>(at)] ^ 0x5a);
  write_text(path, t);
}

void run_case(const Case& c) {
  const std::string dir = fs::path(temp_path("x")).parent_path().string();
  for (const auto& e : fs::directory_iterator(dir)) fs::remove_all(e.path());
  copy_fixtures(c.fixtures, dir);
  if (::testing::Test::HasFatalFailure()) return;
  if (c.setup) c.setup(dir);
  if (::testing::Test::HasFatalFailure()) return;
  std::map<std::string, std::string> before;
  for (const auto& f : c.unchanged) before[f] = read_text((fs::path(dir) / f).string());

  const std::string out = (fs::path(dir) / "stdout.txt").string();
  const std::string err = (fs::path(dir) / "stderr.txt").string();
  const std::string cmd =
      fmt::format("cd {} && timeout -s KILL {} {} {} >{} 2>{}", quoted(dir), c.timeout_s,
                  quoted(kSilosense), c.args, quoted(out), quoted(err));
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  fs::remove(out);
  fs::remove(err);

  ASSERT_NE(r.code, 137) << "silosense " << c.args << ": killed after " << c.timeout_s
                         << " s (a hang)\n"
                         << r.err;
  EXPECT_EQ(r.code, c.exit_code) << "silosense " << c.args << "\nstderr:\n" << r.err;
  for (const char* crash : {"AddressSanitizer", "runtime error:", "terminate called",
                            "Segmentation fault", "HDF5-DIAG", "LeakSanitizer"})
    EXPECT_EQ(r.err.find(crash), std::string::npos) << crash << "\n" << r.err;
  if (c.exit_code != 0) {
    EXPECT_FALSE(c.message.empty()) << c.name << ": a failing case must say what it expects";
  }
  for (const auto& m : c.message)
    EXPECT_NE(r.err.find(m), std::string::npos) << "message lacks \"" << m << "\":\n" << r.err;
  for (const auto& [f, text] : before)
    EXPECT_EQ(read_text((fs::path(dir) / f).string()), text) << f << " was changed";
  for (const auto& f : c.absent)
    EXPECT_FALSE(fs::exists(fs::path(dir) / f)) << f << " should not exist";
  expect_no_half_files(dir);
  if (c.check) c.check(dir, r);
}

}  // namespace silosense::test
