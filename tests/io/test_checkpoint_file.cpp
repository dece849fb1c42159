// Checkpoint files: named entries round-trip with the writer's tool version, and a checkpoint this
// build cannot continue from is an InputError naming the file, what is wrong and the fix. An
// older format version is written here through the HDF5 C API, as an older silosense would have
// left it (plain HDF5 without the header), and must be refused before any entry is read. A
// damaged file (a byte flipped anywhere, truncated) fails its checksum; a failed write leaves no
// PATH.tmp.
#include <fmt/core.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "silosense/io/checkpoint_file.h"
#include "silosense/io/errors.h"
#include "silosense/io/version.h"

namespace io = silosense::io;
using ::testing::HasSubstr;

namespace {

std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() / "silosense_checkpoint_tests" / info->name();
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

io::Checkpoint sample() {
  io::Checkpoint c;
  c.put_int("engine.clock.step", 42);
  c.put_real("silo.discharge.next_frame_time_s", 0.25);
  c.put("engine.particles.position", std::vector<double>{0.0, 0.1, 0.2});
  c.put("run.scenario_name", std::string("tiny"));
  return c;
}

// A checkpoint as an older silosense left it: plain HDF5 from byte 0, its root attributes only.
void write_older(const std::string& path, std::int64_t version) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t type = H5Tcopy(H5T_C_S1);
  const std::string format = io::kCheckpointFormat;
  H5Tset_size(type, format.size());
  const hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(file, "format", type, space, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(H5Awrite(attr, type, format.data()), 0);
  H5Aclose(attr);
  attr = H5Acreate2(file, "version", H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  EXPECT_GE(H5Awrite(attr, H5T_NATIVE_INT64, &version), 0);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(file);
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void put_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string read_error(const std::string& path) {
  try {
    io::read_checkpoint(path);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CheckpointFile, NamedEntriesRoundTripWithTheToolVersion) {
  const auto path = temp_path("run.ckpt");
  io::write_checkpoint(path, sample());
  const auto c = io::read_checkpoint(path);
  EXPECT_EQ(c.source, path);
  EXPECT_EQ(c.tool_version, io::version_string());
  EXPECT_EQ(c.integer("engine.clock.step"), 42);
  EXPECT_EQ(c.real("silo.discharge.next_frame_time_s"), 0.25);
  EXPECT_EQ(c.reals_of("engine.particles.position", 3)[2], 0.2);
  EXPECT_EQ(c.text("run.scenario_name"), "tiny");
}

TEST(CheckpointFile, OlderFormatVersionNamesBothVersionsAndTheFix) {
  const auto path = temp_path("old.ckpt");
  write_older(path, io::kCheckpointVersion - 1);
  const std::string what = read_error(path);
  EXPECT_THAT(what, HasSubstr(path));
  EXPECT_THAT(what, HasSubstr(fmt::format("format version {}", io::kCheckpointVersion - 1)));
  EXPECT_THAT(what, HasSubstr(fmt::format("reads format version {}", io::kCheckpointVersion)));
  EXPECT_THAT(what, HasSubstr("without --resume"));
  EXPECT_THAT(what, HasSubstr(io::version_string()));
}

void expect_names_missing(const std::function<void()>& read, const std::string& key) {
  try {
    read();
    FAIL() << key << " was found after it was removed";
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("run.ckpt"));
    EXPECT_THAT(what, HasSubstr("\"" + key + "\""));
    EXPECT_THAT(what, HasSubstr("without --resume"));
    EXPECT_THAT(what, HasSubstr("silosense 0.0.9"));  // the silosense that wrote it
  }
}

TEST(CheckpointFile, MissingEntryNamesTheFileTheKeyAndTheFix) {
  io::Checkpoint c = sample();
  c.source = "run.ckpt";
  c.tool_version = "silosense 0.0.9";
  c.ints.erase("engine.clock.step");
  c.reals.erase("silo.discharge.next_frame_time_s");
  c.texts.erase("run.scenario_name");
  expect_names_missing([&] { c.integer("engine.clock.step"); }, "engine.clock.step");
  expect_names_missing([&] { c.real("silo.discharge.next_frame_time_s"); },
                       "silo.discharge.next_frame_time_s");
  expect_names_missing([&] { c.text("run.scenario_name"); }, "run.scenario_name");
}

TEST(CheckpointFile, WrongLengthNamesTheKey) {
  io::Checkpoint c = sample();
  c.source = "run.ckpt";
  try {
    c.reals_of("engine.particles.position", 6);
    FAIL() << "a short array must be rejected";
  } catch (const io::InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("engine.particles.position"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("3 values where 6 belong"));
  }
}

TEST(CheckpointFile, AFlippedByteAnywhereIsAChecksumMismatch) {
  const auto path = temp_path("run.ckpt");
  io::Checkpoint c = sample();
  c.put("engine.particles.velocity", std::vector<double>(300, 0.5));
  io::write_checkpoint(path, c);
  const std::string good = bytes_of(path);
  ASSERT_GT(good.size(), 2 * io::kCheckpointHeaderBytes);
  // In the header, in the HDF5 superblock, in the metadata, in the data, in the last byte.
  for (std::size_t at : {std::size_t{3}, std::size_t{40}, io::kCheckpointHeaderBytes,
                         io::kCheckpointHeaderBytes + 100, good.size() / 2, good.size() - 1}) {
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    put_bytes(path, bad);
    const std::string what = read_error(path);
    EXPECT_THAT(what, HasSubstr(path)) << "byte " << at;
    EXPECT_THAT(what, HasSubstr("the file is damaged; resume from an earlier checkpoint or run "
                                "afresh"))
        << "byte " << at;
  }
  put_bytes(path, good.substr(0, good.size() - 7));
  EXPECT_THAT(read_error(path), HasSubstr("truncated"));
  put_bytes(path, good.substr(0, 100));
  EXPECT_THAT(read_error(path), HasSubstr("the file is damaged"));
  put_bytes(path, good);
  EXPECT_EQ(io::read_checkpoint(path).integer("engine.clock.step"), 42);
}

TEST(CheckpointFile, ForeignFilesAreNotCheckpoints) {
  const auto text = temp_path("notes.ckpt");
  put_bytes(text, "a text file, not a checkpoint\n");
  EXPECT_THAT(read_error(text), HasSubstr("not a silosense checkpoint"));
  const auto other = temp_path("other.h5");
  const hid_t file = H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  H5Fclose(file);
  EXPECT_THAT(read_error(other), HasSubstr("not a silosense checkpoint: an HDF5 file"));
  EXPECT_THAT(read_error(temp_path("absent.ckpt")), HasSubstr("no such checkpoint file"));
}

TEST(CheckpointFile, AFailedWriteLeavesNoTemporaryFileAndKeepsThePrevious) {
  const auto path = temp_path("run.ckpt");
  io::write_checkpoint(path, sample());
  const std::string previous = bytes_of(path);
  // A child with a 64 KiB file-size limit stands for a full disk (EFBIG instead of ENOSPC).
  const pid_t pid = fork();
  if (pid == 0) {
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_FSIZE, &limit);
    io::Checkpoint big = sample();
    big.put("engine.particles.position", std::vector<double>(100000, 1.0));
    try {
      io::write_checkpoint(path, big);
    } catch (const io::RuntimeFailure&) {
      _exit(std::filesystem::exists(path + ".tmp") ? 3 : 0);
    }
    _exit(4);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: the .tmp was left behind; 4: the write did not fail";
  EXPECT_EQ(bytes_of(path), previous);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(CheckpointFile, ContentHashIsFnv1a64) {
  EXPECT_EQ(io::content_hash(""), "cbf29ce484222325");
  EXPECT_EQ(io::content_hash("a"), "af63dc4c8601ec8c");
}

TEST(CheckpointFile, PathsAreKeptRelativeToTheCheckpoint) {
  namespace fs = std::filesystem;
  const std::string dir = fs::path(temp_path("x")).parent_path().string();
  const std::string ckpt = dir + "/sub/run.h5.ckpt";
  EXPECT_EQ(io::relative_to_checkpoint(ckpt, dir + "/sub/run.h5.part"), "run.h5.part");
  EXPECT_EQ(io::relative_to_checkpoint(ckpt, dir + "/out/run.h5"), "../out/run.h5");
  EXPECT_EQ(io::resolve_beside(ckpt, "run.h5.part"), dir + "/sub/run.h5.part");
  EXPECT_EQ(io::resolve_beside(ckpt, "/abs/run.h5"), "/abs/run.h5");
}

}  // namespace
